// Overlay images in the style of thesis Figure 4.2: each object's contour (pink), its rotated minimum-area
// box (dark blue) and a label; the gaze object and a highlighted object (e.g. the recognition winner) marked.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/core/types.hpp>

#include "ris/vision/image_segmentation.h"

namespace ris::vision {

struct OverlayStyle {
  cv::Scalar contour{255, 0, 255};   ///< BGR: pink, as in Figure 4.2.
  cv::Scalar box{139, 0, 0};         ///< BGR: dark blue.
  cv::Scalar label{255, 255, 255};   ///< Label text, drawn over a dark backing.
  cv::Scalar highlight{0, 200, 0};   ///< BGR: green, for the highlighted object.
  int thickness_px = 2;              ///< Line thickness [px].
  double font_scale = 0.5;           ///< OpenCV Hershey font scale.
  bool mark_gaze = true;             ///< Cross at the image centre and ring on the gaze object.
};

/// A copy of `bgr` with the objects of `seg` drawn on it. `labels[k]` names object k (default "#k"); the
/// object `highlight`, when given, gets a thick box and "<label> *". Throws InputError when `bgr` is empty or
/// its size differs from the segmentation's.
cv::Mat draw_overlay(const cv::Mat& bgr, const ImageSegmentation& seg, const std::vector<std::string>& labels = {},
                     std::optional<std::size_t> highlight = std::nullopt, const OverlayStyle& style = {});

/// Writes an image (format by extension, e.g. .png); throws InputError naming the path when it cannot.
void write_image(const std::string& path, const cv::Mat& image);
/// Writes a depth image (CV_32FC1 in metres, 0 or NaN for no reading) as a 16-bit PNG in millimetres, the format
/// RGB-D cameras and read_depth-style loaders use (0: no reading; depths beyond 65.535 m saturate). Throws
/// InputError naming the path for another type, a path that is not .png, or when it cannot be written.
void write_depth_png(const std::string& path, const cv::Mat& depth_m);

}  // namespace ris::vision
