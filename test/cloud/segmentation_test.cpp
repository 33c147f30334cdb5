// Tests of the 3D half of the vision component: the synthetic tabletop, the segmentation pipeline (against its
// naive reference and the ground truth), the 3D features, and cloud I/O.
#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <pcl/io/pcd_io.h>

#include "ris/core/error.h"
#include "ris/cloud/features.h"
#include "ris/cloud/io.h"
#include "ris/cloud/segmentation.h"
#include "ris/cloud/synthetic_tabletop.h"
#include "support/test_util.h"

namespace ris::cloud {
namespace {

// The default 640 × 480 tabletop shrunk by `factor`: the same field of view at 1/factor of the resolution.
SyntheticTabletopParams small_tabletop_params(int factor) {
  SyntheticTabletopParams sp;
  sp.width = 640 / factor;
  sp.height = 480 / factor;
  sp.intrinsics = {525.0 / factor, 525.0 / factor, 0.5 * (640 / factor - 1), 0.5 * (480 / factor - 1)};
  return sp;
}

using test::TempDir;
using vision::HueStatistics;
using vision::PinholeIntrinsics;

// One scene per seed, generated once for the whole file.
const SyntheticTabletop& scene(std::uint64_t seed) {
  static std::map<std::uint64_t, SyntheticTabletop> cache;
  auto it = cache.find(seed);
  if (it == cache.end()) {
    SyntheticTabletopParams p;
    p.seed = seed;
    it = cache.emplace(seed, make_synthetic_tabletop(p)).first;
  }
  return it->second;
}

bool bitwise_equal_cloud(const ColorCloud& a, const ColorCloud& b) {
  if (a.width != b.width || a.height != b.height || a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto& p = a[i];
    const auto& q = b[i];
    const auto same = [](float x, float y) { return std::bit_cast<std::uint32_t>(x) == std::bit_cast<std::uint32_t>(y); };
    if (!same(p.x, q.x) || !same(p.y, q.y) || !same(p.z, q.z) || p.rgba != q.rgba) return false;
  }
  return true;
}

// The segmented object nearest each truth object, by centroid; -1 when none is within `radius`.
std::vector<int> match(const CloudSegmentation& s, const std::vector<SyntheticObjectTruth>& truth, double radius) {
  std::vector<int> m;
  for (const SyntheticObjectTruth& t : truth) {
    int best = -1;
    double best_d = radius;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      const double d = (s.objects[i].centroid - t.visible_centroid).norm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    m.push_back(best);
  }
  return m;
}

void expect_same_segmentation(const CloudSegmentation& a, const CloudSegmentation& b, double tol) {
  EXPECT_EQ(a.input_points, b.input_points);
  EXPECT_EQ(a.finite_points, b.finite_points);
  EXPECT_EQ(a.voxel_points, b.voxel_points);
  EXPECT_EQ(a.remaining_points, b.remaining_points);
  EXPECT_EQ(a.resolution_m, b.resolution_m);
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    EXPECT_EQ(a.planes[i].inliers, b.planes[i].inliers) << "plane " << i;
    EXPECT_LE((a.planes[i].coefficients - b.planes[i].coefficients).norm(), tol) << "plane " << i;
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  EXPECT_EQ(a.gaze_index, b.gaze_index);
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const CloudObject& x = a.objects[i];
    const CloudObject& y = b.objects[i];
    EXPECT_EQ(x.index, i);
    EXPECT_EQ(x.points, y.points) << "object " << i;
    EXPECT_EQ(x.voxels, y.voxels) << "object " << i;
    EXPECT_EQ(x.indices, y.indices) << "object " << i;
    EXPECT_EQ(x.at_gaze, y.at_gaze) << "object " << i;
    ASSERT_EQ(x.features.size(), y.features.size());
    EXPECT_LE((x.features - y.features).cwiseAbs().maxCoeff(), tol) << "object " << i;
    EXPECT_LE((x.box.rotation - y.box.rotation).cwiseAbs().maxCoeff(), tol) << "object " << i;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Synthetic tabletop
// ---------------------------------------------------------------------------------------------------------------

TEST(SyntheticTabletop, SameSeedSameFrameOtherSeedOtherFrame) {
  SyntheticTabletopParams p;
  p.seed = 7;
  const SyntheticTabletop a = make_synthetic_tabletop(p);
  const SyntheticTabletop b = make_synthetic_tabletop(p);
  EXPECT_TRUE(bitwise_equal_cloud(a.cloud, b.cloud));
  EXPECT_EQ(a.labels, b.labels);
  p.seed = 8;
  const SyntheticTabletop c = make_synthetic_tabletop(p);
  EXPECT_FALSE(bitwise_equal_cloud(a.cloud, c.cloud));
}

TEST(SyntheticTabletop, OrganizedKinectFrameWithTableObjectsAndDropouts) {
  const SyntheticTabletop& s = scene(1);
  ASSERT_EQ(s.cloud.width, 640u);
  ASSERT_EQ(s.cloud.height, 480u);
  EXPECT_FALSE(s.cloud.is_dense);
  ASSERT_EQ(s.labels.size(), s.cloud.size());
  ASSERT_EQ(s.objects.size(), 3u);
  std::size_t nothing = 0, table = 0, dropped = 0;
  double worst_table_distance = 0.0;
  double z_min = 1e9, z_max = 0.0;
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    const auto& p = s.cloud[i];
    const bool finite = std::isfinite(p.z);
    if (s.labels[i] < 0) {
      ++nothing;
      EXPECT_FALSE(finite) << "pixel " << i << " sees nothing but has a point";
      continue;
    }
    if (!finite) {
      ++dropped;
      continue;
    }
    if (s.labels[i] == 0) {
      ++table;
      z_min = std::min<double>(z_min, p.z);
      z_max = std::max<double>(z_max, p.z);
      const double d = s.table_plane.head<3>().dot(Eigen::Vector3d(p.x, p.y, p.z)) + s.table_plane[3];
      worst_table_distance = std::max(worst_table_distance, std::abs(d));
    }
  }
  // The far table edge is ~90 rows from the top: those rows see nothing.
  EXPECT_GT(nothing, 80u * 640u);
  EXPECT_LT(nothing, 100u * 640u);
  EXPECT_GT(table, 200000u);
  // 2 % dropouts of the hit pixels.
  const double hit = static_cast<double>(s.cloud.size() - nothing);
  EXPECT_NEAR(static_cast<double>(dropped) / hit, 0.02, 0.003);
  // The table spans 0.8–1.2 m in depth, and the noise (sigma 1.5e-3 z², ~2 mm at 1.2 m, along the ray) keeps its
  // points within 6 sigma of the plane.
  EXPECT_NEAR(z_min, 0.79, 0.02);
  EXPECT_NEAR(z_max, 1.20, 0.02);
  EXPECT_LT(worst_table_distance, 6 * 1.5e-3 * 1.2 * 1.2);
  EXPECT_GT(worst_table_distance, 1e-4);  // there is noise
  for (const SyntheticObjectTruth& t : s.objects) {
    EXPECT_GT(t.visible_pixels, 2000u) << t.name;
    // The visible surface faces the camera: its centroid is nearer than the solid's centre.
    EXPECT_LT(t.visible_centroid.norm(), t.shape_centre.norm()) << t.name;
    EXPECT_GT(t.visible_centroid.z(), 0.85) << t.name;
    EXPECT_LT(t.visible_centroid.z(), 1.1) << t.name;
  }
  // The table plane's normal points to the camera.
  EXPECT_GT(s.table_plane[3], 0.0);
  EXPECT_NEAR(s.table_plane.head<3>().norm(), 1.0, 1e-12);
}

TEST(SyntheticTabletop, NoiseFreeSpherePixelLiesOnTheSphere) {
  SyntheticTabletopParams p;
  p.depth_noise = 0.0;
  p.dropout_fraction = 0.0;
  p.object_jitter_m = 0.0;
  const SyntheticTabletop s = make_synthetic_tabletop(p);
  const SyntheticObjectTruth& sphere = s.objects[1];
  ASSERT_EQ(sphere.name, "sphere");
  std::size_t checked = 0;
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    if (s.labels[i] != sphere.label) continue;
    const auto& q = s.cloud[i];
    const double r = (Eigen::Vector3d(q.x, q.y, q.z) - sphere.shape_centre).norm();
    ASSERT_NEAR(r, 0.05, 1e-5) << "pixel " << i;
    ++checked;
  }
  EXPECT_EQ(checked, sphere.visible_pixels);
}

TEST(SyntheticTabletop, BadParamsNameTheField) {
  SyntheticTabletopParams p;
  p.dropout_fraction = 1.5;
  RIS_EXPECT_THROW_MSG(make_synthetic_tabletop(p), InputError, "dropout_fraction", "1.5");
  p = {};
  p.table_far_m = 0.01;
  RIS_EXPECT_THROW_MSG(make_synthetic_tabletop(p), InputError, "table_far_m");
}

// ---------------------------------------------------------------------------------------------------------------
// Segmentation against the ground truth
// ---------------------------------------------------------------------------------------------------------------

TEST(CloudSegmenter, ThreeObjectsWithinOneCentimetreOverSeeds) {
  CloudSegmenter segmenter;  // reused over the frames, as on a stream
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("scene seed " + std::to_string(seed));
    // Seeds 1..5 are shared with other tests (cached); the others are made here and dropped.
    SyntheticTabletopParams params;
    params.seed = seed;
    const SyntheticTabletop fresh = seed > 5 ? make_synthetic_tabletop(params) : SyntheticTabletop{};
    const SyntheticTabletop& s = seed > 5 ? fresh : scene(seed);
    const CloudSegmentation r = segmenter.segment(s.cloud, s.intrinsics);
    EXPECT_EQ(r.input_points, 640u * 480u);
    EXPECT_LT(r.voxel_points, r.finite_points / 10);
    // One background plane: the table, found with its true coefficients.
    ASSERT_EQ(r.planes.size(), 1u);
    EXPECT_GT(r.planes[0].coefficients.head<3>().dot(s.table_plane.head<3>()), 0.9999);
    EXPECT_NEAR(r.planes[0].coefficients[3], s.table_plane[3], 0.002);
    // 1 cm voxels dominate the 2 mm pixel footprint at 1 m: tolerance 2 cm.
    EXPECT_DOUBLE_EQ(r.resolution_m, 0.01);
    EXPECT_DOUBLE_EQ(r.cluster_tolerance_m, 0.02);
    ASSERT_EQ(r.objects.size(), 3u);
    const std::vector<int> m = match(r, s.objects, 0.01);
    for (std::size_t k = 0; k < 3; ++k) {
      ASSERT_GE(m[k], 0) << s.objects[k].name << " has no object within 1 cm of its visible centroid";
      const CloudObject& o = r.objects[static_cast<std::size_t>(m[k])];
      EXPECT_LT((o.centroid - s.objects[k].visible_centroid).norm(), 0.01) << s.objects[k].name;
      worst = std::max(worst, (o.centroid - s.objects[k].visible_centroid).norm());
      // Most of what the sensor measured of the object is in it, and nothing else.
      std::size_t own = 0;
      for (const pcl::index_t i : o.indices) own += s.labels[static_cast<std::size_t>(i)] == s.objects[k].label;
      EXPECT_GT(static_cast<double>(own), 0.99 * static_cast<double>(o.points)) << s.objects[k].name;
      EXPECT_GT(static_cast<double>(o.points), 0.8 * 0.98 * static_cast<double>(s.objects[k].visible_pixels))
          << s.objects[k].name;
    }
    EXPECT_NE(m[0], m[1]);
    EXPECT_NE(m[1], m[2]);
    EXPECT_NE(m[0], m[2]);
    for (std::size_t i = 1; i < r.objects.size(); ++i) EXPECT_GE(r.objects[i - 1].points, r.objects[i].points);
  }
  std::cout << "seeds 1..20: worst centroid error " << 1000.0 * worst << " mm\n";
}

TEST(CloudSegmenter, ALeafTooSmallForTheCloudIsNamed) {
  CloudSegmentationParams p;
  p.voxel_leaf_m = 1e-30;
  CloudSegmenter segmenter(p);
  const SyntheticTabletop& s = scene(1);
  RIS_EXPECT_THROW_MSG(segmenter.segment(s.cloud, s.intrinsics), InputError, "voxel_leaf_m = 1e-30", "2^31");
  RIS_EXPECT_THROW_MSG(segment_cloud_naive(s.cloud, p, s.intrinsics), InputError, "voxel_leaf_m");
}

TEST(CloudSegmenter, FeaturesDescribeTheObjects) {
  const SyntheticTabletop& s = scene(1);
  const CloudSegmentation r = CloudSegmenter().segment(s.cloud, s.intrinsics);
  ASSERT_EQ(r.objects.size(), 3u);
  const std::vector<int> m = match(r, s.objects, 0.01);
  ASSERT_TRUE(std::find(m.begin(), m.end(), -1) == m.end());
  const double expected_hue[3] = {0.0, 129.2, 228.75};  // box (200, 40, 40), sphere (40, 170, 60), cylinder (40, 70, 200)
  for (std::size_t k = 0; k < 3; ++k) {
    const CloudObject& o = r.objects[static_cast<std::size_t>(m[k])];
    const SyntheticObjectTruth& t = s.objects[k];
    SCOPED_TRACE(t.name);
    ASSERT_EQ(o.features.size(), static_cast<Eigen::Index>(kCloudFeatureCount));
    EXPECT_TRUE(o.features.allFinite());
    EXPECT_NEAR(o.features[kCloudColorFirst + 0], t.color[0], 2.0);  // r_mean
    EXPECT_NEAR(o.features[kCloudColorFirst + 2], t.color[1], 2.0);  // g_mean
    EXPECT_NEAR(o.features[kCloudColorFirst + 4], t.color[2], 2.0);  // b_mean
    EXPECT_NEAR(o.features[kCloudColorFirst + 1], 3.0, 1.0);         // r_std: the colour noise
    const double h = o.features[kCloudColorFirst + 6];
    EXPECT_LT(std::min(std::abs(h - expected_hue[k]), 360.0 - std::abs(h - expected_hue[k])), 3.0);
    EXPECT_EQ(o.features.head<3>(), o.centroid);
    // The box of the visible surface: at most the solid's size, sides decreasing, a rotation.
    EXPECT_GE(o.box.extents[0], o.box.extents[1]);
    EXPECT_GE(o.box.extents[1], o.box.extents[2]);
    EXPECT_NEAR(o.box.rotation.determinant(), 1.0, 1e-9);
    EXPECT_NEAR(o.features[kCloudVolume], o.box.volume(), 1e-15);
    EXPECT_LT(o.box.extents[0], 0.2);
    EXPECT_GT(o.box.extents[2], 0.02);
  }
  // The sphere's visible cap spans about its 10 cm diameter.
  EXPECT_NEAR(r.objects[static_cast<std::size_t>(m[1])].box.extents[0], 0.10, 0.01);
}

TEST(CloudSegmenter, GazeObjectIsTheOneNearestTheOpticalAxis) {
  for (const std::uint64_t seed : {1u, 2u}) {
    const SyntheticTabletop& s = scene(seed);
    const CloudSegmentation r = CloudSegmenter().segment(s.cloud, s.intrinsics);
    ASSERT_TRUE(r.gaze_index.has_value());
    std::size_t at_gaze = 0;
    for (const CloudObject& o : r.objects) {
      at_gaze += o.at_gaze;
      EXPECT_LE(r.objects[*r.gaze_index].gaze_angle_rad, o.gaze_angle_rad);
      EXPECT_NEAR(o.gaze_angle_rad, std::acos(o.centroid.normalized().z()), 1e-9);
    }
    EXPECT_EQ(at_gaze, 1u);
    EXPECT_TRUE(r.objects[*r.gaze_index].at_gaze);
    // The sphere sits where the optical axis meets the table.
    const std::vector<int> m = match(r, s.objects, 0.01);
    EXPECT_EQ(m[1], static_cast<int>(*r.gaze_index));
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Reference, reuse and determinism
// ---------------------------------------------------------------------------------------------------------------

TEST(CloudSegmenter, AgreesWithTheNaivePipeline) {
  CloudSegmenter segmenter;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("scene seed " + std::to_string(seed));
    const SyntheticTabletop& s = scene(seed);
    const CloudSegmentation fast = segmenter.segment(s.cloud, s.intrinsics);
    const CloudSegmentation naive = segment_cloud_naive(s.cloud, segmenter.params(), s.intrinsics);
    ASSERT_EQ(fast.objects.size(), 3u);
    // The voxel centroids differ only by float rounding (pcl::VoxelGrid sums in float).
    expect_same_segmentation(fast, naive, 1e-5);
  }
}

TEST(CloudSegmenter, NaiveAgreesWithoutVoxelGridAndOnUnorganizedClouds) {
  // A small frame (160 × 120, a quarter of the focal length) without voxel grid, organized then shuffled.
  SyntheticTabletopParams sp = small_tabletop_params(4);
  sp.seed = 3;
  const SyntheticTabletop s = make_synthetic_tabletop(sp);
  CloudSegmentationParams p;
  p.voxel_leaf_m = 0.0;
  p.min_cluster_points = 10;
  CloudSegmenter segmenter(p);
  const CloudSegmentation fast = segmenter.segment(s.cloud);
  expect_same_segmentation(fast, segment_cloud_naive(s.cloud, p), 1e-6);
  EXPECT_EQ(fast.voxel_points, fast.finite_points);
  EXPECT_EQ(fast.objects.size(), 3u);

  ColorCloud unorganized;
  for (const auto& q : s.cloud) unorganized.push_back(q);
  std::mt19937_64 rng(5);
  std::shuffle(unorganized.begin(), unorganized.end(), rng);
  unorganized.is_dense = false;
  const CloudSegmentation u = segmenter.segment(unorganized);
  expect_same_segmentation(u, segment_cloud_naive(unorganized, p), 1e-6);
  EXPECT_EQ(u.objects.size(), 3u);
  // Without intrinsics the resolution is the median nearest-neighbour distance: from a k-d tree for the
  // unorganized cloud, from the pixel grid for the organized one; both near the pixel footprint z / f.
  EXPECT_NEAR(u.resolution_m, fast.resolution_m, 0.1 * fast.resolution_m);
  const double footprint = segmenter.segment(s.cloud, sp.intrinsics).resolution_m;
  EXPECT_NEAR(fast.resolution_m, footprint, 0.1 * footprint);
}

TEST(CloudSegmenter, ResolutionFromIntrinsicsIsTheMedianDepthOverFocalLength) {
  SyntheticTabletopParams sp = small_tabletop_params(4);
  const SyntheticTabletop s = make_synthetic_tabletop(sp);
  std::vector<double> z;
  for (const auto& q : s.cloud) {
    if (std::isfinite(q.z)) z.push_back(q.z);
  }
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(z.size() / 2), z.end());
  CloudSegmentationParams p;
  p.voxel_leaf_m = 0.0;
  const CloudSegmentation r = CloudSegmenter(p).segment(s.cloud, sp.intrinsics);
  EXPECT_DOUBLE_EQ(r.resolution_m, z[z.size() / 2] / 131.25);
  EXPECT_DOUBLE_EQ(r.cluster_tolerance_m, 2.0 * r.resolution_m);
  // A given resolution is used as it is.
  p.resolution_m = 0.004;
  EXPECT_DOUBLE_EQ(CloudSegmenter(p).segment(s.cloud).cluster_tolerance_m, 0.008);
}

TEST(CloudSegmenter, ReusedSegmenterGivesTheSameResultAsAFreshOne) {
  CloudSegmenter reused;
  CloudSegmentation out;
  reused.segment(scene(1).cloud, out, scene(1).intrinsics);
  reused.segment(scene(2).cloud, out, scene(2).intrinsics);
  reused.segment(ColorCloud(), out);
  reused.segment(scene(3).cloud, out, scene(3).intrinsics);
  expect_same_segmentation(out, CloudSegmenter().segment(scene(3).cloud, scene(3).intrinsics), 0.0);
}

TEST(CloudSegmenter, SameSeedSameResultAndOtherSeedsStillFindTheObjects) {
  const SyntheticTabletop& s = scene(2);
  CloudSegmentationParams p;
  p.seed = 11;
  const CloudSegmentation a = CloudSegmenter(p).segment(s.cloud, s.intrinsics);
  const CloudSegmentation b = CloudSegmenter(p).segment(s.cloud, s.intrinsics);
  expect_same_segmentation(a, b, 0.0);
  for (const std::uint64_t seed : {12u, 13u}) {
    p.seed = seed;
    const CloudSegmentation c = CloudSegmenter(p).segment(s.cloud, s.intrinsics);
    EXPECT_EQ(c.objects.size(), 3u) << "RANSAC seed " << seed;
    EXPECT_EQ(c.planes.size(), 1u) << "RANSAC seed " << seed;
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Degenerate clouds are normal, empty results
// ---------------------------------------------------------------------------------------------------------------

void expect_empty_result(const CloudSegmentation& r) {
  EXPECT_TRUE(r.objects.empty());
  EXPECT_FALSE(r.gaze_index.has_value());
  EXPECT_TRUE(std::isfinite(r.resolution_m));
  EXPECT_TRUE(std::isfinite(r.cluster_tolerance_m));
}

TEST(CloudSegmenter, EmptyCloudGivesNoObjects) {
  const ColorCloud empty;
  const CloudSegmentation r = CloudSegmenter().segment(empty);
  expect_empty_result(r);
  EXPECT_EQ(r.input_points, 0u);
  expect_empty_result(segment_cloud_naive(empty, {}));
}

TEST(CloudSegmenter, NanOnlyCloudGivesNoObjects) {
  ColorCloud nan_cloud(640, 480);
  for (auto& p : nan_cloud) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  nan_cloud.is_dense = false;
  for (const auto& intrinsics : {std::optional<PinholeIntrinsics>(), std::optional<PinholeIntrinsics>(PinholeIntrinsics{})}) {
    const CloudSegmentation r = CloudSegmenter().segment(nan_cloud, intrinsics);
    expect_empty_result(r);
    EXPECT_EQ(r.input_points, 640u * 480u);
    EXPECT_EQ(r.finite_points, 0u);
    EXPECT_EQ(r.voxel_points, 0u);
    EXPECT_EQ(r.resolution_m, 0.0);
    expect_empty_result(segment_cloud_naive(nan_cloud, {}, intrinsics));
  }
  // The same with is_dense wrongly left true: NaNs are still dropped.
  nan_cloud.is_dense = true;
  expect_empty_result(CloudSegmenter().segment(nan_cloud));
  expect_empty_result(segment_cloud_naive(nan_cloud, {}));
}

TEST(CloudSegmenter, AllPlaneCloudGivesNoObjects) {
  SyntheticTabletopParams sp;
  sp.objects = false;
  const SyntheticTabletop s = make_synthetic_tabletop(sp);
  const CloudSegmentation r = CloudSegmenter().segment(s.cloud, s.intrinsics);
  expect_empty_result(r);
  ASSERT_EQ(r.planes.size(), 1u);
  EXPECT_GT(r.planes[0].inliers, r.voxel_points * 99 / 100);
  expect_empty_result(segment_cloud_naive(s.cloud, {}, s.intrinsics));
}

TEST(CloudSegmenter, TinyCloudsAreTooSmallForPlanesAndClusters) {
  ColorCloud few;
  for (int i = 0; i < 5; ++i) few.push_back(pcl::PointXYZRGB(0.01f * static_cast<float>(i), 0.0f, 1.0f));
  const CloudSegmentation r = CloudSegmenter().segment(few);
  expect_empty_result(r);
  EXPECT_TRUE(r.planes.empty());
  EXPECT_EQ(r.finite_points, 5u);
  // With the minimum cluster size lowered, the line is one object.
  CloudSegmentationParams p;
  p.min_cluster_points = 2;
  p.resolution_m = 0.01;
  const CloudSegmentation one = CloudSegmenter(p).segment(few);
  ASSERT_EQ(one.objects.size(), 1u);
  EXPECT_EQ(one.objects[0].points, 5u);
  EXPECT_NEAR(one.objects[0].centroid.x(), 0.02, 1e-7);
  EXPECT_NEAR(one.objects[0].box.extents[0], 0.04, 1e-6);
}

TEST(CloudSegmenter, InputPointsOnARemovedPlaneAreNotPartOfAnObject) {
  // A plane z = 0.998 m facing the camera (points every 5 mm), and a block of 12 × 12 × 24 points 5 mm × 5 mm × 2 mm apart standing on it towards
  // the camera (layers z = 0.951 ... 0.997 m). The voxels at the block's foot hold 4 block layers and the plane
  // layer: their centroids (z = 0.9948) are 3.2 mm off the plane, beyond the 2.5 mm threshold, so they cluster
  // with the block; their plane points, and the block's layer within 2.5 mm of the plane, are left out.
  ColorCloud cloud;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j) {
      cloud.push_back(pcl::PointXYZRGB(-0.2475f + 0.005f * static_cast<float>(i), -0.2475f + 0.005f * static_cast<float>(j),
                                       0.998f, 100, 100, 100));
    }
  }
  const std::size_t plane_points = cloud.size();
  for (int l = 0; l < 24; ++l) {
    for (int i = 0; i < 12; ++i) {
      for (int j = 0; j < 12; ++j) {
        cloud.push_back(pcl::PointXYZRGB(-0.0275f + 0.005f * static_cast<float>(i), -0.0275f + 0.005f * static_cast<float>(j),
                                         0.951f + 0.002f * static_cast<float>(l), 200, 0, 0));
      }
    }
  }
  CloudSegmentationParams p;
  p.plane_distance_m = 0.0025;
  p.resolution_m = 0.01;
  for (const CloudSegmentation& r : {CloudSegmenter(p).segment(cloud), segment_cloud_naive(cloud, p)}) {
    ASSERT_EQ(r.planes.size(), 1u);
    EXPECT_NEAR(r.planes[0].coefficients[3], 0.998, 1e-6);
    ASSERT_EQ(r.objects.size(), 1u);
    const CloudObject& o = r.objects[0];
    EXPECT_EQ(o.points, 23u * 144u);
    EXPECT_GE(o.indices.front(), static_cast<pcl::index_t>(plane_points));
    EXPECT_NEAR(o.features[kCloudColorFirst + 0], 200.0, 1e-9);  // only red block points
    EXPECT_NEAR(o.box.extents[0], 0.055, 1e-5);                 // 5.5 × 5.5 × 4.4 cm between the outer points:
    EXPECT_NEAR(o.box.extents[2], 0.044, 1e-5);                 // the block less its foot layer
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Mesh
// ---------------------------------------------------------------------------------------------------------------

TEST(CloudSegmenter, MeshOptionTriangulatesEveryObject) {
  const SyntheticTabletop& s = scene(1);
  CloudSegmentationParams p;
  p.mesh = true;
  const CloudSegmentation r = CloudSegmenter(p).segment(s.cloud, s.intrinsics);
  ASSERT_EQ(r.objects.size(), 3u);
  for (const CloudObject& o : r.objects) {
    ASSERT_NE(o.mesh, nullptr);
    EXPECT_EQ(o.mesh->cloud.width * o.mesh->cloud.height, o.voxels);
    EXPECT_GT(o.mesh->polygons.size(), o.voxels / 2) << "object " << o.index;
    for (const pcl::Vertices& t : o.mesh->polygons) {
      ASSERT_EQ(t.vertices.size(), 3u);
      for (const auto v : t.vertices) ASSERT_LT(v, o.voxels);
    }
  }
  // Without the option there is none.
  for (const CloudObject& o : CloudSegmenter().segment(s.cloud, s.intrinsics).objects) EXPECT_EQ(o.mesh, nullptr);
  // Naive and reusing pipelines triangulate the same points.
  const CloudSegmentation naive = segment_cloud_naive(s.cloud, p, s.intrinsics);
  ASSERT_EQ(naive.objects.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(naive.objects[i].mesh->polygons.size(), r.objects[i].mesh->polygons.size());

  TempDir dir;
  save_mesh_ply(dir / "object.ply", *r.objects[0].mesh);
  const std::string ply = test::read_bytes(dir / "object.ply");
  EXPECT_EQ(ply.rfind("ply", 0), 0u);
  EXPECT_NE(ply.find("element face " + std::to_string(r.objects[0].mesh->polygons.size())), std::string::npos);
  RIS_EXPECT_THROW_MSG(save_mesh_ply(dir / "empty.ply", pcl::PolygonMesh()), InputError, "empty.ply", "no vertices");
}

// ---------------------------------------------------------------------------------------------------------------
// Parameters
// ---------------------------------------------------------------------------------------------------------------

TEST(CloudSegmentationParams, DefaultsValidate) { EXPECT_NO_THROW(CloudSegmentationParams().validate()); }

TEST(CloudSegmentationParams, BadValuesNameTheFieldAndValue) {
  CloudSegmentationParams p;
  p.voxel_leaf_m = -0.5;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "voxel_leaf_m", "-0.5");
  p = {};
  p.plane_distance_m = std::numeric_limits<double>::quiet_NaN();
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "plane_distance_m", "nan");
  p = {};
  p.min_plane_fraction = 1.25;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "min_plane_fraction", "1.25");
  p = {};
  p.max_cluster_points = 10;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "max_cluster_points", "10", "min_cluster_points (20)");
  p = {};
  p.cluster_tolerance = 0.0;
  RIS_EXPECT_THROW_MSG(CloudSegmenter{p}, InputError, "cluster_tolerance");
  RIS_EXPECT_THROW_MSG(segment_cloud_naive(ColorCloud(), p), InputError, "cluster_tolerance");
}

TEST(CloudSegmentationParams, JsonRoundTrip) {
  CloudSegmentationParams p;
  p.voxel_leaf_m = 0.005;
  p.plane_distance_m = 0.0125;
  p.plane_max_iterations = 321;
  p.plane_probability = 0.995;
  p.min_plane_fraction = 0.2;
  p.min_plane_points = 123;
  p.max_planes = 5;
  p.resolution_m = 0.003;
  p.cluster_tolerance = 3.5;
  p.min_cluster_points = 7;
  p.max_cluster_points = 7777;
  p.mesh = true;
  p.mesh_radius = 2.5;
  p.mesh_mu = 3.0;
  p.mesh_max_neighbours = 50;
  p.mesh_normal_neighbours = 12;
  p.hue_statistics = HueStatistics::linear;
  p.seed = 0xFFFFFFFFFFFFFFFFULL;
  const nlohmann::json j = p.to_json();
  const CloudSegmentationParams q = CloudSegmentationParams::from_json(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(q.to_json(), j);
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.hue_statistics, HueStatistics::linear);
  EXPECT_EQ(q.mesh_normal_neighbours, 12);
  // A subset keeps the other defaults.
  const CloudSegmentationParams r = CloudSegmentationParams::from_json({{"voxel_leaf_m", 0.02}});
  EXPECT_EQ(r.voxel_leaf_m, 0.02);
  EXPECT_EQ(r.to_json().dump(), [] {
    CloudSegmentationParams d;
    d.voxel_leaf_m = 0.02;
    return d.to_json().dump();
  }());
}

TEST(CloudSegmentationParams, BadJsonNamesTheField) {
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"voxel_leaf", 0.01}}), InputError, "unknown field",
                       "voxel_leaf");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"min_cluster_points", 2.5}}), InputError,
                       "min_cluster_points", "2.5", "integer");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"mesh", "yes"}}), InputError, "mesh", "yes");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"seed", -1}}), InputError, "seed", "-1");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"voxel_leaf_m", -1.0}}), InputError, "voxel_leaf_m");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json(nlohmann::json::array({1, 2})), InputError, "object");
  EXPECT_THROW(CloudSegmentationParams::from_json({{"hue_statistics", "polar"}}), InputError);
}

// ---------------------------------------------------------------------------------------------------------------
// Features
// ---------------------------------------------------------------------------------------------------------------

TEST(CloudFeatures, SchemaOrderUnitsAndPeriodicHue) {
  const features::FeatureSchema schema = cloud_feature_schema();
  ASSERT_EQ(schema.size(), kCloudFeatureCount);
  const std::vector<std::string> names = {"centroid_x", "centroid_y", "centroid_z", "axis_max", "axis_mid",
                                          "axis_min",   "volume",     "r_mean",     "r_std",    "g_mean",
                                          "g_std",      "b_mean",     "b_std",      "h_mean",   "h_std",
                                          "s_mean",     "s_std",      "v_mean",     "v_std"};
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(schema[i].name, names[i]) << i;
  EXPECT_EQ(schema[kCloudCentroidZ].unit, "m");
  EXPECT_EQ(schema[kCloudVolume].unit, "m^3");
  const std::size_t h = kCloudColorFirst + 6;
  EXPECT_TRUE(schema[h].periodic);
  EXPECT_EQ(schema[h].lo, 0.0);
  EXPECT_EQ(schema[h].hi, 360.0);
  EXPECT_EQ(schema.normalized_size(), kCloudFeatureCount + 1);
}

TEST(CloudFeatures, OrientedBoxOfARotatedSolidGrid) {
  // A 0.30 × 0.20 × 0.10 m grid of points, rotated and moved: the box finds its sides and axes.
  const Eigen::Matrix3d rot = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  const Eigen::Vector3d offset(0.1, -0.2, 1.0);
  ColorCloud cloud;
  for (int i = 0; i <= 30; ++i) {
    for (int j = 0; j <= 20; ++j) {
      for (int k = 0; k <= 10; ++k) {
        const Eigen::Vector3d q = rot * Eigen::Vector3d(0.01 * i - 0.15, 0.01 * j - 0.1, 0.01 * k - 0.05) + offset;
        cloud.push_back(pcl::PointXYZRGB(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                         static_cast<float>(q.z()), 255, 0, 0));
      }
    }
  }
  pcl::Indices all(cloud.size());
  std::iota(all.begin(), all.end(), 0);
  const CloudFeatures f = compute_cloud_features(cloud, all);
  EXPECT_LT((f.centroid - offset).norm(), 1e-6);
  EXPECT_LT((f.box.centre - offset).norm(), 1e-6);
  EXPECT_NEAR(f.box.extents[0], 0.30, 1e-6);
  EXPECT_NEAR(f.box.extents[1], 0.20, 1e-6);
  EXPECT_NEAR(f.box.extents[2], 0.10, 1e-6);
  EXPECT_NEAR(f.features[kCloudVolume], 0.006, 1e-7);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(std::abs(f.box.rotation.col(a).dot(rot.col(a))), 1.0, 1e-9) << "axis " << a;
  EXPECT_NEAR(f.box.rotation.determinant(), 1.0, 1e-12);
  // Pure red: r 255 ± 0, hue 0, saturation and value 255.
  EXPECT_EQ(f.features[kCloudColorFirst + 0], 255.0);
  EXPECT_EQ(f.features[kCloudColorFirst + 1], 0.0);
  EXPECT_NEAR(f.features[kCloudColorFirst + 6], 0.0, 1e-9);
  EXPECT_EQ(f.features[kCloudColorFirst + 8], 255.0);
}

TEST(CloudFeatures, BadIndicesAreInputErrors) {
  ColorCloud cloud;
  cloud.push_back(pcl::PointXYZRGB(0.0f, 0.0f, 1.0f));
  cloud.push_back(pcl::PointXYZRGB(std::numeric_limits<float>::quiet_NaN(), 0.0f, 1.0f));
  RIS_EXPECT_THROW_MSG(compute_cloud_features(cloud, {}), InputError, "no point indices");
  RIS_EXPECT_THROW_MSG(compute_cloud_features(cloud, {0, 7}), InputError, "index 7", "2 points");
  RIS_EXPECT_THROW_MSG(compute_cloud_features(cloud, {0, 1}), InputError, "point 1", "not finite");
  const CloudFeatures one = compute_cloud_features(cloud, {0});
  EXPECT_EQ(one.box.extents, Eigen::Vector3d::Zero());
  EXPECT_TRUE(one.features.allFinite());
}

// ---------------------------------------------------------------------------------------------------------------
// I/O
// ---------------------------------------------------------------------------------------------------------------

TEST(CloudIo, PcdRoundTripKeepsOrganizationNansAndColour) {
  SyntheticTabletopParams sp = small_tabletop_params(10);
  const SyntheticTabletop s = make_synthetic_tabletop(sp);
  TempDir dir;
  for (const bool binary : {true, false}) {
    const auto path = dir / (binary ? "binary.pcd" : "ascii.pcd");
    save_pcd(path, s.cloud, binary);
    const ColorCloud back = load_pcd(path);
    EXPECT_EQ(back.width, 64u);
    EXPECT_EQ(back.height, 48u);
    EXPECT_FALSE(back.is_dense);
    if (binary) {
      EXPECT_TRUE(bitwise_equal_cloud(back, s.cloud));
    } else {
      ASSERT_EQ(back.size(), s.cloud.size());
      for (std::size_t i = 0; i < back.size(); ++i) {
        ASSERT_EQ(std::isfinite(back[i].z), std::isfinite(s.cloud[i].z)) << i;
        if (!std::isfinite(back[i].z)) continue;
        ASSERT_NEAR(back[i].z, s.cloud[i].z, 1e-6) << i;
        ASSERT_EQ(back[i].r, s.cloud[i].r) << i;
      }
    }
  }
}

TEST(CloudIo, XyzOnlyPcdLoadsWithColourZero) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> xyz;
  xyz.push_back(pcl::PointXYZ(1.0f, 2.0f, 3.0f));
  xyz.push_back(pcl::PointXYZ(-1.0f, 0.5f, 2.0f));
  ASSERT_EQ(pcl::io::savePCDFileASCII((dir / "xyz.pcd").string(), xyz), 0);
  const ColorCloud c = load_pcd(dir / "xyz.pcd");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].x, -1.0f);
  EXPECT_EQ(c[1].z, 2.0f);
  EXPECT_EQ(c[0].r, 0);
  EXPECT_EQ(c[0].g, 0);
  EXPECT_EQ(c[0].b, 0);
}

TEST(CloudIo, UnreadableCorruptOrEmptyPcdNamesThePath) {
  TempDir dir;
  RIS_EXPECT_THROW_MSG(load_pcd(dir / "missing.pcd"), InputError, "missing.pcd", "no such file");
  test::write_bytes(dir / "garbage.pcd", "this is not a point cloud\n\x01\x02\x03");
  RIS_EXPECT_THROW_MSG(load_pcd(dir / "garbage.pcd"), InputError, "garbage.pcd");
  test::write_bytes(dir / "empty.pcd",
                    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 0\nDATA ascii\n");
  RIS_EXPECT_THROW_MSG(load_pcd(dir / "empty.pcd"), InputError, "empty.pcd");
  test::write_bytes(dir / "noz.pcd",
                    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\nHEIGHT 1\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2\n");
  RIS_EXPECT_THROW_MSG(load_pcd(dir / "noz.pcd"), InputError, "noz.pcd", "\"z\"");
  // A binary file cut in the middle of its data.
  ColorCloud full(64, 48);
  for (auto& q : full) q = pcl::PointXYZRGB(0.1f, 0.2f, 1.0f, 1, 2, 3);
  save_pcd(dir / "full.pcd", full);
  const std::string bytes = test::read_bytes(dir / "full.pcd");
  test::write_bytes(dir / "truncated.pcd", bytes.substr(0, bytes.size() / 2));
  RIS_EXPECT_THROW_MSG(load_pcd(dir / "truncated.pcd"), InputError, "truncated.pcd");
  RIS_EXPECT_THROW_MSG(save_pcd(dir / "none.pcd", ColorCloud()), InputError, "none.pcd", "no points");
  ColorCloud one;
  one.push_back(pcl::PointXYZRGB(0.0f, 0.0f, 1.0f));
  RIS_EXPECT_THROW_MSG(save_pcd(dir / "no_such_dir" / "x.pcd", one), InputError, "no_such_dir");
}

TEST(CloudIo, DepthImageDeprojectsExactly) {
  const PinholeIntrinsics k{525.0, 520.0, 319.5, 239.5};
  cv::Mat depth_mm(480, 640, CV_16UC1, cv::Scalar(0));
  depth_mm.at<std::uint16_t>(50, 100) = 1250;  // row v = 50, column u = 100
  cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr.at<cv::Vec3b>(50, 100) = cv::Vec3b(10, 20, 30);
  const ColorCloud c = cloud_from_depth(depth_mm, k, bgr);
  ASSERT_EQ(c.width, 640u);
  ASSERT_EQ(c.height, 480u);
  EXPECT_FALSE(c.is_dense);
  const auto& p = c[50 * 640 + 100];
  EXPECT_EQ(p.x, static_cast<float>((100 - 319.5) * 1.25 / 525.0));
  EXPECT_EQ(p.y, static_cast<float>((50 - 239.5) * 1.25 / 520.0));
  EXPECT_EQ(p.z, 1.25f);
  EXPECT_EQ(p.r, 30);
  EXPECT_EQ(p.g, 20);
  EXPECT_EQ(p.b, 10);
  EXPECT_TRUE(std::isnan(c[0].z));  // 0 mm: no reading
  std::size_t finite = 0;
  for (const auto& q : c) finite += std::isfinite(q.z);
  EXPECT_EQ(finite, 1u);

  cv::Mat depth_m(2, 3, CV_32FC1, cv::Scalar(2.0f));
  depth_m.at<float>(0, 1) = std::numeric_limits<float>::quiet_NaN();
  depth_m.at<float>(1, 2) = -1.0f;
  const ColorCloud d = cloud_from_depth(depth_m, k);
  EXPECT_TRUE(std::isnan(d[1].x));
  EXPECT_TRUE(std::isnan(d[5].z));
  EXPECT_EQ(d[3].z, 2.0f);
  EXPECT_EQ(d[3].y, static_cast<float>((1 - 239.5) * 2.0 / 520.0));
  EXPECT_EQ(d[3].r, 0);
  // A round trip with the synthetic frame's own depths.
  const SyntheticTabletop& s = scene(1);
  cv::Mat z(480, 640, CV_32FC1);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) z.at<float>(v, u) = s.cloud[static_cast<std::size_t>(v) * 640 + static_cast<std::size_t>(u)].z;
  }
  const ColorCloud again = cloud_from_depth(z, s.intrinsics);
  for (std::size_t i = 0; i < again.size(); i += 97) {
    if (!std::isfinite(s.cloud[i].z)) {
      EXPECT_TRUE(std::isnan(again[i].z));
      continue;
    }
    EXPECT_NEAR(again[i].x, s.cloud[i].x, 1e-6) << i;
    EXPECT_NEAR(again[i].y, s.cloud[i].y, 1e-6) << i;
  }
}

TEST(CloudIo, BadDepthImagesNameTheProblem) {
  const PinholeIntrinsics k;
  RIS_EXPECT_THROW_MSG(cloud_from_depth(cv::Mat(), k), InputError, "empty");
  RIS_EXPECT_THROW_MSG(cloud_from_depth(cv::Mat(4, 4, CV_8UC1), k), InputError, "CV_8UC1");
  RIS_EXPECT_THROW_MSG(cloud_from_depth(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), k, cv::Mat(4, 4, CV_8UC1)), InputError,
                       "CV_8UC1", "CV_8UC3");
  RIS_EXPECT_THROW_MSG(cloud_from_depth(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), k, cv::Mat(4, 5, CV_8UC3)), InputError,
                       "5x4", "4x4");
}

TEST(CloudIo, SegmentationJsonNamesTheFeatures) {
  const SyntheticTabletop& s = scene(1);
  const CloudSegmentation r = CloudSegmenter().segment(s.cloud, s.intrinsics);
  const nlohmann::json j = nlohmann::json::parse(to_json(r).dump());
  EXPECT_EQ(j.at("input_points"), 640 * 480);
  EXPECT_EQ(j.at("finite_points"), r.finite_points);
  ASSERT_EQ(j.at("planes").size(), 1u);
  EXPECT_EQ(j.at("planes")[0].at("inliers"), r.planes[0].inliers);
  ASSERT_EQ(j.at("objects").size(), 3u);
  EXPECT_EQ(j.at("gaze_index"), *r.gaze_index);
  const nlohmann::json& o = j.at("objects")[*r.gaze_index];
  EXPECT_TRUE(o.at("at_gaze").get<bool>());
  EXPECT_EQ(o.at("features").size(), kCloudFeatureCount);
  EXPECT_EQ(o.at("features").at("centroid_z").get<double>(), r.objects[*r.gaze_index].centroid.z());
  EXPECT_EQ(o.at("features").at("h_mean").get<double>(), r.objects[*r.gaze_index].features[kCloudColorFirst + 6]);
  EXPECT_EQ(o.at("obb").at("rotation").size(), 3u);
  EXPECT_TRUE(o.at("mesh_triangles").is_null());
  EXPECT_TRUE(nlohmann::json::parse(to_json(CloudSegmentation()).dump()).at("gaze_index").is_null());
}

}  // namespace
}  // namespace ris::cloud
