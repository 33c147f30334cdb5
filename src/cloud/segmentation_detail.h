// Pieces shared by CloudSegmenter and the straightforward reference pipeline of the tests and benchmarks
// (test/support/reference): not installed.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <pcl/PolygonMesh.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>

#include "ris/cloud/segmentation.h"

namespace ris::cloud::detail {

using Point = pcl::PointXYZRGB;

// The plane model of PCL with its generator reseeded per frame and plane. PCL 1.13 seeds its sample consensus
// generators with a constant (12345) and offers no setter; rng_alg_ is the protected boost::mt19937 behind the
// sample draws.
class SeededPlaneModel : public pcl::SampleConsensusModelPlane<Point> {
 public:
  using Ptr = std::shared_ptr<SeededPlaneModel>;
  explicit SeededPlaneModel(const ColorCloud::ConstPtr& cloud) : pcl::SampleConsensusModelPlane<Point>(cloud) {}
  void reseed(std::uint32_t seed) { rng_alg_.seed(seed); }
};

bool finite_xyz(const Point& p);
bool fit_plane(const SeededPlaneModel::Ptr& model, pcl::RandomSampleConsensus<Point>& ransac,
               const CloudSegmentationParams& params, int plane, Eigen::VectorXf& coefficients,
               pcl::Indices& inliers);
bool dominant(std::size_t inliers, std::size_t remaining, const CloudSegmentationParams& params);
RemovedPlane removed_plane(const Eigen::VectorXf& c, std::size_t inliers);
bool on_removed_plane(const Point& p, const std::vector<RemovedPlane>& planes, double distance);
double resolution_for(const ColorCloud& cloud, std::size_t finite_points, const CloudSegmentationParams& params,
                      const std::optional<vision::PinholeIntrinsics>& intrinsics);
std::shared_ptr<pcl::PolygonMesh> build_mesh(const ColorCloud& cloud, const pcl::Indices& cluster,
                                             const CloudSegmentationParams& params, double resolution);
void finish_objects(CloudSegmentation& out);
void reset(CloudSegmentation& out, std::size_t input_points);
void check_voxel_count(double leaf, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi);

}  // namespace ris::cloud::detail
