// Demonstrations of actions in the simulated world: a person moves (or paints) a box on the table, never the
// arm; the robot watches the box (the simulator's ground truth, or its camera through the vision component)
// and keeps the box's feature trajectory. Tempo and the hand's path vary from one repetition to the next.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ris/core/config.h"
#include "ris/execution/execution.h"
#include "ris/execution/feature_trajectory.h"

namespace ris::execution {

/// The actions a person can show, in near twins:
///  - "wax" (two circles on the table, counter-clockwise seen from above) and "wax_cw" (clockwise);
///  - "push" (a straight slide along +x) and "push_left" (along −x);
///  - "lift" (up 2 × size and back down where it was) and "lift_low" (up 1 × size);
///  - "place" (up 2 × size, across 2 × size along +x, and down there);
///  - "paint" (the box stays and turns from green to red).
const std::vector<std::string>& demonstrable_actions();

struct DemoParams {
  double mean_duration_s = 10.0;  ///< Mean duration of a repetition [s] (waxing's two circles: ten 1-s intervals).
  double tempo_spread = 0.2;      ///< Durations vary uniformly within ± this fraction.
  double path_spread = 0.08;      ///< Sizes (radius, length, height) vary within ± this fraction, start phases too.
  double noise_m = 0.002;         ///< Gaussian tremor of the hand [m].
  double sample_hz = 10.0;        ///< The robot's observation rate [Hz].
  Eigen::Vector2d centre{0.0, 0.0};  ///< Where on the table the action happens (world x, y) [m].
  double size_m = 0.06;           ///< Circle radius, half the push length, lift height / 2 [m].
  Sensor sensor = Sensor::ground_truth;
  /// The world the camera watches in (sensor camera): the realistic one calibrates its camera first
  /// (sim::calibrate_world), its imperfections drawn from derive_seed(seed, "imperfections").
  sim::WorldKind world = sim::WorldKind::ideal;
  bool color_feature = false;    ///< Add the box's red chromaticity r / (r + g + b) as a fourth feature.
  std::uint64_t seed = 1;
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("mean_duration_s", mean_duration_s)("tempo_spread", tempo_spread)("path_spread", path_spread)(
        "noise_m", noise_m)("sample_hz", sample_hz)("centre", centre)("size_m", size_m)("sensor", sensor, kSensors)(
        "world", world, sim::kWorldKinds)("colour_feature", color_feature)("seed", seed);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static DemoParams from_json(const nlohmann::json& j, const std::string& path = "demonstrations") {
    return config::from_json<DemoParams>(j, path);
  }
};

/// The box the demonstrations move (green, 3 cm half extent, carried) and that execution holds.
sim::Box demonstration_box();

/// `count` repetitions of `action`, features x, y, z [m] of the box's centre (and the red chromaticity).
/// Throws InputError for an unknown action (naming the known ones).
std::vector<FeatureTrajectory> demonstrate(const std::string& action, int count, const DemoParams& params);

}  // namespace ris::execution
