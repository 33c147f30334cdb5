// The 3D pipeline written the straightforward way (reference.h).
#include <numeric>

#include <pcl/common/common.h>
#include <pcl/common/io.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "cloud/segmentation_detail.h"
#include "reference/reference.h"
#include "ris/cloud/features.h"

namespace ris::cloud {

using namespace detail;

CloudSegmentation segment_cloud_naive(const ColorCloud& cloud, const CloudSegmentationParams& params,
                                      const std::optional<vision::PinholeIntrinsics>& intrinsics) {
  params.validate();
  CloudSegmentation out;
  reset(out, cloud.size());

  // NaN removal: a copy of the finite points and their input indices.
  auto finite = std::make_shared<ColorCloud>();
  pcl::Indices finite_index;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (finite_xyz(cloud[i])) {
      finite->push_back(cloud[i]);
      finite_index.push_back(static_cast<pcl::index_t>(i));
    }
  }
  out.finite_points = finite->size();

  // Voxel grid (pcl::VoxelGrid), keeping the leaf layout to find each finite point's voxel.
  auto voxels = std::make_shared<ColorCloud>();
  std::vector<int> point_voxel(finite->size());
  bool downsampled = false;
  if (params.voxel_leaf_m > 0.0 && !finite->empty()) {
    Eigen::Vector4f lo, hi;
    pcl::getMinMax3D(*finite, lo, hi);
    check_voxel_count(params.voxel_leaf_m, lo.head<3>(), hi.head<3>());
    pcl::VoxelGrid<Point> grid;
    grid.setInputCloud(finite);
    const auto leaf = static_cast<float>(params.voxel_leaf_m);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.setSaveLeafLayout(true);
    grid.filter(*voxels);
    for (std::size_t k = 0; k < finite->size(); ++k) point_voxel[k] = grid.getCentroidIndex((*finite)[k]);
    downsampled = true;
  } else {
    *voxels = *finite;
  }
  if (!downsampled) std::iota(point_voxel.begin(), point_voxel.end(), 0);
  out.voxel_points = voxels->size();
  out.resolution_m = resolution_for(cloud, out.finite_points, params, intrinsics);
  out.cluster_tolerance_m = params.cluster_tolerance * out.resolution_m;

  // Background planes: a fresh model per plane, and a copy of the rest of the cloud after each.
  ColorCloud::Ptr rest = voxels;
  std::vector<int> rest_voxel(voxels->size());  // voxel of each point of `rest`
  std::iota(rest_voxel.begin(), rest_voxel.end(), 0);
  for (int plane = 0; plane < params.max_planes && rest->size() >= static_cast<std::size_t>(params.min_plane_points);
       ++plane) {
    auto model = std::make_shared<SeededPlaneModel>(rest);
    pcl::RandomSampleConsensus<Point> ransac(model);
    Eigen::VectorXf coefficients;
    auto inliers = std::make_shared<pcl::Indices>();
    if (!fit_plane(model, ransac, params, plane, coefficients, *inliers)) break;
    if (!dominant(inliers->size(), rest->size(), params)) break;
    out.planes.push_back(removed_plane(coefficients, inliers->size()));
    auto next = std::make_shared<ColorCloud>();
    pcl::ExtractIndices<Point> extract;
    extract.setInputCloud(rest);
    extract.setIndices(inliers);
    extract.setNegative(true);
    extract.filter(*next);
    std::vector<int> next_voxel;
    std::vector<bool> is_inlier(rest->size(), false);
    for (const pcl::index_t i : *inliers) is_inlier[static_cast<std::size_t>(i)] = true;
    for (std::size_t i = 0; i < rest->size(); ++i) {
      if (!is_inlier[i]) next_voxel.push_back(rest_voxel[i]);
    }
    rest = next;
    rest_voxel = next_voxel;
  }
  out.remaining_points = rest->size();

  // Euclidean clustering of the rest.
  std::vector<pcl::PointIndices> clusters;
  if (!rest->empty()) {
    pcl::EuclideanClusterExtraction<Point> extraction;
    extraction.setClusterTolerance(out.cluster_tolerance_m);
    extraction.setMinClusterSize(params.min_cluster_points);
    extraction.setMaxClusterSize(params.max_cluster_points);
    extraction.setSearchMethod(std::make_shared<pcl::search::KdTree<Point>>());
    extraction.setInputCloud(rest);
    extraction.extract(clusters);
  }

  // Each cluster's voxels, then its input points.
  std::vector<int> voxel_cluster(voxels->size(), -1);
  std::vector<pcl::Indices> cluster_voxels(clusters.size());
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    for (const pcl::index_t i : clusters[c].indices) {
      const int v = rest_voxel[static_cast<std::size_t>(i)];
      voxel_cluster[static_cast<std::size_t>(v)] = static_cast<int>(c);
      cluster_voxels[c].push_back(v);
    }
  }
  std::vector<pcl::Indices> object_points(clusters.size());
  for (std::size_t k = 0; k < finite->size(); ++k) {
    const int c = voxel_cluster[static_cast<std::size_t>(point_voxel[k])];
    if (c >= 0 && !on_removed_plane((*finite)[k], out.planes, params.plane_distance_m)) {
      object_points[static_cast<std::size_t>(c)].push_back(finite_index[k]);
    }
  }
  for (std::size_t c = 0; c < clusters.size(); ++c) {
    if (object_points[c].empty()) continue;
    // A copy of the object's points, measured on its own.
    ColorCloud object_cloud;
    pcl::copyPointCloud(cloud, object_points[c], object_cloud);
    pcl::Indices all(object_cloud.size());
    std::iota(all.begin(), all.end(), 0);
    CloudFeatures f = compute_cloud_features(object_cloud, all, params.hue_statistics);
    CloudObject obj;
    obj.features = std::move(f.features);
    obj.centroid = f.centroid;
    obj.box = f.box;
    obj.voxels = cluster_voxels[c].size();
    obj.indices = object_points[c];
    obj.points = obj.indices.size();
    if (params.mesh) {
      std::sort(cluster_voxels[c].begin(), cluster_voxels[c].end());
      obj.mesh = build_mesh(*voxels, cluster_voxels[c], params, out.resolution_m);
    }
    out.objects.push_back(std::move(obj));
  }
  finish_objects(out);
  return out;
}

}  // namespace ris::cloud
