// The synthetic tabletop: seeded Kinect-like frames, and its parameters from and to JSON.
#include "ris/cloud/synthetic_tabletop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iostream>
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

#include "ris/cloud/features.h"
#include "ris/cloud/io.h"
#include "ris/cloud/segmentation.h"
#include "ris/core/error.h"
#include "cloud_fixtures.h"
#include "reference/reference.h"
#include "support/test_util.h"

namespace ris::cloud {
namespace {

using vision::PinholeIntrinsics;

using vision::HueStatistics;

using test::TempDir;

TEST(SyntheticTabletopParams, JsonRoundTripsAndTheReadParamsMakeTheSameFrame) {
  const auto p = test::expect_json_round_trip<SyntheticTabletopParams>(
      {{"width", 80}, {"height", 60}, {"intrinsics", {{"fx", 65.625}, {"fy", 65.625}, {"cx", 39.5}, {"cy", 29.5}}},
       {"camera_height_m", 0.9}, {"camera_pitch_deg", 55.0}, {"table_width_m", 1.4}, {"table_near_m", 0.1},
       {"table_far_m", 0.8}, {"objects", false}, {"object_jitter_m", 0.01}, {"depth_noise", 1e-3},
       {"dropout_fraction", 0.05}, {"min_range_m", 0.3}, {"max_range_m", 3.5}, {"color_noise", 2.0},
       {"seed", 0xFFFFFFFFFFFFFFFFULL}});
  EXPECT_EQ(p.intrinsics.fx, 65.625);
  const SyntheticTabletopParams q = SyntheticTabletopParams::from_json(p.to_json());
  const SyntheticTabletop a = make_synthetic_tabletop(p), b = make_synthetic_tabletop(q);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.table_plane, b.table_plane);
  // A subset keeps the other defaults; a wrong type and an unknown key name their path.
  EXPECT_EQ(SyntheticTabletopParams::from_json({{"seed", 3}}).width, 640);
  RIS_EXPECT_THROW_MSG(SyntheticTabletopParams::from_json({{"objects", 1}}), InputError, "synthetic.objects",
                       "true or false", "got 1");
  RIS_EXPECT_THROW_MSG(SyntheticTabletopParams::from_json({{"intrinsics", {{"fx", 1}, {"fy", 1}, {"cx", 0}, {"cy", 0}, {"k", 0}}}}),
                       InputError, "synthetic.intrinsics.k", "unknown field 'k'");
  RIS_EXPECT_THROW_MSG(SyntheticTabletopParams::from_json({{"noise", 0.1}}), InputError, "synthetic.noise",
                       "unknown field 'noise'");
  RIS_EXPECT_THROW_MSG(SyntheticTabletopParams::from_json({{"dropout_fraction", 1.5}}), InputError, "dropout_fraction",
                       "1.5");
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

}  // namespace
}  // namespace ris::cloud
