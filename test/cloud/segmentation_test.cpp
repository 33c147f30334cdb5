// The 3D segmentation pipeline, against its straightforward reference and the ground truth, and its parameters.
#include "ris/cloud/segmentation.h"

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

#include "reference/reference.h"
#include "ris/core/error.h"
#include "ris/cloud/features.h"
#include "ris/cloud/io.h"
#include "ris/cloud/segmentation.h"
#include "ris/cloud/synthetic_tabletop.h"
#include "cloud_fixtures.h"
#include "support/test_util.h"

namespace ris::cloud {
namespace {

using test::TempDir;

using vision::HueStatistics;

using vision::PinholeIntrinsics;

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
// Degenerate clouds are normal, empty results
// ---------------------------------------------------------------------------------------------------------------
void expect_empty_result(const CloudSegmentation& r) {
  EXPECT_TRUE(r.objects.empty());
  EXPECT_FALSE(r.gaze_index.has_value());
  EXPECT_TRUE(std::isfinite(r.resolution_m));
  EXPECT_TRUE(std::isfinite(r.cluster_tolerance_m));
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
  const auto p = test::expect_json_round_trip<CloudSegmentationParams>(
      {{"voxel_leaf_m", 0.005}, {"plane_distance_m", 0.0125}, {"plane_max_iterations", 321},
       {"plane_probability", 0.995}, {"min_plane_fraction", 0.2}, {"min_plane_points", 123}, {"max_planes", 5},
       {"resolution_m", 0.003}, {"cluster_tolerance", 3.5}, {"min_cluster_points", 7}, {"max_cluster_points", 7777},
       {"mesh", true}, {"mesh_radius", 2.5}, {"mesh_mu", 3.0}, {"mesh_max_neighbours", 50},
       {"mesh_normal_neighbours", 12}, {"hue_statistics", "linear"}, {"seed", 0xFFFFFFFFFFFFFFFFULL}});
  EXPECT_EQ(p.hue_statistics, HueStatistics::linear);
  // Through the text too: the largest seed survives dump and parse.
  const nlohmann::json j = p.to_json();
  const CloudSegmentationParams q = CloudSegmentationParams::from_json(nlohmann::json::parse(j.dump()));
  EXPECT_EQ(q.to_json(), j);
  EXPECT_EQ(q.seed, 0xFFFFFFFFFFFFFFFFULL);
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
  // The messages name the field's path, in the one format of every parameter struct.
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"voxel_leaf", 0.01}}), InputError,
                       "cloud_segmentation.voxel_leaf", "unknown field 'voxel_leaf'");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"max_planes", "3"}}), InputError,
                       "cloud_segmentation.max_planes: expected an integer in", "got '3'");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"hue_statistics", "polar"}}), InputError,
                       "cloud_segmentation.hue_statistics", "circular or linear", "'polar'");
  RIS_EXPECT_THROW_MSG(CloudSegmentationParams::from_json({{"voxel_leaf_m", -1.0}}), InputError,
                       "cloud_segmentation.voxel_leaf_m: expected a finite size >= 0 m", "got -1");
}

}  // namespace
}  // namespace ris::cloud
