// Features of one object segmented from a point cloud: the 3D analogue of the contour features of
// thesis 4.1.3 (centroid, minimum bounding box axes, RGB and HSV statistics), streamed to the Grounding Core.
//
// Conventions: points are in the camera optical frame of camera.h (x right, y down, z forward) in metres;
// colour units are those of color.h (R, G, B, S, V in [0, 255], H in degrees).
#pragma once

#include <Eigen/Core>
#include <cstddef>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "ris/features/feature_schema.h"
#include "ris/vision/color.h"

namespace ris::cloud {

/// Positions of the features in cloud_feature_schema() order.
enum CloudFeatureIndex : int {
  kCloudCentroidX = 0,  ///< centroid_x [m]
  kCloudCentroidY,      ///< centroid_y [m]
  kCloudCentroidZ,      ///< centroid_z [m]
  kCloudAxisMax,        ///< axis_max [m]: longest side of the oriented bounding box
  kCloudAxisMid,        ///< axis_mid [m]
  kCloudAxisMin,        ///< axis_min [m]: shortest side
  kCloudVolume,         ///< volume [m^3] of the oriented bounding box
  kCloudColorFirst,     ///< r_mean; the 12 colour features of vision::ColorFeatures follow in its order
};
/// Number of features of cloud_feature_schema(): 7 geometric + 12 colour.
inline constexpr std::size_t kCloudFeatureCount = 19;

/// The Feature Space schema of a 3D object, in this order:
///   centroid_x [-2, 2] m, centroid_y [-1.5, 1.5] m, centroid_z [0, 4] m (the working volume of a Kinect-like
///   sensor, 0.4–4 m, ±31° × ±24° field of view);
///   axis_max, axis_mid, axis_min [0, 1] m (tabletop objects);
///   volume [0, 0.05] m^3 (a 37 cm cube);
///   r_mean, g_mean, b_mean, s_mean, v_mean [0, 255]; their *_std [0, 127.5] (the largest population standard
///   deviation of values in [0, 255]); h_mean [0, 360) deg, periodic; h_std [0, 180] deg.
/// The ranges only set the normalization: values outside them are valid.
features::FeatureSchema cloud_feature_schema();

/// A box oriented along the principal axes of a set of points.
struct OrientedBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();      ///< Centre of the box [m], camera frame.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< Columns: the box axes in the camera frame, by
                                                           ///< decreasing extent; a rotation (det = +1).
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();     ///< Full side lengths along the columns [m], decreasing.
  /// extents product [m^3].
  double volume() const { return extents.prod(); }
};

/// What compute_cloud_features() measures on one object.
struct CloudFeatures {
  Eigen::VectorXd features;                            ///< kCloudFeatureCount values, cloud_feature_schema() order.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< Mean of the points [m], camera frame.
  OrientedBox box;                                     ///< PCA-oriented bounding box of the points.
};

/// The features of the points `indices` of `cloud`: centroid (mean), the oriented bounding box whose axes are the
/// eigenvectors of the points' covariance (sides = extent of the points along each axis, sorted decreasing; the
/// sign of each axis is chosen so that its largest component is positive, then the last axis completes a
/// right-handed frame), its volume, and the colour statistics of ColorAccumulator(hue). The box of a visible
/// surface is the box of what the sensor sees, not of the whole object.
/// Throws InputError when `indices` is empty, holds an index outside the cloud, or names a non-finite point.
CloudFeatures compute_cloud_features(const pcl::PointCloud<pcl::PointXYZRGB>& cloud, const pcl::Indices& indices,
                                     vision::HueStatistics hue = vision::HueStatistics::circular);

}  // namespace ris::cloud
