// Where an RGB-D camera measures a box of known size: the model of the point ImageSegmenter reports for it.
//
// The segmenter gives an object's position as its mean pixel deprojected at the median depth of its pixels
// (image_segmentation.cpp). For a box that is neither its centre nor its top face's centre: seen obliquely, the
// box shows its top and the faces toward the camera, and the point lies between them, nearer the camera. With
// the person's-side camera of the actions (0.8 m high, tilted 29°) a 6 cm cube on the table is measured about
// 9 mm toward the camera and 30 mm below its top face. A robot that takes the measured point for the centre (or
// the top) puts the box, and its hand, a centimetre off the path it was shown. This model ray-casts the box
// through the robot's (calibrated) camera, pixel by pixel, and measures it as the segmenter does; inverting it
// gives the centre at which the camera would see a given point.
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core/types.hpp>

#include "ris/vision/camera.h"

namespace ris::vision {

/// A camera as the robot knows it: intrinsics, pose and image size.
struct CameraModel {
  PinholeIntrinsics intrinsics;
  Eigen::Isometry3d robot_from_camera = Eigen::Isometry3d::Identity();  ///< Optical frame → robot base [m].
  cv::Size image{640, 480};                                             ///< [px]
};

/// A box: its centre and orientation in the robot frame, and its half extents along its own axes [m].
struct BoxShape {
  Eigen::Isometry3d robot_from_box = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents{0.03, 0.03, 0.03};
};

/// The point, in the robot frame [m], at which `camera` measures `box` unoccluded: the mean of the pixels whose
/// rays hit it, deprojected at the median of their depths. nullopt when no pixel sees it (out of view, behind
/// the camera). Throws InputError for non-positive or non-finite half extents.
std::optional<Eigen::Vector3d> seen_point(const BoxShape& box, const CameraModel& camera);

/// The centre at which `camera` would measure a box of `box`'s size and orientation at `seen` [m] (the fixed point
/// of centre += seen − seen_point(centre), from `box`'s centre). With `rest_z`, the box rests at that centre
/// height and only x and y are solved (the measured height then follows from the box). nullopt when the box
/// leaves the view on the way.
std::optional<Eigen::Vector3d> centre_seen_at(const Eigen::Vector3d& seen, BoxShape box, const CameraModel& camera,
                                              std::optional<double> rest_z = std::nullopt);

}  // namespace ris::vision
