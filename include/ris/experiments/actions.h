// Actions whose effects need the search, in the world the robot works in: a person shows each action ten
// times with a box on the table, the robot watches with its camera (in the realistic world, after calibrating
// it), generalizes, and then moves the box itself the same way, its rollouts watched by the same camera:
//  - wax (two circles) and lift / place (the box up 12 cm and down, or up, across and down) with the box held
//    by the suction cup, which can slip;
//  - push, a free box slid along the table by the finger alone.
// Each execution starts from the inverse kinematics of the generalized trajectory (the finger on the box's top,
// or behind it for a push) and CMA-ES searches from there; the report gives both, so it shows what the search
// adds. A push is also executed from the IK of the effect alone (the finger on the box's path, sliding over it),
// where the search has to find the pushing. Recognition: the eight demonstrable actions, near twins included, leave-one-out on the camera's view.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/execution/demonstrations.h"
#include "ris/execution/execution.h"
#include "ris/experiments/waxing.h"

namespace ris::experiments {

struct ActionsParams {
  std::uint64_t seed = 1;             ///< Demonstrations, worlds and searches.
  int demonstrations = 10;            ///< Repetitions of each action.
  std::string world = "realistic";    ///< "ideal" or "realistic".
  execution::Sensor sensor = execution::Sensor::camera;  ///< How demonstrations and rollouts are watched.
  /// The actions executed (demonstrable_actions() names but paint); push and push_left are pushed, the others
  /// held by the suction cup.
  std::vector<std::string> executed = {"wax", "push", "lift", "place"};
  int evaluations = 200;              ///< Rollout budget of each search.
  /// The searches' DTW band (DtwParams::window, a fraction of the sequence; 1: none, the thesis' Eq. 6.9), for the
  /// DTW modes. At 0.1 a lift's and a place's box rose late (z 16 and 20 mm on seed 4, realistic), at 0.03 their z
  /// was 11.2 and 12.5 mm: DTW forgives timing, the RMS does not.
  double dtw_window = 0.03;
  /// The searches' discrepancy: the thesis' per-dimension DTW sum (Eq. 6.9), joint DTW (one warping path for x, y
  /// and z), or ris' rms, no warping: the time-normalized RMS distance the figures report. Even a band of 2 samples
  /// lets a push's x (3 mm a sample) be off 6 mm for free, and the DTW searches spent that on y's and z's noise: on
  /// seeds 3 and 5 (realistic) per-dimension DTW took a push's x from the IK start's 2.1 and 2.4 mm to 5.6 and
  /// 6.8 mm; rms kept it at 1.7 and 2.4 mm (README).
  execution::DtwMode dtw_mode = execution::DtwMode::rms;
  /// Each pushed action is also executed from the IK of the effect alone (IkStart::path: the finger on the box's
  /// path, on its top face, where it slides over the box), with this budget; 0: not. From there the search has to
  /// find the pushing itself: what it adds when the start knows nothing of contact. 1000: the search had the box
  /// moving 21 mm off in x after 200 rollouts (seed 9, realistic) and 6 mm after 600; on seed 10, 14.9 mm after
  /// 600 and 10.9 after 1000.
  int path_evaluations = 1000;
  bool recognition = true;            ///< Also the leave-one-out recognition of the eight actions.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("seed", seed)("demonstrations", demonstrations)("world", world)("sensor", sensor, execution::kSensors)(
        "executed", executed)("evaluations", evaluations)("dtw_window", dtw_window)("dtw_mode", dtw_mode, execution::kDtwModes)(
        "path_evaluations", path_evaluations)("recognition", recognition);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ActionsParams from_json(const nlohmann::json& j, const std::string& path = "actions") {
    return config::from_json<ActionsParams>(j, path);
  }
};

struct ActionExecution {
  std::string action;
  execution::Handling handling = execution::Handling::suction;
  execution::IkStart ik_start = execution::IkStart::contact;
  /// The action's name, with " from the path" for the IkStart::path run of a push.
  std::string label() const { return ik_start == execution::IkStart::path ? action + " from the path" : action; }
  execution::Generalization generalized;
  execution::ExecuteResult result;   ///< rms_m: the search's winner; ik_seed_rms_m: its start.
};

struct ActionsResult {
  ActionsParams params;
  std::vector<ActionExecution> executions;
  RecognitionResult recognition;
  double seconds = 0.0;
  nlohmann::json to_json() const;
};

/// The handling an action is executed with: pushed for push and push_left, suction otherwise.
execution::Handling handling_for(const std::string& action);

ActionsResult run_actions(const ActionsParams& params, const std::function<void(const std::string&)>& progress = {});

/// report.md, one execution figure per action (actions_<name>.png, as Figure 7.12) and actions.json. Returns the
/// files written.
std::vector<std::filesystem::path> write_actions_report(const ActionsResult& result, const std::filesystem::path& dir);

}  // namespace ris::experiments
