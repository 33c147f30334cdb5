// Colour statistics over the pixels (2D) or points (3D) of one object: the RGB and HSV features of
// thesis 4.1.3.
//
// Units: R, G, B, S and V in [0, 255] (the 8-bit scale of the camera); H in degrees [0, 360), red at 0,
// green at 120, blue at 240. HSV is computed from the 8-bit RGB values in double precision, so a flat colour
// gives its exact hue rather than OpenCV's 2-degree bins.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/features/feature_schema.h"

namespace ris::vision {

/// How the hue mean and standard deviation are taken.
enum class HueStatistics {
  circular,  ///< ris' default: mean direction and angular deviation sqrt(2 (1 − R)) [deg] of the hue angles
             ///< (R: mean resultant length), so an object whose hues straddle red (359° and 1°) has mean 0°,
             ///< not 180°. The deviation equals the standard deviation for small spreads and is bounded
             ///< (at most √2 rad = 81.0°, for hues spread evenly around the circle, where the mean is undefined
             ///< and reported as the first pixel's hue).
  linear,    ///< The thesis' plain arithmetic mean and standard deviation of the hue values.
};

inline constexpr auto kHueStatistics =
    config::enum_table<HueStatistics>({{"circular", HueStatistics::circular}, {"linear", HueStatistics::linear}});

/// "circular" or "linear"; throws InputError otherwise.
HueStatistics parse_hue_statistics(const std::string& name);
std::string to_string(HueStatistics s);

struct Hsv {
  double h = 0.0;  ///< [deg] in [0, 360); 0 for greys, whose hue is undefined.
  double s = 0.0;  ///< [0, 255]
  double v = 0.0;  ///< [0, 255]
};

/// HSV of an 8-bit RGB colour (the hexcone model OpenCV uses).
Hsv rgb_to_hsv(double r, double g, double b);

/// The inverse: R, G, B in [0, 255] of a colour with hue h [deg, any real, taken modulo 360], saturation s and
/// value v in [0, 255] (clamped).
std::array<double, 3> hsv_to_rgb(double h, double s, double v);

/// Mean and standard deviation of R, G, B, H, S, V, in that order: {r_mean, r_std, g_mean, g_std, ...}.
using ColorFeatures = std::array<double, 12>;

/// The schema entries of the 12 colour features (r_mean, r_std, ..., v_std): means over [0, 255], standard
/// deviations over [0, 127.5] (the largest a [0, 255] variable can have); h_mean periodic over [0, 360) degrees,
/// h_std over [0, 180] degrees (the linear deviation's bound; the circular one stays below 81.0).
std::vector<features::FeatureDef> color_feature_defs();

/// Accumulates colours one pixel or point at a time. Standard deviations are population ones (divide by N).
///
/// The cost per colour is the same for every colour (no trigonometry, no cache of the last colour): R, G, B and
/// V are summed exactly in integers, S through one division, and the hue's cosine and sine come from a table of
/// 32,896 entries (0.5 MB, built once per process) indexed by the colour's max − min and |numerator|. The
/// circular sums are of the difference between each hue's unit vector and the first one's, turned to the first
/// hue in finish(). Results equal the per-pixel definition: R, G, B, S, V and the linear hue statistics exactly
/// (the same sums in the same order), the circular hue mean and deviation to rounding, and colours that all share
/// one hue (a flat colour, or one hue at several saturations and values) give exactly that hue and a zero hue
/// deviation.
class ColorAccumulator {
 public:
  /// `grey_chroma` [0, 255]: an object whose mean chroma (max − min of R, G, B, the hexcone's C) is below it is
  /// grey, and its hue mean and deviation are 0, as for a grey pixel. A camera's white balance tints white and
  /// black objects by a few DN in a direction that changes from frame to frame, which gives them a hue that is
  /// noise; 0 keeps the hue of any object (exact colours, the thesis' definition).
  explicit ColorAccumulator(HueStatistics hue = HueStatistics::circular, double grey_chroma = 0.0)
      : hue_mode_(hue), grey_chroma_(grey_chroma) {}
  void reset() { *this = ColorAccumulator(hue_mode_, grey_chroma_); }
  void add(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
    const std::uint8_t bgr[3] = {b, g, r};
    add_bgr(bgr, 1);
  }
  /// Adds `n` consecutive 8-bit pixels in OpenCV's BGR order (bgr[3k] blue, bgr[3k + 1] green, bgr[3k + 2]
  /// red): the same as add() on each in turn, without a call per pixel.
  void add_bgr(const std::uint8_t* bgr, std::size_t n);
  std::size_t count() const { return n_; }
  /// The 12 colour features; all zero when nothing was added.
  ColorFeatures finish() const;

 private:
  template <bool kCircular>
  void accumulate(const std::uint8_t* bgr, std::size_t n);
  void set_reference(int r, int g, int b);

  HueStatistics hue_mode_;
  double grey_chroma_ = 0.0;
  std::size_t n_ = 0;
  std::uint64_t sum_chroma_ = 0;  // of max − min, exactly
  // R, G, B, V: exact integer sums of the values and of their squares.
  std::array<std::uint64_t, 4> sum_{}, sum_sq_{};
  // The first colour: the reference of the sums taken in floating point, so a flat colour gives exactly zero
  // deviation.
  std::array<int, 4> ref_rgbv_{};
  double ref_h_ = 0.0, ref_s_ = 0.0;
  double ref_cos_ = 1.0, ref_sin_ = 0.0;  // circular: its hue's unit vector, from the table
  double sum_s_ = 0.0, sum_sq_s_ = 0.0;   // of (s - ref s), in the order added
  double sum_h_ = 0.0, sum_sq_h_ = 0.0;   // linear: of (h - ref h), in the order added
  double sum_cos_ = 0.0, sum_sin_ = 0.0;  // circular: of (cos h - ref cos) and (sin h - ref sin)
};

}  // namespace ris::vision
