// The drawing experiment carried into the simulated world (issue 5): the robot imagines the four queries of
// Figure 7.2 and draws each mental model on the table with its fingertip as a pen. The pen's trace is captured
// (a scan of the sheet), measured with the same vision pipeline as the mental image, and its shape features
// (aspect ratio, rectangularity, solidity) are compared with the mental model's.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/experiments/drawing.h"
#include "ris/robot/arm_drawing.h"
#include "ris/sim/world.h"

namespace ris::experiments {

struct RobotDrawingParams {
  DrawingParams drawing;                    ///< Training data and reconstruction (the drawing experiment's).
  std::string predictor = "contextual";     ///< Who imagines.
  robot::ArmDrawingParams arm;              ///< The sheet, the pen and the capture.
  double tolerance = 0.10;                  ///< Relative shape-feature difference allowed.
  /// "ideal" or "realistic" (sim/imperfections.h): in the realistic world (drawn from drawing.seed) the robot
  /// calibrates hand-eye first, its encoders are offset, and the camera that scans the sheet is noisy.
  std::string world = "realistic";
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("drawing", drawing)("predictor", predictor)("arm", arm)("tolerance", tolerance)("world", world);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static RobotDrawingParams from_json(const nlohmann::json& j, const std::string& path = "robot_drawing") {
    return config::from_json<RobotDrawingParams>(j, path);
  }
};

using robot::drawn_shape_features;

struct RobotDrawingQuery : robot::ArmDrawing {
  std::vector<std::string> words;
  bool within = false;             ///< Every relative error within the tolerance.
};

struct RobotDrawingResult {
  RobotDrawingParams params;
  std::vector<RobotDrawingQuery> queries;  ///< The four thesis queries.
  double calibration_error_m = 0.0;        ///< Camera position error after calibration (realistic world) [m].
  double seconds = 0.0;
  int within() const;
  nlohmann::json to_json() const;
};

/// Imagines and draws the four queries, each in a fresh world (an empty table). Progress lines go to `progress`.
RobotDrawingResult run_robot_drawing(const RobotDrawingParams& params,
                                     const std::function<void(const std::string&)>& progress = {});

/// report.md (the table), robot_drawing.png (per query: mental model, captured drawing, camera view) and
/// per query <words>_{mental,capture,camera}.png. Returns the files written.
std::vector<std::filesystem::path> write_robot_drawing_report(const RobotDrawingResult& result,
                                                              const std::filesystem::path& dir);

}  // namespace ris::experiments
