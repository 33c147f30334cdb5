#include "ris/cloud/segmentation.h"

#include <algorithm>
#include <fmt/format.h>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>
#include <pcl/common/common.h>
#include <pcl/common/io.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/surface/gp3.h>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "segmentation_detail.h"

namespace ris::cloud {

// ---------------------------------------------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------------------------------------------

namespace {

// "cloud_segmentation.<field>: expected <expected>, got <value>", the format of the JSON reader's messages.
[[noreturn]] void out_of_range(const char* field, const std::string& value, const std::string& expected) {
  config::fail(std::string("cloud_segmentation.") + field, expected, value);
}

// The shortest text that reads back as `v` ("nan", "inf", "-inf" for the non-finite values).
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return nlohmann::json(v).dump();
}

}  // namespace

void CloudSegmentationParams::validate() const {
  if (!(std::isfinite(voxel_leaf_m) && voxel_leaf_m >= 0.0)) {
    out_of_range("voxel_leaf_m", num(voxel_leaf_m), "a finite size >= 0 m (0 disables the voxel grid)");
  }
  if (!(std::isfinite(plane_distance_m) && plane_distance_m > 0.0)) {
    out_of_range("plane_distance_m", num(plane_distance_m), "a finite distance > 0 m");
  }
  if (plane_max_iterations < 1) out_of_range("plane_max_iterations", std::to_string(plane_max_iterations), ">= 1");
  if (!(plane_probability > 0.0 && plane_probability < 1.0)) {
    out_of_range("plane_probability", num(plane_probability), "a probability in (0, 1)");
  }
  if (!(min_plane_fraction >= 0.0 && min_plane_fraction <= 1.0)) {
    out_of_range("min_plane_fraction", num(min_plane_fraction), "a fraction in [0, 1]");
  }
  if (min_plane_points < 3) out_of_range("min_plane_points", std::to_string(min_plane_points), ">= 3 points");
  if (max_planes < 0) out_of_range("max_planes", std::to_string(max_planes), ">= 0");
  if (!(std::isfinite(resolution_m) && resolution_m >= 0.0)) {
    out_of_range("resolution_m", num(resolution_m), "a finite resolution >= 0 m (0 estimates it)");
  }
  if (!(std::isfinite(cluster_tolerance) && cluster_tolerance > 0.0)) {
    out_of_range("cluster_tolerance", num(cluster_tolerance), "a finite multiple of the resolution > 0");
  }
  if (min_cluster_points < 1) out_of_range("min_cluster_points", std::to_string(min_cluster_points), ">= 1 point");
  if (max_cluster_points < min_cluster_points) {
    out_of_range("max_cluster_points", std::to_string(max_cluster_points),
                 ">= min_cluster_points (" + std::to_string(min_cluster_points) + ")");
  }
  if (!(std::isfinite(mesh_radius) && mesh_radius > 0.0)) {
    out_of_range("mesh_radius", num(mesh_radius), "a finite multiple of the resolution > 0");
  }
  if (!(std::isfinite(mesh_mu) && mesh_mu > 0.0)) out_of_range("mesh_mu", num(mesh_mu), "a finite value > 0");
  if (mesh_max_neighbours < 3) out_of_range("mesh_max_neighbours", std::to_string(mesh_max_neighbours), ">= 3");
  if (mesh_normal_neighbours < 3) {
    out_of_range("mesh_normal_neighbours", std::to_string(mesh_normal_neighbours), ">= 3");
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Stages shared by both pipelines
// ---------------------------------------------------------------------------------------------------------------

namespace detail {

using Point = pcl::PointXYZRGB;

bool finite_xyz(const Point& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z); }


// A well-mixed 32-bit seed for plane `plane` of a frame segmented with `seed`.
std::uint32_t plane_seed(std::uint64_t seed, int plane) {
  return static_cast<std::uint32_t>(derive_seed(seed, static_cast<std::uint64_t>(plane)) >> 32);
}

// One RANSAC plane among the `model`'s current indices: the best sample's model refined by least squares on
// its inliers, then the inliers of the refined plane. False when no plane could be fitted.
bool fit_plane(const SeededPlaneModel::Ptr& model, pcl::RandomSampleConsensus<Point>& ransac,
               const CloudSegmentationParams& params, int plane, Eigen::VectorXf& coefficients,
               pcl::Indices& inliers) {
  model->reseed(plane_seed(params.seed, plane));
  ransac.setDistanceThreshold(params.plane_distance_m);
  ransac.setMaxIterations(params.plane_max_iterations);
  ransac.setProbability(params.plane_probability);
  if (!ransac.computeModel()) return false;
  Eigen::VectorXf raw;
  ransac.getModelCoefficients(raw);
  ransac.getInliers(inliers);
  if (raw.size() != 4 || inliers.size() < 3) return false;
  model->optimizeModelCoefficients(inliers, raw, coefficients);
  model->selectWithinDistance(coefficients, params.plane_distance_m, inliers);
  return true;
}

// Whether a plane of `inliers` among `remaining` points is a dominant (background) plane.
bool dominant(std::size_t inliers, std::size_t remaining, const CloudSegmentationParams& params) {
  return inliers >= static_cast<std::size_t>(params.min_plane_points) &&
         static_cast<double>(inliers) >= params.min_plane_fraction * static_cast<double>(remaining);
}

RemovedPlane removed_plane(const Eigen::VectorXf& c, std::size_t inliers) {
  RemovedPlane plane;
  plane.coefficients = c.head<4>().cast<double>();
  const double norm = plane.coefficients.head<3>().norm();
  if (norm > 0.0) plane.coefficients /= norm;
  if (plane.coefficients[3] < 0.0) plane.coefficients = -plane.coefficients;
  plane.inliers = inliers;
  return plane;
}

// True when `p` lies within the inlier band of a removed plane: such input points in an object's voxel are
// table, not object.
bool on_removed_plane(const Point& p, const std::vector<RemovedPlane>& planes, double distance) {
  for (const RemovedPlane& plane : planes) {
    const Eigen::Vector4d& c = plane.coefficients;
    if (std::abs(c[0] * p.x + c[1] * p.y + c[2] * p.z + c[3]) <= distance) return true;
  }
  return false;
}

double median(std::vector<double>& v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// The clustering resolution [m] (CloudSegmentationParams::resolution_m). Estimates look at a deterministic
// subsample of about 16k points.
double resolution_for(const ColorCloud& cloud, std::size_t finite_points, const CloudSegmentationParams& params,
                      const std::optional<vision::PinholeIntrinsics>& intrinsics) {
  if (params.resolution_m > 0.0) return params.resolution_m;
  if (finite_points == 0) return 0.0;
  constexpr std::size_t kSamples = 16384;
  const std::size_t n = cloud.size();
  const std::size_t stride = std::max<std::size_t>(1, n / kSamples);
  std::vector<double> samples;
  double spacing = 0.0;
  if (intrinsics) {
    // The footprint of one pixel at the median depth.
    for (std::size_t i = 0; i < n; i += stride) {
      if (finite_xyz(cloud[i])) samples.push_back(cloud[i].z);
    }
    if (samples.empty()) {  // the subsample missed every finite point: look at all of them
      for (const Point& p : cloud) {
        if (finite_xyz(p)) samples.push_back(p.z);
      }
    }
    spacing = median(samples) / std::min(intrinsics->fx, intrinsics->fy);
  } else if (cloud.isOrganized() && cloud.width > 1 && cloud.height > 1) {
    // The nearest neighbour among the pixel grid's: the median distance from a finite pixel to the nearer of its
    // finite right and lower neighbours.
    const std::size_t w = cloud.width;
    for (std::size_t i = 0; i + w + 1 < n; i += stride) {
      const Point& a = cloud[i];
      if ((i + 1) % w == 0 || !finite_xyz(a)) continue;
      double d = std::numeric_limits<double>::infinity();
      for (const std::size_t j : {i + 1, i + w}) {
        if (finite_xyz(cloud[j])) d = std::min<double>(d, (a.getVector3fMap() - cloud[j].getVector3fMap()).norm());
      }
      if (std::isfinite(d)) samples.push_back(d);
    }
    spacing = median(samples);
  }
  if (spacing <= 0.0 && finite_points > 1) {
    // The median nearest-neighbour distance (an unorganized cloud without intrinsics).
    auto finite = std::make_shared<ColorCloud>();
    finite->reserve(finite_points);
    for (const Point& p : cloud) {
      if (finite_xyz(p)) finite->push_back(p);
    }
    pcl::search::KdTree<Point> tree;
    tree.setInputCloud(finite);
    pcl::Indices nn(2);
    std::vector<float> d2(2);
    const std::size_t query_stride = std::max<std::size_t>(1, finite->size() / 2048);
    for (std::size_t i = 0; i < finite->size(); i += query_stride) {
      if (tree.nearestKSearch((*finite)[i], 2, nn, d2) == 2) samples.push_back(std::sqrt(d2[1]));
    }
    spacing = median(samples);
  }
  return std::max(params.voxel_leaf_m, spacing);
}

// The greedy projection triangulation of the clustered points `cluster` of `cloud`, normals from their
// `mesh_normal_neighbours` nearest neighbours, oriented to the camera at the origin.
std::shared_ptr<pcl::PolygonMesh> build_mesh(const ColorCloud& cloud, const pcl::Indices& cluster,
                                             const CloudSegmentationParams& params, double resolution) {
  auto points = std::make_shared<ColorCloud>();
  pcl::copyPointCloud(cloud, cluster, *points);
  auto mesh = std::make_shared<pcl::PolygonMesh>();
  if (points->size() < 3) return mesh;
  pcl::NormalEstimation<Point, pcl::Normal> estimation;
  estimation.setInputCloud(points);
  estimation.setSearchMethod(std::make_shared<pcl::search::KdTree<Point>>());
  estimation.setKSearch(std::min<int>(params.mesh_normal_neighbours, static_cast<int>(points->size())));
  estimation.setViewPoint(0.0f, 0.0f, 0.0f);
  pcl::PointCloud<pcl::Normal> normals;
  estimation.compute(normals);
  auto with_normals = std::make_shared<pcl::PointCloud<pcl::PointXYZRGBNormal>>();
  pcl::concatenateFields(*points, normals, *with_normals);

  pcl::GreedyProjectionTriangulation<pcl::PointXYZRGBNormal> gp3;
  gp3.setSearchRadius(params.mesh_radius * resolution);
  gp3.setMu(params.mesh_mu);
  gp3.setMaximumNearestNeighbors(params.mesh_max_neighbours);
  gp3.setMaximumSurfaceAngle(std::numbers::pi / 4.0);  // 45°: neighbours whose normals deviate more are not connected
  gp3.setMinimumAngle(std::numbers::pi / 18.0);        // 10°
  gp3.setMaximumAngle(2.0 * std::numbers::pi / 3.0);   // 120°
  gp3.setNormalConsistency(false);
  gp3.setInputCloud(with_normals);
  gp3.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZRGBNormal>>());
  gp3.reconstruct(*mesh);
  return mesh;
}

// Sorts the objects (decreasing points, then increasing centroid x, y, z), numbers them and marks the one at
// the centre of the gaze.
void finish_objects(CloudSegmentation& out) {
  std::sort(out.objects.begin(), out.objects.end(), [](const CloudObject& a, const CloudObject& b) {
    if (a.points != b.points) return a.points > b.points;
    for (int k = 0; k < 3; ++k) {
      if (a.centroid[k] != b.centroid[k]) return a.centroid[k] < b.centroid[k];
    }
    return false;
  });
  out.gaze_index.reset();
  for (std::size_t i = 0; i < out.objects.size(); ++i) {
    CloudObject& o = out.objects[i];
    o.index = i;
    o.at_gaze = false;
    o.gaze_angle_rad = std::atan2(o.centroid.head<2>().norm(), o.centroid.z());
    if (!out.gaze_index || o.gaze_angle_rad < out.objects[*out.gaze_index].gaze_angle_rad) out.gaze_index = i;
  }
  if (out.gaze_index) out.objects[*out.gaze_index].at_gaze = true;
}

void reset(CloudSegmentation& out, std::size_t input_points) {
  out.input_points = input_points;
  out.finite_points = out.voxel_points = out.remaining_points = 0;
  out.planes.clear();
  out.resolution_m = out.cluster_tolerance_m = 0.0;
  out.gaze_index.reset();
}

// Throws InputError when a voxel grid of `leaf` over the box [lo, hi] would need more voxels than pcl::VoxelGrid's
// 32-bit index holds (PCL would then silently keep every point), naming the leaf and the extent.
void check_voxel_count(double leaf, const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) {
  const double inv = static_cast<double>(1.0f / static_cast<float>(leaf));
  double cells = 1.0;
  for (int k = 0; k < 3; ++k) cells *= std::floor((double(hi[k]) - double(lo[k])) * inv) + 1.0;
  if (!(cells <= static_cast<double>(std::numeric_limits<std::int32_t>::max())))
    throw InputError(fmt::format(
        "voxel_leaf_m = {} m is too small for this cloud ({:.3g} x {:.3g} x {:.3g} m): {:.3g} voxels exceed 2^31; use a "
        "larger leaf, or 0 to turn the voxel grid off",
        leaf, hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], cells));
}

// The voxel geometry of pcl::VoxelGrid, computed exactly as it does (in float), so that both pipelines put every
// point in the same voxel and order the voxels alike.
struct VoxelFrame {
  float inverse_leaf = 0.0f;
  Eigen::Vector3i min_b = Eigen::Vector3i::Zero();
  std::int64_t mul_y = 0, mul_z = 0;
  void init(float leaf, const Eigen::Vector3f& min_p, const Eigen::Vector3f& max_p) {
    // pcl::VoxelGrid::setLeafSize stores 1 / leaf as a float.
    inverse_leaf = 1.0f / leaf;
    Eigen::Vector3i max_b;
    for (int k = 0; k < 3; ++k) {
      min_b[k] = static_cast<int>(std::floor(min_p[k] * inverse_leaf));
      max_b[k] = static_cast<int>(std::floor(max_p[k] * inverse_leaf));
    }
    mul_y = static_cast<std::int64_t>(max_b[0]) - min_b[0] + 1;
    mul_z = mul_y * (static_cast<std::int64_t>(max_b[1]) - min_b[1] + 1);
  }
  std::int64_t key(const Point& p) const {
    const auto i = static_cast<std::int64_t>(std::floor(p.x * inverse_leaf) - static_cast<float>(min_b[0]));
    const auto j = static_cast<std::int64_t>(std::floor(p.y * inverse_leaf) - static_cast<float>(min_b[1]));
    const auto k = static_cast<std::int64_t>(std::floor(p.z * inverse_leaf) - static_cast<float>(min_b[2]));
    return i + j * mul_y + k * mul_z;
  }
};

}  // namespace detail

using namespace detail;

// ---------------------------------------------------------------------------------------------------------------
// The reusing pipeline
// ---------------------------------------------------------------------------------------------------------------

struct CloudSegmenter::Work {
  // Per finite input point: its input index and its voxel.
  std::vector<pcl::index_t> finite;
  std::vector<std::int64_t> point_key;
  std::vector<std::int32_t> point_voxel;
  // Open-addressing hash table from voxel key to voxel (in order of first appearance); keys are >= 0.
  std::vector<std::int64_t> slot_key;
  std::vector<std::int32_t> slot_voxel;
  int slot_shift = 64;
  // Per voxel, in order of first appearance: key and sums.
  struct Sum {
    std::int64_t key;
    double x, y, z;
    std::uint32_t r, g, b, n;
  };
  std::vector<Sum> sums;
  std::vector<std::int32_t> order, rank;
  ColorCloud::Ptr voxels = std::make_shared<ColorCloud>();
  // RANSAC.
  pcl::IndicesPtr remaining = std::make_shared<pcl::Indices>();
  pcl::IndicesPtr next = std::make_shared<pcl::Indices>();
  pcl::Indices inliers;
  Eigen::VectorXf coefficients;
  SeededPlaneModel::Ptr model = std::make_shared<SeededPlaneModel>(voxels);
  pcl::RandomSampleConsensus<Point> ransac{model};
  // Clustering and objects.
  pcl::search::KdTree<Point>::Ptr tree = std::make_shared<pcl::search::KdTree<Point>>();
  std::vector<pcl::PointIndices> clusters;
  std::vector<std::int32_t> voxel_cluster;
  std::vector<pcl::Indices> object_points;

  void voxelize(const ColorCloud& cloud, double leaf);
  void resize_table(std::size_t voxels_expected);
  std::int32_t find_or_insert(std::int64_t key);
};

void CloudSegmenter::Work::resize_table(std::size_t voxels_expected) {
  std::size_t capacity = 1024;
  int shift = 54;
  while (capacity < 2 * voxels_expected) {
    capacity *= 2;
    --shift;
  }
  slot_shift = shift;
  slot_key.assign(capacity, -1);
  slot_voxel.resize(capacity);
  // Re-insert what is already there (growth during a frame).
  for (std::size_t v = 0; v < sums.size(); ++v) {
    std::size_t s = static_cast<std::size_t>((static_cast<std::uint64_t>(sums[v].key) * 0x9E3779B97F4A7C15ULL) >> slot_shift);
    while (slot_key[s] != -1) s = (s + 1) & (capacity - 1);
    slot_key[s] = sums[v].key;
    slot_voxel[s] = static_cast<std::int32_t>(v);
  }
}

std::int32_t CloudSegmenter::Work::find_or_insert(std::int64_t key) {
  const std::size_t mask = slot_key.size() - 1;
  std::size_t s = static_cast<std::size_t>((static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ULL) >> slot_shift);
  while (true) {
    if (slot_key[s] == key) return slot_voxel[s];
    if (slot_key[s] == -1) break;
    s = (s + 1) & mask;
  }
  const auto v = static_cast<std::int32_t>(sums.size());
  slot_key[s] = key;
  slot_voxel[s] = v;
  sums.push_back({key, 0.0, 0.0, 0.0, 0, 0, 0, 0});
  if (2 * sums.size() > slot_key.size()) resize_table(sums.size());
  return v;
}

// Finite points → `finite`; voxel centroids (ordered by pcl::VoxelGrid's linear voxel index) → `voxels`; the
// voxel of each finite point → `point_voxel`.
void CloudSegmenter::Work::voxelize(const ColorCloud& cloud, double leaf) {
  // NaN removal and bounds in one pass.
  finite.clear();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(std::numeric_limits<float>::lowest());
  const std::size_t n = cloud.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = cloud[i];
    if (!finite_xyz(p)) continue;
    finite.push_back(static_cast<pcl::index_t>(i));
    const Eigen::Vector3f q = p.getVector3fMap();
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const std::size_t m = finite.size();
  point_voxel.resize(m);
  if (leaf <= 0.0) {
    voxels->resize(m);
    for (std::size_t k = 0; k < m; ++k) {
      (*voxels)[k] = cloud[static_cast<std::size_t>(finite[k])];
      point_voxel[k] = static_cast<std::int32_t>(k);
    }
    return;
  }
  if (m == 0) {
    voxels->clear();
    return;
  }
  check_voxel_count(leaf, lo, hi);
  VoxelFrame frame;
  frame.init(static_cast<float>(leaf), lo, hi);

  // Group the points by voxel; consecutive pixels of an organized cloud often share one, so the last voxel is
  // checked before the table.
  const std::size_t expected = std::max<std::size_t>(sums.size(), 256);
  sums.clear();
  resize_table(expected);
  std::int64_t last_key = -1;
  std::int32_t last_voxel = -1;
  for (std::size_t k = 0; k < m; ++k) {
    const Point& p = cloud[static_cast<std::size_t>(finite[k])];
    const std::int64_t key = frame.key(p);
    if (key != last_key) {
      last_key = key;
      last_voxel = find_or_insert(key);
    }
    Sum& s = sums[static_cast<std::size_t>(last_voxel)];
    s.x += p.x;
    s.y += p.y;
    s.z += p.z;
    s.r += p.r;
    s.g += p.g;
    s.b += p.b;
    ++s.n;
    point_voxel[k] = last_voxel;
  }

  // Order the voxels by linear index, as pcl::VoxelGrid outputs them.
  const std::size_t v_count = sums.size();
  order.resize(v_count);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    return sums[static_cast<std::size_t>(a)].key < sums[static_cast<std::size_t>(b)].key;
  });
  rank.resize(v_count);
  voxels->resize(v_count);
  for (std::size_t r = 0; r < v_count; ++r) {
    const Sum& s = sums[static_cast<std::size_t>(order[r])];
    rank[static_cast<std::size_t>(order[r])] = static_cast<std::int32_t>(r);
    const double inv_n = 1.0 / s.n;
    Point& c = (*voxels)[r];
    c.x = static_cast<float>(s.x * inv_n);
    c.y = static_cast<float>(s.y * inv_n);
    c.z = static_cast<float>(s.z * inv_n);
    c.r = static_cast<std::uint8_t>(s.r / s.n);
    c.g = static_cast<std::uint8_t>(s.g / s.n);
    c.b = static_cast<std::uint8_t>(s.b / s.n);
    c.a = 255;
  }
  for (std::int32_t& v : point_voxel) v = rank[static_cast<std::size_t>(v)];
}

CloudSegmenter::CloudSegmenter(const CloudSegmentationParams& params) : params_(params), work_(std::make_unique<Work>()) {
  params_.validate();
}
CloudSegmenter::~CloudSegmenter() = default;
CloudSegmenter::CloudSegmenter(CloudSegmenter&&) noexcept = default;
CloudSegmenter& CloudSegmenter::operator=(CloudSegmenter&&) noexcept = default;

CloudSegmentation CloudSegmenter::segment(const ColorCloud& cloud, const std::optional<vision::PinholeIntrinsics>& intrinsics) {
  CloudSegmentation out;
  segment(cloud, out, intrinsics);
  return out;
}

void CloudSegmenter::segment(const ColorCloud& cloud, CloudSegmentation& out,
                             const std::optional<vision::PinholeIntrinsics>& intrinsics) {
  Work& w = *work_;
  const CloudSegmentationParams& p = params_;
  reset(out, cloud.size());

  // NaN removal and voxel grid.
  w.voxelize(cloud, p.voxel_leaf_m);
  out.finite_points = w.finite.size();
  out.voxel_points = w.voxels->size();
  out.resolution_m = resolution_for(cloud, out.finite_points, p, intrinsics);
  out.cluster_tolerance_m = p.cluster_tolerance * out.resolution_m;

  // Background planes: RANSAC on the remaining voxel indices, no copies of the cloud.
  w.remaining->resize(w.voxels->size());
  std::iota(w.remaining->begin(), w.remaining->end(), 0);
  const std::size_t min_for_plane = static_cast<std::size_t>(p.min_plane_points);
  for (int plane = 0; plane < p.max_planes && w.remaining->size() >= min_for_plane; ++plane) {
    // The model was built on `voxels` (the same object, refilled every frame); only its indices change.
    w.model->setIndices(w.remaining);
    if (!fit_plane(w.model, w.ransac, p, plane, w.coefficients, w.inliers)) break;
    if (!dominant(w.inliers.size(), w.remaining->size(), p)) break;
    out.planes.push_back(removed_plane(w.coefficients, w.inliers.size()));
    // remaining \ inliers; both ascending.
    w.next->clear();
    std::set_difference(w.remaining->begin(), w.remaining->end(), w.inliers.begin(), w.inliers.end(),
                        std::back_inserter(*w.next));
    std::swap(w.remaining, w.next);
  }
  out.remaining_points = w.remaining->size();

  // Euclidean clustering of the remaining voxels.
  w.clusters.clear();
  if (!w.remaining->empty()) {
    w.tree->setInputCloud(w.voxels, w.remaining);
    pcl::extractEuclideanClusters(*w.voxels, *w.remaining, w.tree, static_cast<float>(out.cluster_tolerance_m),
                                  w.clusters, static_cast<unsigned>(p.min_cluster_points),
                                  static_cast<unsigned>(p.max_cluster_points));
  }

  // The input points of each cluster, less those on a removed plane.
  const std::size_t n_clusters = w.clusters.size();
  w.voxel_cluster.assign(w.voxels->size(), -1);
  for (std::size_t c = 0; c < n_clusters; ++c) {
    for (const pcl::index_t v : w.clusters[c].indices) w.voxel_cluster[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(c);
  }
  if (w.object_points.size() < n_clusters) w.object_points.resize(n_clusters);
  for (std::size_t c = 0; c < n_clusters; ++c) w.object_points[c].clear();
  if (n_clusters > 0) {
    for (std::size_t k = 0; k < w.finite.size(); ++k) {
      const std::int32_t c = w.voxel_cluster[static_cast<std::size_t>(w.point_voxel[k])];
      if (c < 0) continue;
      const pcl::index_t i = w.finite[k];
      if (on_removed_plane(cloud[static_cast<std::size_t>(i)], out.planes, p.plane_distance_m)) continue;
      w.object_points[static_cast<std::size_t>(c)].push_back(i);
    }
  }

  // Measure the objects.
  std::size_t n_objects = 0;
  for (std::size_t c = 0; c < n_clusters; ++c) n_objects += w.object_points[c].empty() ? 0 : 1;
  out.objects.resize(n_objects);
  std::size_t o = 0;
  for (std::size_t c = 0; c < n_clusters; ++c) {
    if (w.object_points[c].empty()) continue;
    CloudObject& obj = out.objects[o++];
    CloudFeatures f = compute_cloud_features(cloud, w.object_points[c], p.hue_statistics);
    obj.features = std::move(f.features);
    obj.centroid = f.centroid;
    obj.box = f.box;
    obj.voxels = w.clusters[c].indices.size();
    obj.indices.swap(w.object_points[c]);  // keeps both buffers' capacity in circulation
    obj.points = obj.indices.size();
    obj.mesh = p.mesh ? build_mesh(*w.voxels, w.clusters[c].indices, p, out.resolution_m) : nullptr;
  }
  finish_objects(out);
}


}  // namespace ris::cloud
