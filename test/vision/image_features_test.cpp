// The image features schema: the thesis features in order, and subsets by name.
#include "ris/vision/image_features.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <numbers>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "ris/core/error.h"
#include "support/synthetic_images.h"
#include "support/test_util.h"

namespace ris::vision {
namespace {

using test::draw_disc;

using test::draw_rect;

// ---- schema ------------------------------------------------------------------------------------------------------
TEST(ImageFeatureSchema, HasTheThesisFeaturesInOrderWithUnitsAndPeriodicAngles) {
  const features::FeatureSchema s = image_feature_schema(640, 480);
  ASSERT_EQ(s.size(), std::size_t{kImageFeatureCount});
  EXPECT_EQ(s[kCentroidX].name, "centroid_x");
  EXPECT_EQ(s[kCentroidX].hi, 640.0);
  EXPECT_EQ(s[kArea].hi, 640.0 * 480.0);
  EXPECT_TRUE(s[kRotation].periodic);
  EXPECT_EQ(s[kRotation].hi, 180.0);
  EXPECT_TRUE(s[kHMean].periodic);
  EXPECT_EQ(s[kHMean].unit, "deg");
  EXPECT_FALSE(s[kSMean].periodic);
  EXPECT_EQ(s[kVStd].name, "v_std");
  RIS_EXPECT_THROW_MSG(image_feature_schema(0, 480), InputError, "0x480");
}

TEST(ImageFeatureSchema, SubsetsAreChosenByName) {
  const features::FeatureSchema s = image_feature_schema(100, 100);
  const std::vector<std::string> names = {"centroid_y", "centroid_x", "h_mean"};
  const features::FeatureSchema sub = s.select(names);
  ASSERT_EQ(sub.size(), 3u);
  EXPECT_EQ(sub[0].name, "centroid_y");
  EXPECT_TRUE(sub[2].periodic);
  Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(kImageFeatureCount, 0, kImageFeatureCount - 1);
  EXPECT_EQ(s.select(f, names), Eigen::Vector3d(1, 0, kHMean));
  RIS_EXPECT_THROW_MSG(s.select({"hue"}), InputError, "unknown feature 'hue'", "h_mean");
}

}  // namespace
}  // namespace ris::vision
