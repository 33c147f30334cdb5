// The 3D features of a cluster: schema, oriented box, bad indices.
#include "ris/cloud/features.h"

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

#include "ris/cloud/io.h"
#include "ris/cloud/segmentation.h"
#include "ris/cloud/synthetic_tabletop.h"
#include "ris/core/error.h"
#include "cloud_fixtures.h"
#include "reference/reference.h"
#include "support/test_util.h"

namespace ris::cloud {
namespace {

using test::TempDir;

using vision::HueStatistics;

using vision::PinholeIntrinsics;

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

}  // namespace
}  // namespace ris::cloud
