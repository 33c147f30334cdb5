// Pinhole camera geometry: from a pixel and its depth to the camera frame, and on to the robot frame
// (thesis 4.1.3, "Centroid": CCD_P = (P_x, P_y, P_z, 1)^T and O_P = O_H_CCD · CCD_P).
//
// Conventions (stated once for the vision component):
//  - Pixel coordinates (u, v) are OpenCV's: u to the right, v down, origin at the centre of the top-left pixel,
//    in pixels [px].
//  - The camera frame is the optical frame: x right, y down, z forward along the optical axis, in metres [m].
//  - `robot_from_camera` is the homogeneous transform O_H_CCD mapping camera-frame points into the robot's
//    base frame [m].
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>

#include "ris/core/config.h"

namespace ris::vision {

/// Pinhole intrinsics without distortion (images are assumed rectified).
struct PinholeIntrinsics {
  double fx = 525.0;  ///< Focal length along u [px]. Default: a Kinect v1 colour camera.
  double fy = 525.0;  ///< Focal length along v [px].
  double cx = 319.5;  ///< Principal point u [px].
  double cy = 239.5;  ///< Principal point v [px].

  /// Throws InputError naming a non-finite or non-positive focal length or a non-finite principal point.
  void validate() const;

  /// The camera-frame point seen at pixel (u, v) at depth z [m] along the optical axis.
  Eigen::Vector3d deproject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  /// The pixel at which a camera-frame point (z > 0) is seen.
  Eigen::Vector2d project(const Eigen::Vector3d& p) const { return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy}; }

  /// Intrinsics for a pinhole camera of `width` × `height` pixels with vertical field of view `fovy` [deg]
  /// (square pixels, principal point at the image centre), as MuJoCo's cameras are.
  static PinholeIntrinsics from_fovy(int width, int height, double fovy_deg);

  template <class V>
  void fields(V& v) {
    v("fx", fx, config::required)("fy", fy, config::required)("cx", cx, config::required)("cy", cy, config::required);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  /// Reads {"fx", "fy", "cx", "cy"}, all four required; throws InputError naming the missing or bad field.
  static PinholeIntrinsics from_json(const nlohmann::json& j, const std::string& path = "intrinsics") {
    return config::from_json<PinholeIntrinsics>(j, path);
  }
};

/// Reads a 4×4 homogeneous transform from JSON: a row-major array of 16 numbers or an array of 4 rows.
/// Throws InputError when it is malformed or its last row is not (0, 0, 0, 1).
Eigen::Isometry3d transform_from_json(const nlohmann::json& j);
nlohmann::json transform_to_json(const Eigen::Isometry3d& t);

}  // namespace ris::vision
