#include "ris/vision/color.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ris::vision {

HueStatistics parse_hue_statistics(const std::string& name) { return kHueStatistics.parse(name, "hue statistics"); }

std::string to_string(HueStatistics s) { return kHueStatistics.name(s); }

std::vector<features::FeatureDef> color_feature_defs() {
  std::vector<features::FeatureDef> defs;
  for (const std::string c : {"r", "g", "b", "h", "s", "v"}) {
    const bool hue = c == "h";
    defs.push_back({c + "_mean", hue ? "deg" : "", 0.0, hue ? 360.0 : 255.0, hue});
    defs.push_back({c + "_std", hue ? "deg" : "", 0.0, hue ? 180.0 : 127.5, false});
  }
  return defs;
}

Hsv rgb_to_hsv(double r, double g, double b) {
  const double v = std::max({r, g, b});
  const double delta = v - std::min({r, g, b});
  Hsv out;
  out.v = v;
  out.s = v > 0.0 ? 255.0 * delta / v : 0.0;
  if (delta <= 0.0) return out;  // grey: hue undefined, reported as 0
  double h;
  if (v == r) {
    h = 60.0 * (g - b) / delta;
  } else if (v == g) {
    h = 120.0 + 60.0 * (b - r) / delta;
  } else {
    h = 240.0 + 60.0 * (r - g) / delta;
  }
  if (h < 0.0) h += 360.0;
  out.h = h >= 360.0 ? h - 360.0 : h;
  return out;
}

std::array<double, 3> hsv_to_rgb(double h, double s, double v) {
  if (!std::isfinite(h)) h = 0.0;
  h = std::fmod(std::fmod(h, 360.0) + 360.0, 360.0);
  s = std::clamp(s, 0.0, 255.0) / 255.0;
  v = std::clamp(v, 0.0, 255.0);
  const double c = v * s, hp = h / 60.0, x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0)), m = v - c;
  double r = 0, g = 0, b = 0;
  if (hp < 1) r = c, g = x;
  else if (hp < 2) r = x, g = c;
  else if (hp < 3) g = c, b = x;
  else if (hp < 4) g = x, b = c;
  else if (hp < 5) r = x, b = c;
  else r = c, b = x;
  return {r + m, g + m, b + m};
}

void ColorAccumulator::add(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  // Neighbouring pixels of an object are often the same colour: reuse the last conversion.
  const std::uint32_t key = (std::uint32_t{r} << 16) | (std::uint32_t{g} << 8) | b;
  if (key != last_key_) {
    last_key_ = key;
    last_ = rgb_to_hsv(r, g, b);
    if (n_ == 0) ref_ = {double(r), double(g), double(b), last_.h, last_.s, last_.v};
    const double a = (last_.h - ref_[3]) * (std::numbers::pi / 180.0);
    last_cos_ = std::cos(a);
    last_sin_ = std::sin(a);
  }
  const double c[6] = {double(r), double(g), double(b), last_.h, last_.s, last_.v};
  for (int i = 0; i < 6; ++i) {
    const double d = c[i] - ref_[i];
    sum_[i] += d;
    sum_sq_[i] += d * d;
  }
  sum_cos_ += last_cos_;
  sum_sin_ += last_sin_;
  ++n_;
}

ColorFeatures ColorAccumulator::finish() const {
  ColorFeatures f{};
  if (n_ == 0) return f;
  const double n = static_cast<double>(n_);
  for (int i = 0; i < 6; ++i) {
    const double mean_d = sum_[i] / n;
    f[2 * i] = ref_[i] + mean_d;
    f[2 * i + 1] = std::sqrt(std::max(0.0, sum_sq_[i] / n - mean_d * mean_d));
  }
  if (hue_mode_ == HueStatistics::circular) {
    // Mean direction and angular deviation sqrt(2 (1 - R)), about the first hue.
    const double c = sum_cos_ / n, s = sum_sin_ / n;
    const double resultant = std::min(1.0, std::hypot(c, s));
    double mean = ref_[3] + (resultant > 1e-12 ? std::atan2(s, c) * (180.0 / std::numbers::pi) : 0.0);
    mean = std::fmod(mean + 360.0, 360.0);
    f[6] = mean >= 360.0 ? 0.0 : mean;
    f[7] = std::sqrt(std::max(0.0, 2.0 * (1.0 - resultant))) * (180.0 / std::numbers::pi);
  }
  return f;
}

}  // namespace ris::vision
