// Object segmentation in 3D camera images (thesis 4.1.2): remove bogus (NaN) points, downsample with a voxel
// grid whose voxels are approximated by the centroid of their points, remove the background planes found by
// RANSAC while a dominant plane remains, gather the rest into objects by Euclidean clustering with a distance
// threshold relative to the sensor's resolution, and measure each object (cloud_features.h); optionally
// triangulate each object with the greedy projection algorithm. The object nearest the optical axis is the
// one at the "centre of the robot's gaze".
//
// Conventions: points are in the camera optical frame of camera.h (x right, y down, z forward) in metres.
// "Points" counts of the plane and clustering stages are points of the voxelized cloud (voxel centroids), or
// of the finite input points when the voxel grid is off; an object's own points and features are the finite
// *input* points that fall in its voxels (less those within the plane threshold of a removed plane), so that
// its centroid is the mean of what the sensor measured rather than of the voxel centroids.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/types.h>

#include "ris/core/config.h"
#include "ris/vision/camera.h"
#include "ris/cloud/features.h"
#include "ris/vision/color.h"

namespace ris::cloud {

/// The input of the 3D segmentation: coloured points in the camera frame [m], organized (width × height, NaN
/// where the sensor saw nothing) or not.
using ColorCloud = pcl::PointCloud<pcl::PointXYZRGB>;

/// Parameters of the 3D segmentation pipeline. Defaults suit a Kinect-like sensor looking at a table 0.5–2 m away.
struct CloudSegmentationParams {
  // Voxel grid.
  double voxel_leaf_m = 0.01;  ///< Voxel side [m]; 0 disables the voxel grid (every finite point is kept).

  // Background planes (RANSAC).
  double plane_distance_m = 0.01;  ///< RANSAC inlier threshold: distance to the plane [m].
  int plane_max_iterations = 200;  ///< Upper bound on RANSAC iterations per plane [iterations].
  double plane_probability = 0.99;  ///< RANSAC's wanted probability of drawing one outlier-free sample, in (0, 1).
  double min_plane_fraction = 0.3;  ///< A plane is background when it holds at least this fraction of the points
                                    ///< still remaining [0, 1] ...
  int min_plane_points = 500;       ///< ... and at least this many of them [points of the voxelized cloud: with
                                    ///< 1 cm voxels, 0.05 m²; raise it with the voxel grid off, or the faces
                                    ///< of large objects count as background].
  int max_planes = 3;               ///< At most this many planes are removed per frame [planes]; 0 removes none.

  // Euclidean clustering.
  double resolution_m = 0.0;       ///< Sensor resolution [m]; 0 estimates it per frame: the larger of the voxel
                                   ///< leaf and the sensor's spacing at the median depth (median z / min(fx, fy)
                                   ///< with intrinsics; else the median nearest-neighbour distance, taken on an
                                   ///< organized cloud as the distance from each pixel to the nearer of its right
                                   ///< and lower neighbours).
  double cluster_tolerance = 2.0;  ///< Clustering distance threshold as a multiple of the resolution [-].
  int min_cluster_points = 20;     ///< Smaller clusters are dropped as noise [points].
  int max_cluster_points = 100000;  ///< Larger clusters are dropped [points].

  // Optional triangle mesh per object (greedy projection triangulation on the object's voxel points).
  bool mesh = false;                 ///< Build a mesh per object.
  double mesh_radius = 3.0;          ///< Triangle edge search radius as a multiple of the resolution [-].
  double mesh_mu = 2.5;              ///< Maximum edge length relative to the nearest neighbour's distance [-].
  int mesh_max_neighbours = 100;     ///< Neighbours searched per vertex [points].
  int mesh_normal_neighbours = 20;   ///< Neighbours used to estimate each vertex normal [points].

  vision::HueStatistics hue_statistics = vision::HueStatistics::circular;  ///< How the hue features are averaged.
  std::uint64_t seed = 1;  ///< RANSAC seed: the same cloud and seed give the same result. Plane k of a frame
                           ///< draws its samples from PCL's boost::mt19937 reseeded with SplitMix64(seed, k)
                           ///< (PCL 1.13 itself always seeds it with 12345 and has no setter).

  /// Throws InputError naming the first field out of range and its value.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("voxel_leaf_m", voxel_leaf_m)("plane_distance_m", plane_distance_m)("plane_max_iterations", plane_max_iterations)(
        "plane_probability", plane_probability)("min_plane_fraction", min_plane_fraction)(
        "min_plane_points", min_plane_points)("max_planes", max_planes)("resolution_m", resolution_m)(
        "cluster_tolerance", cluster_tolerance)("min_cluster_points", min_cluster_points)(
        "max_cluster_points", max_cluster_points)("mesh", mesh)("mesh_radius", mesh_radius)("mesh_mu", mesh_mu)(
        "mesh_max_neighbours", mesh_max_neighbours)("mesh_normal_neighbours", mesh_normal_neighbours)(
        "hue_statistics", hue_statistics, vision::kHueStatistics)("seed", seed);
  }
  /// Every field by name; hue_statistics as "circular" or "linear".
  nlohmann::json to_json() const { return config::to_json(*this); }
  /// Reads any subset of the fields (the rest keep their defaults); throws InputError naming an unknown field,
  /// a field of the wrong type, or (through validate()) a value out of range.
  static CloudSegmentationParams from_json(const nlohmann::json& j, const std::string& path = "cloud_segmentation") {
    return config::from_json<CloudSegmentationParams>(j, path);
  }
};

/// One background plane removed by RANSAC.
struct RemovedPlane {
  Eigen::Vector4d coefficients = Eigen::Vector4d::Zero();  ///< (a, b, c, d): a x + b y + c z + d = 0 with a unit
                                                           ///< normal pointing to the camera (d >= 0) [-, m].
  std::size_t inliers = 0;                                 ///< Points removed with it.
};

/// One object found in the cloud.
struct CloudObject {
  std::size_t index = 0;       ///< Position in CloudSegmentation::objects.
  std::size_t points = 0;      ///< Finite input points of the object (= indices.size()).
  std::size_t voxels = 0;      ///< Points of the clustered (voxelized) cloud in its cluster.
  Eigen::VectorXd features;    ///< cloud_feature_schema() order.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< Mean of the object's input points [m], camera frame.
  OrientedBox box;             ///< PCA-oriented bounding box of its input points.
  bool at_gaze = false;        ///< True for the one object nearest the optical axis (smallest angle to +z).
  double gaze_angle_rad = 0.0;  ///< Angle between the centroid and the optical axis +z [rad].
  pcl::Indices indices;        ///< The object's points as indices into the input cloud, ascending (for an
                               ///< organized cloud, index = v * width + u).
  std::shared_ptr<pcl::PolygonMesh> mesh;  ///< Its triangle mesh (vertices: its voxel points, with normals and
                                           ///< colour) when CloudSegmentationParams::mesh; null otherwise.
};

/// The result of one frame. Empty, NaN-only and all-plane clouds give zero objects; this is not an error.
struct CloudSegmentation {
  std::size_t input_points = 0;      ///< Points of the input cloud (width × height).
  std::size_t finite_points = 0;     ///< Points with finite x, y, z.
  std::size_t voxel_points = 0;      ///< Points after the voxel grid (= finite_points when it is off).
  std::vector<RemovedPlane> planes;  ///< Background planes, in the order they were removed.
  std::size_t remaining_points = 0;  ///< Voxel points left after the plane removal.
  double resolution_m = 0.0;         ///< Resolution used [m] (given or estimated; 0 when nothing was finite).
  double cluster_tolerance_m = 0.0;  ///< Clustering distance threshold used [m].
  std::vector<CloudObject> objects;  ///< Sorted by decreasing points, then increasing centroid x, y, z.
  std::optional<std::size_t> gaze_index;  ///< Index of the object at the centre of the gaze; none without objects.
};

/// The segmentation pipeline. It works on index lists into one voxelized cloud instead of copying the cloud
/// between stages: one pass drops the NaN points and finds the bounds, a hash table groups the points into
/// voxels (the same voxels, in the same order, as pcl::VoxelGrid; centroids summed in double), RANSAC
/// (pcl::RandomSampleConsensus with pcl::SampleConsensusModelPlane) runs on the remaining indices and Euclidean
/// clustering (pcl::extractEuclideanClusters) on what is left. It keeps its working buffers (voxel table, index
/// lists, RANSAC model, search tree) between calls, so that a stream of frames of similar size does not
/// reallocate. Estimating the resolution of an unorganized cloud without intrinsics builds a k-d tree of all its
/// finite points (about 40 ms for 250k points on a slow machine): give intrinsics or resolution_m on a stream.
/// Not thread-safe: use one segmenter per thread.
class CloudSegmenter {
 public:
  /// Throws InputError when `params` does not validate.
  explicit CloudSegmenter(const CloudSegmentationParams& params = {});
  ~CloudSegmenter();
  /// Moves the buffers; a moved-from segmenter may only be assigned to or destroyed.
  CloudSegmenter(CloudSegmenter&&) noexcept;
  CloudSegmenter& operator=(CloudSegmenter&&) noexcept;
  CloudSegmenter(const CloudSegmenter&) = delete;
  CloudSegmenter& operator=(const CloudSegmenter&) = delete;

  /// The validated parameters it was built with.
  const CloudSegmentationParams& params() const { return params_; }

  /// Segments one frame into `out`, reusing its storage. `intrinsics` of the camera that produced the cloud,
  /// when known, sets the estimated resolution (see CloudSegmentationParams::resolution_m). Throws InputError
  /// naming voxel_leaf_m when the grid over the cloud's extent would need more than 2^31 voxels (pcl::VoxelGrid's
  /// index limit).
  void segment(const ColorCloud& cloud, CloudSegmentation& out,
               const std::optional<vision::PinholeIntrinsics>& intrinsics = std::nullopt);
  /// The same, returning a fresh result.
  CloudSegmentation segment(const ColorCloud& cloud, const std::optional<vision::PinholeIntrinsics>& intrinsics = std::nullopt);

 private:
  struct Work;
  CloudSegmentationParams params_;
  std::unique_ptr<Work> work_;
};

}  // namespace ris::cloud
