// Drawing a mental image with the arm (thesis 7.2 in the simulated world): the reconstruction's outline becomes
// a pen stroke on a sheet of the table, the fingertip draws it, and the scan of the ink is measured by the same
// vision pipeline as the mental image, so the two can be compared.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/reconstruction/reconstruction.h"
#include "ris/sim/world.h"

namespace ris::robot {

struct ArmDrawingParams {
  sim::DrawingSheet sheet{0.0, 0.05, 0.2, 0.2};  ///< Where on the table the canvas is drawn [m].
  sim::DrawParams draw;
  double pen_width_m = 0.002;  ///< Width of the pen's line in the capture [m].
  int capture_scale = 4;       ///< The capture has capture_scale × the canvas' pixels.
  /// The pen runs half its width inside the outline, so that the ink's outer edge is the outline (a plotter's
  /// tool-radius compensation); off, the drawing is a pen width wider and taller than the mental model.
  bool compensate_pen = true;
  /// Colour the shape in after its outline, as a person draws "a red square" with a red pen: back-and-forth
  /// lines fill_spacing_m apart inside the outline (the pen's width apart covers it). Off: the outline alone
  /// (the thesis' drawings).
  bool fill = false;
  double fill_spacing_m = 0.0012;  ///< Between the filling lines [m]; within the pen's width they overlap.
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("sheet", sheet)("draw", draw)("pen_width_m", pen_width_m)("capture_scale", capture_scale)(
        "compensate_pen", compensate_pen)("fill", fill)("fill_spacing_m", fill_spacing_m);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ArmDrawingParams from_json(const nlohmann::json& j, const std::string& path = "drawing") {
    return config::from_json<ArmDrawingParams>(j, path);
  }
};

/// The shape features compared between the mental image and the drawing: aspect ratio, rectangularity, solidity.
const std::vector<std::string>& drawn_shape_features();

/// The mental model's corners as a closed stroke in sheet coordinates [m] (canvas u → x, v down → y up), moved
/// `inset_m` inside the outline (each corner along its inward bisector). Throws InputError for an
/// inset outside [0, 0.05) m.
std::vector<Eigen::Vector2d> stroke_on_sheet(const reconstruction::Reconstruction& mental, const sim::DrawingSheet& sheet,
                                             double inset_m = 0.0);

struct ArmDrawing {
  reconstruction::Reconstruction mental;
  sim::DrawResult drawn;
  cv::Mat capture;  ///< The scan of the sheet (capture_scale × the canvas), ink of the fill colour.
  cv::Mat camera;   ///< The camera's view of the sheet after drawing (arm at home).
  Eigen::Vector3d mental_shape{0, 0, 0}, drawn_shape{0, 0, 0};  ///< drawn_shape_features() order.
  Eigen::Vector3d relative_error{0, 0, 0};                       ///< |drawn − mental| / mental.
};

/// Lines that colour in the closed outline `outline` (sheet coordinates [m], as stroke_on_sheet gives it): the
/// horizontal chords `spacing_m` apart, back and forth, one stroke while each line cuts the outline once and the
/// way from one line's end to the next line's start crosses no side (a convex shape is one stroke), a new stroke
/// where not. Throws InputError for a spacing outside (0, 0.05) m.
std::vector<std::vector<Eigen::Vector2d>> fill_strokes(const std::vector<Eigen::Vector2d>& outline, double spacing_m);

/// Draws `mental` on the sheet (coloured in when params.fill), returns the arm home and measures the capture.
/// Throws InputError for bad params, when the arm cannot draw (the status and its message) or when the mental
/// image shows no shape.
ArmDrawing draw_mental_model(sim::SimWorld& world, const reconstruction::Reconstruction& mental,
                             const ArmDrawingParams& params);

}  // namespace ris::robot
