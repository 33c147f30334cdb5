// The spatial-language experiment in 3D (thesis 7.3.2, protocol in the brief), in the simulated world.
//
// A person shows the robot a blue marker at random positions in a box of space above the table and describes
// each: vertical top/middle/bottom (world z), horizontal left/middle/right (world x) and depth front/middle/back
// (world y), prefixed by a coin flip between "my" (the person's view) and "your" (the robot's). The person
// stands across the table from the robot, so from the robot's view both left/right and front/back swap; "front"
// is the side nearer whoever's view it is. The robot perceives the marker with the thesis' method: colour layer
// B minus G, then the Kinect-like depth (here the simulated camera's) for its position in the robot frame; the
// features are that position, x y z [m].
//
// Queries name two or three of the axes ("your front right"); each is predicted, the arm points at the
// predicted position, and the query is right when the position pointed at (the simulation's finger, at the
// commanded standoff) lies in the region its words name: the union of the cells whose description contains
// the query's words.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include "ris/core/config.h"
#include "ris/grounding/semantic_point_cloud.h"
#include "ris/inference/predictor_factory.h"
#include "ris/sim/world.h"

namespace ris::experiments {

struct Spatial3dParams {
  std::uint64_t seed = 1;
  /// "ideal" or "realistic" (sim/imperfections.h): the realistic world's camera (drawn from the seed) is
  /// calibrated hand-eye before the marker is shown, and sees it through the RGB-D sensor's noise.
  std::string world = "realistic";
  int samples = 300;            ///< Marker positions shown [count].
  double train_fraction = 0.7;  ///< Share taught; the rest are test samples (the RSS-like error of each run).
  /// The box of space the marker moves in, world frame [m] (z above the floor); the thirds of each axis are
  /// the regions.
  Eigen::Vector3d box_lo{-0.21, -0.15, 0.45}, box_hi{0.21, 0.15, 0.75};
  double marker_radius_m = 0.02;
  std::vector<std::string> predictors = {"basic", "enhanced", "contextual"};
  inference::PredictorConfig config;  ///< Thesis predictors: spatial_thesis_config() by default.
  sim::PointParams point;
  Spatial3dParams();
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("seed", seed)("world", world)("samples", samples)("train_fraction", train_fraction)("box_lo", box_lo)("box_hi", box_hi)(
        "marker_radius_m", marker_radius_m)("predictors", predictors)("config", config)("point", point);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static Spatial3dParams from_json(const nlohmann::json& j, const std::string& path = "spatial3d") {
    return config::from_json<Spatial3dParams>(j, path);
  }
};

struct Spatial3dSample {
  Eigen::Vector3d truth{0, 0, 0};      ///< Where the marker was put (its centre) [m].
  Eigen::Vector3d perceived{0, 0, 0};  ///< What the robot measured [m].
  Eigen::Vector3i cell{0, 0, 0};       ///< Third per axis (x, y, z), 0 = low.
  std::vector<std::string> words;      ///< possessive, vertical, horizontal, depth.
};

struct Spatial3dQuery {
  std::vector<std::string> words;
  Eigen::Vector3d predicted{0, 0, 0};
  sim::PointResult pointed;
  bool right = false;
  bool low_confidence = false;
};

struct Spatial3dRun {
  std::string predictor;
  std::vector<Spatial3dQuery> queries;
  /// RMS distance between each test sample's perceived position and the prediction for its own description
  /// (Eq. 7.1's residuals, pooled over x, y, z) [m]; 0 without test samples.
  double test_rms_m = 0.0;
  int right() const;
};

struct Spatial3dResult {
  Spatial3dParams params;
  std::vector<Spatial3dSample> train, test;
  grounding::SemanticPointCloud cloud;   ///< What was taught.
  double perception_rms_m = 0.0;         ///< RMS of perceived − true marker centre over all samples [m].
  double calibration_error_m = 0.0;      ///< Camera position error after calibration (realistic world) [m].
  std::vector<Spatial3dRun> runs;        ///< Per predictor, params.predictors order.
  double seconds = 0.0;
  nlohmann::json to_json() const;
};

/// The words of the cell (x, y, z thirds) as described from `possessive`'s view ("my" or "your").
std::vector<std::string> describe_cell(const Eigen::Vector3i& cell, const std::string& possessive);
/// The region a query names: which of the 27 cells (index x + 3y + 9z) its words describe.
std::vector<bool> named_region(const std::vector<std::string>& words);
/// The queries asked: my/your × every choice of one word on two or on all three axes, duplicates (as word
/// multisets) removed.
std::vector<std::vector<std::string>> spatial3d_queries();
/// The schema: x, y, z in metres over the box (± 5 cm).
features::FeatureSchema spatial3d_schema(const Spatial3dParams& params);

/// One seed: shows the samples to the simulated camera, teaches, asks every query of every predictor and
/// points. Progress goes to `progress(stage)`.
Spatial3dResult run_spatial3d(const Spatial3dParams& params, const std::function<void(const std::string&)>& progress = {});

struct Spatial3dSweep {
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> predictors;
  std::vector<std::vector<int>> right;  ///< [predictor][seed]
  int of = 0;                           ///< Queries per seed.
  double seconds = 0.0;
  nlohmann::json to_json() const;
  std::string to_markdown() const;
};
Spatial3dSweep run_spatial3d_sweep(Spatial3dParams params, const std::vector<std::uint64_t>& seeds,
                                   const std::function<void(std::size_t, std::size_t)>& progress = {},
                                   Spatial3dResult* first = nullptr);

/// report.md (per predictor the score, per query the words, prediction, pointed position and verdict),
/// spatial3d_<predictor>.png (top and front views of the cells with the pointed positions, green right, red
/// wrong) and pointing.png (the arm answering "your front right", seen from the side camera).
std::vector<std::filesystem::path> write_spatial3d_report(const Spatial3dResult& result, const Spatial3dSweep* sweep,
                                                          const std::filesystem::path& dir);

}  // namespace ris::experiments
