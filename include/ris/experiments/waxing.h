// The waxing experiment (thesis 7.4) and action recognition, in the simulated world.
//
// A person moves a green box in a waxing pattern (two circles on the table) ten times, with varied tempo, size
// and tremor; the robot watches, generalizes the repetitions (Figure 6.1), and evolves 3 joints × 10 time
// steps so that its arm, holding the box, moves it the same way (Figure 7.12). Its own motion differs from the
// person's: it only has to reproduce the box's trajectory. Three searches run on the same action:
//  - ris: CMA-ES started at the inverse-kinematics seed (within ± search_radius of it);
//  - the GA on the very same problem and start (the GA vs CMA-ES comparison: evaluations and wall time to the
//    same discrepancy);
//  - the thesis: its steady-state GA from random genomes over the joint limits.
// Recognition: eight actions (wax and wax_cw, push and push_left, lift and lift_low, place, paint) shown ten
// times each, leave-one-out.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/execution/action_library.h"
#include "ris/execution/demonstrations.h"
#include "ris/execution/execution.h"

namespace ris::experiments {

struct WaxingParams {
  std::uint64_t seed = 1;
  int demonstrations = 10;         ///< Repetitions of each action.
  execution::DemoParams demo;      ///< How the person shows them (sensor: how the robot watches).
  /// ris: CMA-ES from the IK seed (ExecuteParams::ik_seeded). The GA comparison runs these very parameters with
  /// the thesis' GA instead.
  execution::ExecuteParams ours;
  /// The thesis' GA from random genomes over the joint limits (ExecuteParams::from_random).
  execution::ExecuteParams thesis;
  bool compare = true;             ///< Also run the GA on ris' problem and start.
  bool recognition = true;         ///< Also run the leave-one-out recognition of the eight actions.
  /// ours = ExecuteParams::ik_seeded(cmaes), thesis = ExecuteParams::from_random(thesis_ga).
  WaxingParams();
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("seed", seed)("demonstrations", demonstrations)("demo", demo)("ours", ours)("thesis", thesis)(
        "compare", compare)("recognition", recognition);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static WaxingParams from_json(const nlohmann::json& j, const std::string& path = "waxing") {
    return config::from_json<WaxingParams>(j, path);
  }
};

struct OptimizerRace {
  double threshold = 0.0;          ///< The worse of the two final discrepancies.
  unsigned long long ga_evaluations = 0, cmaes_evaluations = 0;
  double ga_seconds = 0.0, cmaes_seconds = 0.0;
};

struct RecognitionResult {
  std::vector<std::string> actions;
  std::vector<std::vector<int>> confusion;  ///< [shown][recognized]
  int right = 0, total = 0;
};

struct WaxingResult {
  WaxingParams params;
  std::vector<execution::FeatureTrajectory> demos;
  execution::Generalization action;
  execution::ExecuteResult ours, ga_same_start, thesis;
  OptimizerRace race;
  RecognitionResult recognition;
  execution::ActionLibrary library;   ///< The eight actions, generalized from all their repetitions.
  double seconds = 0.0;
  nlohmann::json to_json() const;
};

WaxingResult run_waxing(const WaxingParams& params, const std::function<void(const std::string&)>& progress = {});

/// Leave-one-out recognition over `demos[action][repetition]`.
RecognitionResult leave_one_out(const std::vector<std::string>& actions,
                                const std::vector<std::vector<execution::FeatureTrajectory>>& demos,
                                const std::vector<std::string>& features);

/// The "## Recognition" section of a report: the score and the confusion matrix (shown × recognized).
std::string recognition_markdown(const RecognitionResult& r, int demonstrations);

/// One row of Figure 7.12: per dimension x, y, z, the generalized action (blue) and the winner's executed
/// trajectory (red), each titled "<label>x (RMS … mm)".
cv::Mat execution_figure(const execution::ExecuteResult& result, const std::string& label);

/// report.md, fig6_1_generalization.png, fig6_3_fitness.png, fig7_12_execution.png, actions.json (the
/// library), winner.avi (the camera during the winner's replay). Returns the files written.
std::vector<std::filesystem::path> write_waxing_report(const WaxingResult& result, const std::filesystem::path& dir);

}  // namespace ris::experiments
