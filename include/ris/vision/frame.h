// One camera frame as the vision component receives it, from any source (files, video, a V4L2 camera,
// the simulated camera).
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>

#include <opencv2/core/mat.hpp>

#include "ris/vision/camera.h"

namespace ris::vision {

struct Frame {
  cv::Mat bgr;    ///< Colour image, CV_8UC3 in OpenCV's BGR order. Required.
  cv::Mat depth;  ///< Optional depth registered to `bgr`: CV_32FC1 in metres, or CV_16UC1 in millimetres;
                  ///< 0 and NaN mean "no reading".
  std::optional<PinholeIntrinsics> intrinsics;         ///< Needed for camera-frame positions.
  std::optional<Eigen::Isometry3d> robot_from_camera;  ///< O_H_CCD; needed for robot-frame positions.
  std::string source;        ///< Where the frame came from (file path, "camera:0", "sim", ...).
  std::size_t index = 0;     ///< Frame number within its source, from 0.
  double timestamp_s = 0.0;  ///< Capture time [s] on the source's clock (0 for still images).
};

}  // namespace ris::vision
