// Action recognition's discrepancy (thesis 6.1.2): Dynamic Time Warping of each feature separately with the
// L2 (here absolute-difference) local cost, the optimal path's accumulated cost normalized by N + M (Eq. 6.8),
// summed over the features (Eq. 6.9).
//
// The thesis' per-dimension sum is the default and the reference. Two documented options:
//  - a Sakoe–Chiba band: the path stays within window · max(N, M) columns (plus the slope M / N) of the
//    diagonal, which forbids pathological warps and costs O(N · band width);
//  - a joint multi-dimensional DTW, one warping path for all features with the Euclidean local cost, which
//    keeps the features' timing together (the per-dimension sum lets each feature warp on its own);
//  - no warping at all ("rms"): the time-normalized RMS distance of sample k to sample k, what the action
//    figures report. A band of b samples lets a feature that moves v per sample be off by up to b · v for free
//    (a push of 12 cm in 40 samples, band 2: 6 mm), which a search then spends on the other features' noise.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <utility>

#include "ris/core/config.h"
#include "ris/execution/feature_trajectory.h"

namespace ris::execution {

enum class DtwMode {
  per_dimension,  ///< Thesis Eq. 6.9: Σ over features of each feature's normalized DTW cost.
  joint,          ///< One path for all features, Euclidean local cost, normalized by N + M.
  rms,            ///< No warping: sqrt(mean over k of |a_k − b_k|²) [feature units]; needs N = M; ignores the window.
};
inline constexpr auto kDtwModes = config::enum_table<DtwMode>(
    {{"per-dimension", DtwMode::per_dimension}, {"joint", DtwMode::joint}, {"rms", DtwMode::rms}});

struct DtwParams {
  DtwMode mode = DtwMode::per_dimension;
  double window = 1.0;  ///< Sakoe–Chiba band half-width as a fraction of the longer sequence, in (0, 1]; 1 = none.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("mode", mode, kDtwModes)("window", window);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static DtwParams from_json(const nlohmann::json& j, const std::string& path = "dtw") {
    return config::from_json<DtwParams>(j, path);
  }
};

/// The normalized DTW cost of two 1-D sequences (Eq. 6.8), in O(N·M) time (O(N·w) with a band) and O(N + M)
/// memory. Bit-identical to the textbook recurrence over the full matrix: the matrix is swept by anti-diagonals, whose
/// cells are independent and go through SIMD registers, with the same arithmetic per cell in the same order.
double dtw(const double* x, std::size_t n, const double* y, std::size_t m, double window = 1.0);
/// The columns [first, last] of row i (of n) that the Sakoe–Chiba band of half-width `window` (a fraction of the
/// longer sequence, (0, 1]; 1 = none) lets a path of an n × m accumulated-cost matrix visit: within
/// window · max(n, m) columns, plus the slope m / n so that a monotone path always exists, of the diagonal
/// j = i (m − 1) / (n − 1).
std::pair<std::size_t, std::size_t> sakoe_chiba_band(std::size_t i, std::size_t n, std::size_t m, double window);

/// The discrepancy d of two trajectories with the same features (their times are ignored: DTW aligns the
/// samples; mode rms pairs them by index). Throws InputError when the features differ, a trajectory is empty, or
/// mode rms gets trajectories of different lengths.
double discrepancy(const FeatureTrajectory& a, const FeatureTrajectory& b, const DtwParams& params = {});

namespace detail {

/// The instruction sets of dtw's and discrepancy's inner loops. One build carries them all and uses the widest the
/// processor has (checked at run time, so the binaries need nothing beyond x86-64); every set gives bit-identical
/// results.
enum class DtwIsa {
  baseline,  ///< what the build targets (SSE2 on x86-64)
  avx2,      ///< x86 with AVX2
};
/// "baseline" or "avx2".
constexpr const char* dtw_isa_name(DtwIsa isa) { return isa == DtwIsa::avx2 ? "avx2" : "baseline"; }
/// Whether this processor runs `isa`.
bool dtw_isa_supported(DtwIsa isa);
/// Makes dtw and discrepancy use `isa` on every thread (std::nullopt: the widest supported again), so that the tests
/// and benchmarks can run each set; not meant for calls racing dtw on other threads. Throws InputError when the
/// processor lacks `isa`.
void dtw_force_isa(std::optional<DtwIsa> isa);

}  // namespace detail

}  // namespace ris::execution
