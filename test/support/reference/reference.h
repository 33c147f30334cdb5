// Straightforward implementations of what ris computes fast: the references the tests compare the fast code
// against, and the baselines the benchmarks measure it against in the same run. Built for the tests and the
// benchmarks only (the ris_reference target); not part of the installed libraries.
#pragma once

#include <cstddef>
#include <optional>

#include <opencv2/core/mat.hpp>

#include "ris/cloud/segmentation.h"
#include "ris/execution/feature_trajectory.h"
#include "ris/vision/camera.h"
#include "ris/vision/image_segmentation.h"

namespace ris::vision {

/// The 2D pipeline written the straightforward way: OpenCV's split/subtract/inRange for the mask, a full-frame
/// mask per object, cv::moments, and cv::meanStdDev over full-frame float RGB and HSV images. Allocates
/// everything per call; Canny's edge pixels count fully and hue statistics are linear (as the thesis measured
/// them), whatever `params` says.
ImageSegmentation segment_reference(const cv::Mat& bgr, const SegmentationParams& params);

}  // namespace ris::vision

namespace ris::cloud {

/// The 3D pipeline written the straightforward way, as with stock PCL at the time of the thesis: a copy of the
/// cloud per stage (pcl::removeNaNFromPointCloud, pcl::VoxelGrid, pcl::ExtractIndices after each plane,
/// pcl::EuclideanClusterExtraction on the remaining cloud), fresh allocations on every call. It gives the same
/// result as CloudSegmenter up to the floating-point rounding of the voxel centroids (pcl::VoxelGrid sums in
/// float). Throws InputError when `params` does not validate or voxel_leaf_m is too small for the cloud (as
/// CloudSegmenter::segment).
CloudSegmentation segment_cloud_naive(const ColorCloud& cloud, const CloudSegmentationParams& params,
                                      const std::optional<vision::PinholeIntrinsics>& intrinsics = std::nullopt);

}  // namespace ris::cloud

namespace ris::execution {

/// The normalized DTW cost by the textbook recurrence over the full N × M accumulated cost matrix (cells
/// outside the Sakoe–Chiba band infinite).
double dtw_reference(const double* x, std::size_t n, const double* y, std::size_t m, double window = 1.0);
/// The joint mode by the textbook recurrence (no band).
double dtw_joint_reference(const FeatureTrajectory& a, const FeatureTrajectory& b);

}  // namespace ris::execution
