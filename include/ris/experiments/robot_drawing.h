// The drawing experiment carried into the simulated world (issue 5): the robot imagines the four queries of
// Figure 7.2 and draws each mental model on the table with its fingertip as a pen. The pen's trace is captured
// (a scan of the sheet), measured with the same vision pipeline as the mental image, and its shape features
// (aspect ratio, rectangularity, solidity) are compared with the mental model's.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core/mat.hpp>

#include "ris/experiments/drawing.h"
#include "ris/sim/world.h"

namespace ris::experiments {

struct RobotDrawingParams {
  DrawingParams drawing;                    ///< Training data and reconstruction (the drawing experiment's).
  std::string predictor = "contextual";     ///< Who imagines.
  sim::DrawingSheet sheet{0.0, 0.05, 0.2, 0.2};  ///< Where on the table the canvas is drawn [m].
  sim::DrawParams draw;
  double pen_width_m = 0.002;               ///< Width of the pen's line in the capture [m].
  int capture_scale = 4;                    ///< The capture has capture_scale × the canvas' pixels.
  double tolerance = 0.10;                  ///< Relative shape-feature difference allowed.
  void validate() const;
};

/// The mental model's corners as a closed stroke in sheet coordinates [m] (canvas u → x, v down → y up).
std::vector<Eigen::Vector2d> stroke_on_sheet(const reconstruction::Reconstruction& mental, const sim::DrawingSheet& sheet);

/// The shape features compared: aspect ratio, rectangularity, solidity.
const std::vector<std::string>& drawn_shape_features();

struct RobotDrawingQuery {
  std::vector<std::string> words;
  reconstruction::Reconstruction mental;
  sim::DrawResult drawn;
  cv::Mat capture;                 ///< The scan of the sheet (capture_scale × the canvas), ink of the fill colour.
  cv::Mat camera;                  ///< The camera's view of the sheet after drawing (arm at home).
  Eigen::Vector3d mental_shape{0, 0, 0}, drawn_shape{0, 0, 0};  ///< drawn_shape_features() order.
  Eigen::Vector3d relative_error{0, 0, 0};                       ///< |drawn − mental| / mental.
  bool within = false;             ///< Every relative error within the tolerance.
};

struct RobotDrawingResult {
  RobotDrawingParams params;
  std::vector<RobotDrawingQuery> queries;  ///< The four thesis queries.
  double seconds = 0.0;
  int within() const;
  nlohmann::json to_json() const;
};

/// Imagines and draws the four queries, each in a fresh world (an empty table). Progress lines go to `progress`.
RobotDrawingResult run_robot_drawing(const RobotDrawingParams& params,
                                     const std::function<void(const std::string&)>& progress = {});

/// Draws one mental model in `world` and measures the capture.
RobotDrawingQuery draw_mental_model(sim::SimWorld& world, const reconstruction::Reconstruction& mental,
                                    const RobotDrawingParams& params);

/// report.md (the table), robot_drawing.png (per query: mental model, captured drawing, camera view) and
/// per query <words>_{mental,capture,camera}.png. Returns the files written.
std::vector<std::filesystem::path> write_robot_drawing_report(const RobotDrawingResult& result,
                                                              const std::filesystem::path& dir);

}  // namespace ris::experiments
