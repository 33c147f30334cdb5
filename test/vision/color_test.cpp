// Colour statistics: RGB to HSV by the hexcone model.
#include "ris/vision/color.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>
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

// The accumulator as it was before the lookup tables: an HSV conversion per colour, and the cosine and sine of
// its hue relative to the first hue, summed one pixel at a time. The reference the fast one must equal. Its
// cosine and sine sums are compensated (Neumaier): summed plainly, as they were, their rounding alone moves the
// deviation of a nearly flat object by up to 6e-10 degrees (20,000 pixels of sigma = 0.4 noise, deviation 0.2
// degrees), while the table sums are within 1e-12 degrees of the exact value.
class PerPixelColor {
 public:
  explicit PerPixelColor(HueStatistics hue) : hue_mode_(hue) {}
  void add(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const Hsv hsv = rgb_to_hsv(r, g, b);
    if (n_ == 0) ref_ = {double(r), double(g), double(b), hsv.h, hsv.s, hsv.v};
    const double a = (hsv.h - ref_[3]) * (std::numbers::pi / 180.0);
    const double c[6] = {double(r), double(g), double(b), hsv.h, hsv.s, hsv.v};
    for (int i = 0; i < 6; ++i) {
      const double d = c[i] - ref_[std::size_t(i)];
      sum_[std::size_t(i)] += d;
      sum_sq_[std::size_t(i)] += d * d;
    }
    add_compensated(sum_cos_, carry_cos_, std::cos(a));
    add_compensated(sum_sin_, carry_sin_, std::sin(a));
    ++n_;
  }
  ColorFeatures finish() const {
    ColorFeatures f{};
    if (n_ == 0) return f;
    const double n = static_cast<double>(n_);
    for (std::size_t i = 0; i < 6; ++i) {
      const double mean_d = sum_[i] / n;
      f[2 * i] = ref_[i] + mean_d;
      f[2 * i + 1] = std::sqrt(std::max(0.0, sum_sq_[i] / n - mean_d * mean_d));
    }
    if (hue_mode_ == HueStatistics::circular) {
      const double c = (sum_cos_ + carry_cos_) / n, s = (sum_sin_ + carry_sin_) / n;
      const double resultant = std::min(1.0, std::hypot(c, s));
      double mean = ref_[3] + (resultant > 1e-12 ? std::atan2(s, c) * (180.0 / std::numbers::pi) : 0.0);
      mean = std::fmod(mean + 360.0, 360.0);
      f[6] = mean >= 360.0 ? 0.0 : mean;
      f[7] = std::sqrt(std::max(0.0, 2.0 * (1.0 - resultant))) * (180.0 / std::numbers::pi);
    }
    return f;
  }

 private:
  HueStatistics hue_mode_;
  std::size_t n_ = 0;
  static void add_compensated(double& sum, double& carry, double x) {
    const double t = sum + x;
    carry += std::abs(sum) >= std::abs(x) ? (sum - t) + x : (x - t) + sum;
    sum = t;
  }
  std::array<double, 6> ref_{}, sum_{}, sum_sq_{};
  double sum_cos_ = 0.0, sum_sin_ = 0.0, carry_cos_ = 0.0, carry_sin_ = 0.0;
};

// Colours as BGR triples, as in an image row.
using Colors = std::vector<std::uint8_t>;

// `n` colours around `bgr` with Gaussian noise of `sigma` levels per layer (clamped), seeded.
Colors noisy(cv::Vec3b bgr, double sigma, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Colors out;
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) out.push_back(cv::saturate_cast<std::uint8_t>(std::lround(bgr[c] + noise(rng))));
  return out;
}

void expect_same_as_per_pixel(const Colors& bgr, HueStatistics mode, const std::string& what) {
  SCOPED_TRACE(what + (mode == HueStatistics::circular ? " (circular)" : " (linear)"));
  ColorAccumulator fast(mode), one_by_one(mode);
  PerPixelColor ref(mode);
  const std::size_t n = bgr.size() / 3;
  // In uneven runs, as an object's rows give them, and one at a time.
  for (std::size_t i = 0, run = 1; i < n; i += run, run = run % 97 + 13) fast.add_bgr(&bgr[3 * i], std::min(run, n - i));
  for (std::size_t i = 0; i < n; ++i) {
    one_by_one.add(bgr[3 * i + 2], bgr[3 * i + 1], bgr[3 * i]);
    ref.add(bgr[3 * i + 2], bgr[3 * i + 1], bgr[3 * i]);
  }
  ASSERT_EQ(fast.count(), n);
  const ColorFeatures a = fast.finish(), b = one_by_one.finish(), r = ref.finish();
  const auto& names = image_feature_names();
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string name = names[kRMean + i];
    const bool circular_hue = mode == HueStatistics::circular && (i == 6 || i == 7);
    if (!circular_hue) {
      // The same sums in the same order: the same values.
      EXPECT_DOUBLE_EQ(a[i], r[i]) << name;
      EXPECT_DOUBLE_EQ(b[i], r[i]) << name;
    } else if (i == 6) {
      // The same angles, summed as unit-vector differences: equal to rounding.
      EXPECT_NEAR(std::remainder(a[i] - r[i], 360.0), 0.0, 1e-9) << name;
      EXPECT_NEAR(std::remainder(b[i] - r[i], 360.0), 0.0, 1e-9) << name;
    } else {
      EXPECT_NEAR(a[i], r[i], 1e-9) << name;
      EXPECT_NEAR(b[i], r[i], 1e-9) << name;
    }
  }
}

TEST(Color, TableStatisticsEqualThePerPixelConversion) {
  std::mt19937 rng(7);
  Colors uniform;
  for (int i = 0; i < 3 * 30000; ++i) uniform.push_back(std::uint8_t(rng() & 0xff));
  Colors straddle = noisy({35, 30, 220}, 4.0, 5000, 1);  // hues on both sides of red (0°)
  const Colors other_side = noisy({30, 35, 220}, 4.0, 5000, 2);
  straddle.insert(straddle.end(), other_side.begin(), other_side.end());
  const std::pair<std::string, Colors> sets[] = {
      {"noisy blue", noisy({210, 90, 40}, 3.0, 20000, 3)},
      {"noisy red across 0 deg", noisy({40, 40, 220}, 3.0, 20000, 4)},
      {"two reds either side of 0 deg", straddle},
      {"noisy green, strong noise", noisy({60, 180, 20}, 20.0, 20000, 5)},
      {"noisy grey (hues everywhere)", noisy({128, 128, 128}, 3.0, 20000, 6)},
      {"noisy near black", noisy({8, 12, 10}, 3.0, 20000, 8)},
      {"noisy near white (clamped)", noisy({252, 250, 253}, 3.0, 20000, 9)},
      {"uniform random colours", uniform},
      {"barely noisy blue", noisy({210, 90, 40}, 0.4, 20000, 10)},
  };
  for (const auto& [what, bgr] : sets)
    for (const HueStatistics mode : {HueStatistics::circular, HueStatistics::linear}) expect_same_as_per_pixel(bgr, mode, what);
}

TEST(Color, OneHueGivesItsExactHueAndZeroHueDeviation) {
  // Orange at three saturations and values (hue 30° each: 60 · 100 / 200 = 60 · 50 / 100 = 60 · 60 / 120), then a
  // flat colour, then greys with red (hue 0 both).
  for (const HueStatistics mode : {HueStatistics::circular, HueStatistics::linear}) {
    ColorAccumulator orange(mode);
    const std::uint8_t shades[] = {0, 100, 200, 0, 50, 100, 40, 100, 160};  // BGR
    for (int k = 0; k < 300; ++k) orange.add_bgr(shades + 3 * (k % 3), 1);
    const ColorFeatures f = orange.finish();
    EXPECT_EQ(f[6], 30.0);
    EXPECT_EQ(f[7], 0.0);
    EXPECT_GT(f[9], 0.0);  // the saturations differ

    ColorAccumulator flat(mode);
    Colors row;
    for (int k = 0; k < 1000; ++k) row.insert(row.end(), {200, 80, 30});
    flat.add_bgr(row.data(), 1000);
    const ColorFeatures g = flat.finish();
    const Hsv hsv = rgb_to_hsv(30, 80, 200);
    EXPECT_EQ(g[0], 30.0);
    EXPECT_EQ(g[2], 80.0);
    EXPECT_EQ(g[4], 200.0);
    EXPECT_NEAR(g[6], hsv.h, 1e-12);
    EXPECT_EQ(g[8], hsv.s);
    EXPECT_EQ(g[10], hsv.v);
    for (const std::size_t i : {1, 3, 5, 7, 9, 11}) EXPECT_EQ(g[i], 0.0) << image_feature_names()[kRMean + i];

    ColorAccumulator grey_and_red(mode);
    for (const auto& [r, g_, b] : {std::tuple{90, 90, 90}, std::tuple{255, 0, 0}, std::tuple{0, 0, 0}, std::tuple{120, 7, 7}})
      grey_and_red.add(std::uint8_t(r), std::uint8_t(g_), std::uint8_t(b));
    EXPECT_EQ(grey_and_red.finish()[6], 0.0);
    EXPECT_EQ(grey_and_red.finish()[7], 0.0);
  }
}

TEST(Color, AnObjectBelowTheGreyChromaHasHueZeroAndAColouredOneKeepsItsHue) {
  // A white tinted blue by a white balance (max − min 10) and a dark black tinted green (max − min 4): their hue
  // is the tint's, noise; with grey_chroma 24 they are grey.
  const std::vector<std::array<std::uint8_t, 3>> white = {{250, 244, 240}, {252, 246, 243}, {249, 243, 239}};  // BGR
  const std::vector<std::array<std::uint8_t, 3>> black = {{22, 26, 23}, {21, 25, 22}};
  const std::vector<std::array<std::uint8_t, 3>> yellow = {{20, 230, 235}, {25, 228, 240}};
  for (const HueStatistics mode : {HueStatistics::circular, HueStatistics::linear}) {
    auto stats = [&](const std::vector<std::array<std::uint8_t, 3>>& px, double grey) {
      ColorAccumulator a(mode, grey);
      for (int k = 0; k < 50; ++k)
        for (const auto& p : px) a.add_bgr(p.data(), 1);
      return a.finish();
    };
    EXPECT_GT(stats(white, 0.0)[6], 200.0);  // blue-ish
    EXPECT_GT(stats(black, 0.0)[6], 100.0);  // green-ish
    for (const auto* px : {&white, &black}) {
      const ColorFeatures f = stats(*px, 24.0);
      EXPECT_EQ(f[6], 0.0);
      EXPECT_EQ(f[7], 0.0);
      EXPECT_EQ(f[8], stats(*px, 0.0)[8]);  // saturation and value are the same either way
      EXPECT_EQ(f[10], stats(*px, 0.0)[10]);
    }
    EXPECT_EQ(stats(yellow, 24.0)[6], stats(yellow, 0.0)[6]);
    EXPECT_GT(stats(yellow, 24.0)[6], 50.0);
    // The white's mean chroma is 29 / 3: a grey chroma just below keeps its hue, just above makes it grey.
    EXPECT_GT(stats(white, 9.6)[6], 200.0);
    EXPECT_EQ(stats(white, 9.7)[6], 0.0);
  }
  ColorAccumulator a(HueStatistics::circular, 24.0);
  a.add(240, 244, 250);
  a.reset();  // keeps its grey chroma
  a.add(240, 244, 250);
  EXPECT_EQ(a.finish()[6], 0.0);
}

}  // namespace
}  // namespace ris::vision
