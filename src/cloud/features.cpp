#include "ris/cloud/features.h"
#include "ris/features/names.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ris/core/error.h"

namespace ris::cloud {

namespace fn = features::name;

features::FeatureSchema cloud_feature_schema() {
  std::vector<features::FeatureDef> defs = {
      {fn::centroid_x, "m", -2.0, 2.0, false}, {fn::centroid_y, "m", -1.5, 1.5, false},
      {"centroid_z", "m", 0.0, 4.0, false},  {"axis_max", "m", 0.0, 1.0, false},
      {"axis_mid", "m", 0.0, 1.0, false},    {"axis_min", "m", 0.0, 1.0, false},
      {"volume", "m^3", 0.0, 0.05, false},
  };
  const auto color = vision::color_feature_defs();  // in vision::ColorFeatures order
  defs.insert(defs.end(), color.begin(), color.end());
  return features::FeatureSchema(std::move(defs));
}

CloudFeatures compute_cloud_features(const pcl::PointCloud<pcl::PointXYZRGB>& cloud, const pcl::Indices& indices,
                                     vision::HueStatistics hue) {
  if (indices.empty()) throw InputError("compute_cloud_features: no point indices given (expected at least one)");
  const auto n_points = static_cast<pcl::index_t>(cloud.size());

  // Mean and colour statistics in one pass; the covariance about the mean in a second (numerically stable).
  vision::ColorAccumulator color(hue);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const pcl::index_t i : indices) {
    if (i < 0 || i >= n_points) {
      throw InputError("compute_cloud_features: point index " + std::to_string(i) + " outside the cloud of " +
                       std::to_string(n_points) + " points");
    }
    const pcl::PointXYZRGB& p = cloud[static_cast<std::size_t>(i)];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      throw InputError("compute_cloud_features: point " + std::to_string(i) + " is not finite");
    }
    sum += Eigen::Vector3d(p.x, p.y, p.z);
    color.add(p.r, p.g, p.b);
  }
  const double n = static_cast<double>(indices.size());
  CloudFeatures out;
  out.centroid = sum / n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const pcl::index_t i : indices) {
    const pcl::PointXYZRGB& p = cloud[static_cast<std::size_t>(i)];
    const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - out.centroid;
    cov.noalias() += d * d.transpose();
  }
  cov /= n;

  // Principal axes, each with its largest component positive so that the result does not depend on the solver.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes = eig.eigenvectors();
  for (int k = 0; k < 3; ++k) {
    Eigen::Index big = 0;
    axes.col(k).cwiseAbs().maxCoeff(&big);
    if (axes(big, k) < 0.0) axes.col(k) = -axes.col(k);
  }
  // Extent of the points along each axis.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const pcl::index_t i : indices) {
    const pcl::PointXYZRGB& p = cloud[static_cast<std::size_t>(i)];
    const Eigen::Vector3d q = axes.transpose() * (Eigen::Vector3d(p.x, p.y, p.z) - out.centroid);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Eigen::Vector3d extent = hi - lo;
  const Eigen::Vector3d mid_local = 0.5 * (hi + lo);
  // Order the axes by decreasing extent (stable, so ties keep the eigenvalue order), then make the frame
  // right-handed by recomputing the last axis.
  std::array<int, 3> order = {0, 1, 2};
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return extent[a] > extent[b]; });
  for (int k = 0; k < 3; ++k) {
    out.box.rotation.col(k) = axes.col(order[static_cast<std::size_t>(k)]);
    out.box.extents[k] = extent[order[static_cast<std::size_t>(k)]];
  }
  out.box.rotation.col(2) = out.box.rotation.col(0).cross(out.box.rotation.col(1));
  out.box.centre = out.centroid + axes * mid_local;

  out.features.resize(static_cast<Eigen::Index>(kCloudFeatureCount));
  out.features.head<3>() = out.centroid;
  out.features.segment<3>(kCloudAxisMax) = out.box.extents;
  out.features[kCloudVolume] = out.box.volume();
  const vision::ColorFeatures c = color.finish();
  for (std::size_t k = 0; k < c.size(); ++k) out.features[kCloudColorFirst + static_cast<Eigen::Index>(k)] = c[k];
  return out;
}

}  // namespace ris::cloud
