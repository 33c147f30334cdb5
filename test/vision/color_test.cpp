// Colour statistics: RGB to HSV by the hexcone model.
#include "ris/vision/color.h"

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
#include "ris/vision/image_features.h"
#include "support/synthetic_images.h"
#include "support/test_util.h"

namespace ris::vision {
namespace {

using test::draw_disc;

using test::draw_rect;

TEST(Color, RgbToHsvMatchesTheHexconeModel) {
  const Hsv red = rgb_to_hsv(255, 0, 0);
  EXPECT_EQ(red.h, 0.0);
  EXPECT_EQ(red.s, 255.0);
  EXPECT_EQ(rgb_to_hsv(0, 255, 0).h, 120.0);
  EXPECT_EQ(rgb_to_hsv(0, 0, 255).h, 240.0);
  EXPECT_EQ(rgb_to_hsv(255, 0, 1).h, 360.0 - 60.0 / 255.0);
  const Hsv grey = rgb_to_hsv(90, 90, 90);
  EXPECT_EQ(grey.h, 0.0);
  EXPECT_EQ(grey.s, 0.0);
  EXPECT_EQ(grey.v, 90.0);
  EXPECT_EQ(rgb_to_hsv(0, 0, 0).s, 0.0);
  ColorAccumulator none;
  for (double x : none.finish()) EXPECT_EQ(x, 0.0);
  RIS_EXPECT_THROW_MSG(parse_hue_statistics("polar"), InputError, "polar", "circular or linear");
}

}  // namespace
}  // namespace ris::vision
