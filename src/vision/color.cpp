#include "ris/vision/color.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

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

namespace {

// The hexcone model's hue [deg, 0..360) of a colour in sector 0, 1 or 2 (its maximum layer is red, green or
// blue) with numerator num (the difference of the other two layers) and delta = max − min; 0 for greys. One
// definition for rgb_to_hsv() and ColorAccumulator, so both give the same double.
inline double hue_of(int sector, double num, double delta) {
  if (delta <= 0.0) return 0.0;  // grey: hue undefined, reported as 0
  double h = 60.0 * num / delta;
  if (sector == 1) h = 120.0 + h;
  else if (sector == 2) h = 240.0 + h;
  if (h < 0.0) h += 360.0;
  return h >= 360.0 ? h - 360.0 : h;
}

// S [0, 255] of a colour of maximum v and delta = max − min (0 for black).
inline double saturation_of(double delta, double v) { return v > 0.0 ? 255.0 * delta / v : 0.0; }

}  // namespace

Hsv rgb_to_hsv(double r, double g, double b) {
  const double v = std::max({r, g, b});
  const double delta = v - std::min({r, g, b});
  const int sector = v == r ? 0 : v == g ? 1 : 2;
  const double nums[3] = {g - b, b - r, r - g};
  return {hue_of(sector, nums[sector], delta), saturation_of(delta, v), v};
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

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// The hue of an 8-bit colour is sector · 120° + 60° · num / delta, with integers |num| <= delta <= 255
// (delta = max − min; num the difference of the other two layers, as in rgb_to_hsv). Its cosine and sine come
// from the angle x = 60° · |num| / delta, tabulated at delta (delta + 1) / 2 + |num|: 32,896 entries of 16 bytes
// (0.5 MB). The colours of one object cluster in (delta, num), so an object touches a few hundred entries: a
// few kilobytes of the table, which stay in the L1/L2 cache over the object's pixels.
struct HueTrig {
  double c, s;
};
constexpr int kTrigEntries = 256 * 257 / 2;

const HueTrig* hue_trig() {
  // Built on first use, once per process (thread-safe static initialization): about 1 ms.
  static const std::vector<HueTrig> table = [] {
    std::vector<HueTrig> t(kTrigEntries);
    t[0] = {1.0, 0.0};  // greys: hue 0
    for (int d = 1; d < 256; ++d)
      for (int k = 0; k <= d; ++k) {
        const double a = (60.0 * k / d) * kDegToRad;
        t[std::size_t(d * (d + 1) / 2 + k)] = {std::cos(a), std::sin(a)};
      }
    return t;
  }();
  return table.data();
}

// cos and sin of the sectors' offsets 0°, 120° and 240°.
constexpr double kSectorCos[3] = {1.0, -0.5, -0.5};
constexpr double kSectorSin[3] = {0.0, 0.5 * std::numbers::sqrt3, -0.5 * std::numbers::sqrt3};
constexpr double kSign[2] = {1.0, -1.0};

// The hexcone's sector of a colour (its maximum layer: red before green before blue on ties, as rgb_to_hsv())
// and the numerator of its hue within the sector.
struct HueKey {
  int sector, num;
};
inline HueKey hue_key(int r, int g, int b, int v) {
  const int sector = r == v ? 0 : g == v ? 1 : 2;
  const int nums[3] = {g - b, b - r, r - g};
  return {sector, nums[sector]};
}

// cos and sin of the hue of (sector, num, delta), from the table. Colours of one hue give the same doubles: the
// same sector and the same ratio num / delta, so the same angle 60.0 * |num| / delta.
inline void hue_vector(const HueTrig* trig, HueKey k, int delta, double& c, double& s) {
  const HueTrig t = trig[delta * (delta + 1) / 2 + (k.num < 0 ? -k.num : k.num)];
  const double sx = t.s * kSign[k.num < 0];  // sin(-x) = -sin x
  c = kSectorCos[k.sector] * t.c - kSectorSin[k.sector] * sx;
  s = kSectorSin[k.sector] * t.c + kSectorCos[k.sector] * sx;
}

}  // namespace

void ColorAccumulator::set_reference(int r, int g, int b) {
  const int v = std::max({r, g, b}), delta = v - std::min({r, g, b});
  const HueKey k = hue_key(r, g, b, v);
  ref_rgbv_ = {r, g, b, v};
  ref_s_ = saturation_of(delta, v);
  ref_h_ = hue_of(k.sector, k.num, delta);
  if (hue_mode_ == HueStatistics::circular) hue_vector(hue_trig(), k, delta, ref_cos_, ref_sin_);
}

template <bool kCircular>
void ColorAccumulator::accumulate(const std::uint8_t* p, std::size_t pixels) {
  const HueTrig* trig = nullptr;
  if constexpr (kCircular) trig = hue_trig();
  // This call's sums in registers. The floating-point sums of S and of the linear hue continue the running ones
  // in the order the pixels come, exactly as adding them one at a time; the integer sums are exact in any order;
  // the circular ones are summed per call, then added.
  std::uint64_t sr = 0, sg = 0, sb = 0, sv = 0, qr = 0, qg = 0, qb = 0, qv = 0, sc = 0;
  double ss = sum_s_, qs = sum_sq_s_, sh = sum_h_, qh = sum_sq_h_;
  double hc = 0.0, hs = 0.0;
  const double ref_s = ref_s_, ref_h = ref_h_, ref_c = ref_cos_, ref_sn = ref_sin_;
  for (std::size_t i = 0; i < pixels; ++i, p += 3) {
    const int b = p[0], g = p[1], r = p[2];
    const int v = std::max(r, std::max(g, b));
    const int delta = v - std::min(r, std::min(g, b));
    sr += std::uint64_t(r);
    sg += std::uint64_t(g);
    sb += std::uint64_t(b);
    sv += std::uint64_t(v);
    sc += std::uint64_t(delta);
    qr += std::uint64_t(r * r);
    qg += std::uint64_t(g * g);
    qb += std::uint64_t(b * b);
    qv += std::uint64_t(v * v);
    // S as rgb_to_hsv computes it.
    const double ds = saturation_of(delta, v) - ref_s;
    ss += ds;
    qs += ds * ds;
    const HueKey k = hue_key(r, g, b, v);
    if constexpr (kCircular) {
      // The difference of the hue's unit vector from the first colour's: exactly 0 for the same hue, small for
      // hues near it, so the sums keep their precision where the deviation is small.
      double c, s;
      hue_vector(trig, k, delta, c, s);
      hc += c - ref_c;
      hs += s - ref_sn;
    } else {
      const double dh = hue_of(k.sector, k.num, delta) - ref_h;
      sh += dh;
      qh += dh * dh;
    }
  }
  n_ += pixels;
  sum_[0] += sr;
  sum_[1] += sg;
  sum_[2] += sb;
  sum_[3] += sv;
  sum_sq_[0] += qr;
  sum_sq_[1] += qg;
  sum_sq_[2] += qb;
  sum_sq_[3] += qv;
  sum_chroma_ += sc;
  sum_s_ = ss;
  sum_sq_s_ = qs;
  sum_h_ = sh;
  sum_sq_h_ = qh;
  sum_cos_ += hc;
  sum_sin_ += hs;
}

void ColorAccumulator::add_bgr(const std::uint8_t* bgr, std::size_t n) {
  if (n == 0) return;
  if (n_ == 0) set_reference(bgr[2], bgr[1], bgr[0]);
  if (hue_mode_ == HueStatistics::circular) accumulate<true>(bgr, n);
  else accumulate<false>(bgr, n);
}

ColorFeatures ColorAccumulator::finish() const {
  ColorFeatures f{};
  if (n_ == 0) return f;
  const double n = static_cast<double>(n_);
  // Mean and deviation of slot i from sums about its reference (the first colour's value).
  const auto put = [&](int i, double ref, double sum_d, double sum_sq_d) {
    const double mean_d = sum_d / n;
    f[std::size_t(2 * i)] = ref + mean_d;
    f[std::size_t(2 * i + 1)] = std::sqrt(std::max(0.0, sum_sq_d / n - mean_d * mean_d));
  };
  // R, G, B, V: the sums about the first colour, exactly, from the integer sums (integers below 2^53, so the
  // same doubles as summing x - ref in double one pixel at a time).
  constexpr int kSlot[4] = {0, 1, 2, 5};
  const auto total = static_cast<std::int64_t>(n_);
  for (int c = 0; c < 4; ++c) {
    const std::int64_t ref = ref_rgbv_[std::size_t(c)];
    const auto sum = static_cast<std::int64_t>(sum_[std::size_t(c)]);
    const auto sum_sq = static_cast<std::int64_t>(sum_sq_[std::size_t(c)]);
    put(kSlot[c], double(ref), double(sum - total * ref), double(sum_sq - 2 * ref * sum + total * ref * ref));
  }
  put(4, ref_s_, sum_s_, sum_sq_s_);
  if (double(sum_chroma_) < grey_chroma_ * n) {  // a grey object: hue undefined, 0 (f[6], f[7] stay 0)
    return f;
  }
  if (hue_mode_ == HueStatistics::linear) {
    put(3, ref_h_, sum_h_, sum_sq_h_);
    return f;
  }
  // Circular: mean direction and angular deviation sqrt(2 (1 - R)), about the first hue. The sums of
  // cos (h - ref) and sin (h - ref) are N + the turned sums of the differences D = e^(ih) - e^(i ref):
  // sum e^(i (h - ref)) = N + e^(-i ref) sum D. When every colour had the first hue, D is exactly 0 and so they are
  // N and 0, exactly as summing cos 0 and sin 0.
  const double a = ref_cos_ * sum_cos_ + ref_sin_ * sum_sin_, b = ref_cos_ * sum_sin_ - ref_sin_ * sum_cos_;
  const double c = (n + a) / n, s = b / n;
  const double resultant = std::min(1.0, std::hypot(c, s));
  double mean = ref_h_ + (resultant > 1e-12 ? std::atan2(s, c) * (180.0 / std::numbers::pi) : 0.0);
  mean = std::fmod(mean + 360.0, 360.0);
  f[6] = mean >= 360.0 ? 0.0 : mean;
  f[7] = std::sqrt(std::max(0.0, 2.0 * (1.0 - resultant))) * (180.0 / std::numbers::pi);
  return f;
}

}  // namespace ris::vision
