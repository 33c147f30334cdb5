#include "ris/execution/dtw.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define RIS_DTW_X86 1
#else
#define RIS_DTW_X86 0
#endif

#include "ris/core/error.h"

namespace ris::execution {

void DtwParams::validate() const {
  if (!(window > 0.0 && window <= 1.0)) throw InputError(fmt::format("dtw: window = {} must be in (0, 1]", window));
}

std::pair<std::size_t, std::size_t> sakoe_chiba_band(std::size_t i, std::size_t n, std::size_t m, double window) {
  if (window >= 1.0) return {0, m - 1};
  const double centre = n > 1 ? double(i) * double(m - 1) / double(n - 1) : 0.0;
  const double half = window * double(std::max(n, m)) + std::max(double(m) / double(n), 1.0);
  const auto lo = std::size_t(std::max(0.0, std::floor(centre - half)));
  const auto hi = std::size_t(std::min(double(m - 1), std::ceil(centre + half)));
  return {lo, hi};
}

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// The accumulated cost D(i, j) = cost(i, j) + min(D(i−1, j), D(i, j−1), D(i−1, j−1)) is computed by anti-diagonals
// (a wavefront): the three cells a cell reads lie on the two diagonals before its own (k = i + j), so the cells of
// one diagonal are independent of each other and its loop vectorizes, which a row's loop (each cell waiting for
// its left neighbour) cannot.
//
// Indexing: three buffers of n + 1 entries (and some padding) hold the diagonals k, k − 1 and k − 2 by row,
// diag[i + 1] = D(i, k − i); entry 0 stands for row −1 above the matrix. For the cell (i, j = k − i):
//   up   D(i − 1, j)     = prev1[i]        left D(i, j − 1) = prev1[i + 1]        diagonal D(i − 1, j − 1) = prev2[i]
// j falls as i rises, so y is read reversed (yr[m − 1 − j]) to keep both sequences' loads contiguous in i.
// Every entry outside a diagonal's cells (out of the matrix or of the band) is kept at ∞, as the reference's full
// matrix has it, so the loop needs no bound checks. Each cell is the reference's arithmetic in the reference's order
// (cost + min(min(up, left), diagonal), std::min's comparisons included), so the result is bit-identical to it.

// The rows [first, last] of the cells of each diagonal that the band lets a path visit. Row i's band [lo_i, hi_i]
// meets diagonal k when lo_i + i ≤ k ≤ hi_i + i; both bounds rise strictly with i (the band only moves right), so
// the rows form one interval and both its ends only move down the rows from one diagonal to the next.
class DiagonalSpans {
 public:
  DiagonalSpans(std::size_t n, std::size_t m, double window) : n_(n) {
    thread_local std::vector<std::size_t> lo, hi;
    lo.resize(n);
    hi.resize(n);
    for (std::size_t i = 0; i < n; ++i) std::tie(lo[i], hi[i]) = sakoe_chiba_band(i, n, m, window);
    lo_ = lo.data();
    hi_ = hi.data();
  }
  /// Moves to diagonal k (called for k = 0, 1, 2, … in turn).
  void advance(std::size_t k) {
    while (last_ + 1 < n_ && lo_[last_ + 1] + last_ + 1 <= k) ++last_;
    while (first_ < n_ && hi_[first_] + first_ < k) ++first_;
  }
  std::size_t first() const { return first_; }
  std::size_t last() const { return last_; }  ///< last() < first() for a diagonal the band misses entirely

 private:
  std::size_t n_;
  const std::size_t* lo_;
  const std::size_t* hi_;
  std::size_t first_ = 0, last_ = 0;
};

// The inner loops, over count consecutive cells of one diagonal: out[t] = cost + min(min(up[t], up[t + 1]), diag[t])
// (up + 1 is left), compiled once per instruction set; the rest of the code is shared. They are written with
// explicit vectors rather than left to the auto-vectorizer, which leaves them scalar at -O2 (GCC 12's very cheap
// cost model).
//
// The 1-D cost |xs[t] − ys[t]| with GCC's vector extensions, W = sizeof...(I) lanes at a time: `b < a ? b : a` is
// std::min(a, b), NaNs included, and compiles to one minpd; the absolute value clears the sign bit. The loop is bound
// by its loads, so `left` is not loaded but made from `above` and the next vector (lanes 1 … W of the pair), which
// reads up to W − 1 entries past the diagonal's end: the buffers have kPadding spare entries.
constexpr std::size_t kPadding = 4;  // the widest W
template <std::size_t W>
struct Lanes {  // (a typedef local to the function template would lose its vector_size)
  typedef double V __attribute__((vector_size(W * sizeof(double))));
  typedef std::int64_t Bits __attribute__((vector_size(W * sizeof(double))));
};
template <std::size_t... I>
[[gnu::always_inline]] inline void relax_abs(std::index_sequence<I...>, const double* xs, const double* ys,
                                             double* out, const double* up, const double* diag, std::size_t count) {
  constexpr std::size_t W = sizeof...(I);
  static_assert(W <= kPadding);
  using V = typename Lanes<W>::V;
  using Bits = typename Lanes<W>::Bits;
  const Bits magnitude = ~(Bits)(-V{});  // all bits but the sign (that of −0.0)
  V above;
  std::memcpy(&above, up, sizeof above);
  std::size_t t = 0;
  for (; t + W <= count; t += W) {
    V x, y, next, corner;
    std::memcpy(&x, xs + t, sizeof x);
    std::memcpy(&y, ys + t, sizeof y);
    std::memcpy(&next, up + t + W, sizeof next);
    std::memcpy(&corner, diag + t, sizeof corner);
    const V left = __builtin_shufflevector(above, next, (I + 1)...);
    const V cost = (V)((Bits)(x - y) & magnitude);
    const V best = left < above ? left : above;
    const V cell = cost + (corner < best ? corner : best);
    std::memcpy(out + t, &cell, sizeof cell);
    above = next;
  }
  for (; t < count; ++t) out[t] = std::abs(xs[t] - ys[t]) + std::min(std::min(up[t], up[t + 1]), diag[t]);
}
void relax_abs_baseline(const double* xs, const double* ys, double* out, const double* up, const double* diag,
                        std::size_t count) {
  relax_abs(std::make_index_sequence<2>(), xs, ys, out, up, diag, count);
}

// The joint cost: the Euclidean distance over `features` columns (as + f · a_stride against bs + f · b_stride), the
// squares summed in the features' order as Eigen's (a.row(i) − b.row(j)).norm() sums them.
double euclidean(const double* as, std::size_t a_stride, const double* bs, std::size_t b_stride,
                 std::size_t features) {
  const double d0 = as[0] - bs[0];
  double s = d0 * d0;
  for (std::size_t f = 1; f < features; ++f) {
    const double d = as[f * a_stride] - bs[f * b_stride];
    s += d * d;
  }
  return std::sqrt(s);
}
// Written with intrinsics, as std::sqrt's errno keeps the compiler from vectorizing it. _mm_min_pd(a, b) is
// a < b ? a : b, so _mm_min_pd(left, up) is std::min(up, left), NaNs included, as the compiler's own loops have it.
void relax_joint_baseline(const double* as, std::size_t a_stride, const double* bs, std::size_t b_stride,
                          std::size_t features, double* out, const double* up, const double* diag, std::size_t count) {
  std::size_t t = 0;
#ifdef __SSE2__
  for (; t + 2 <= count; t += 2) {
    __m128d d = _mm_sub_pd(_mm_loadu_pd(as + t), _mm_loadu_pd(bs + t));
    __m128d s = _mm_mul_pd(d, d);
    for (std::size_t f = 1; f < features; ++f) {
      d = _mm_sub_pd(_mm_loadu_pd(as + f * a_stride + t), _mm_loadu_pd(bs + f * b_stride + t));
      s = _mm_add_pd(s, _mm_mul_pd(d, d));
    }
    const __m128d best =
        _mm_min_pd(_mm_loadu_pd(diag + t), _mm_min_pd(_mm_loadu_pd(up + t + 1), _mm_loadu_pd(up + t)));
    _mm_storeu_pd(out + t, _mm_add_pd(_mm_sqrt_pd(s), best));
  }
#endif
  for (; t < count; ++t)
    out[t] = euclidean(as + t, a_stride, bs + t, b_stride, features) + std::min(std::min(up[t], up[t + 1]), diag[t]);
}

#if RIS_DTW_X86
[[gnu::target("avx2")]] void relax_abs_avx2(const double* xs, const double* ys, double* out, const double* up,
                                            const double* diag, std::size_t count) {
  relax_abs(std::make_index_sequence<4>(), xs, ys, out, up, diag, count);
}
// The baseline's joint loop four cells at a time. "avx2" leaves FMA off on purpose: GCC would fuse the multiplies and
// adds by default in C++ (intrinsics included), rounding the squares' sum differently from the reference.
[[gnu::target("avx2")]] void relax_joint_avx2(const double* as, std::size_t a_stride, const double* bs,
                                              std::size_t b_stride, std::size_t features, double* out,
                                              const double* up, const double* diag, std::size_t count) {
  std::size_t t = 0;
  for (; t + 4 <= count; t += 4) {
    __m256d d = _mm256_sub_pd(_mm256_loadu_pd(as + t), _mm256_loadu_pd(bs + t));
    __m256d s = _mm256_mul_pd(d, d);
    for (std::size_t f = 1; f < features; ++f) {
      d = _mm256_sub_pd(_mm256_loadu_pd(as + f * a_stride + t), _mm256_loadu_pd(bs + f * b_stride + t));
      s = _mm256_add_pd(s, _mm256_mul_pd(d, d));
    }
    const __m256d best = _mm256_min_pd(_mm256_loadu_pd(diag + t),
                                       _mm256_min_pd(_mm256_loadu_pd(up + t + 1), _mm256_loadu_pd(up + t)));
    _mm256_storeu_pd(out + t, _mm256_add_pd(_mm256_sqrt_pd(s), best));
  }
  for (; t < count; ++t)
    out[t] = euclidean(as + t, a_stride, bs + t, b_stride, features) + std::min(std::min(up[t], up[t + 1]), diag[t]);
}
#endif

using RelaxAbs = decltype(&relax_abs_baseline);
using RelaxJoint = decltype(&relax_joint_baseline);

struct Kernels {
  RelaxAbs abs;
  RelaxJoint joint;
};

// The 1-D local cost |x_i − y_j|.
struct AbsCost {
  const double* x;
  const double* yr;  // y reversed
  std::size_t m;
  RelaxAbs kernel;

  double at(std::size_t i, std::size_t j) const { return std::abs(x[i] - yr[m - 1 - j]); }
  // The cells i = first … first + count − 1 of diagonal k; `out`, `up` and `diag` point at their entries.
  void relax(std::size_t k, std::size_t first, std::size_t count, double* out, const double* up,
             const double* diag) const {
    kernel(x + first, yr + (m - 1 - k + first), out, up, diag, count);
  }
};

// The joint mode's local cost, the Euclidean distance of two samples. a is n × features and br (b with its rows
// reversed) m × features, both column-major.
struct JointCost {
  const double* a;
  const double* br;
  std::size_t n, m, features;
  RelaxJoint kernel;

  double at(std::size_t i, std::size_t j) const { return euclidean(a + i, n, br + (m - 1 - j), m, features); }
  void relax(std::size_t k, std::size_t first, std::size_t count, double* out, const double* up,
             const double* diag) const {
    kernel(a + first, n, br + (m - 1 - k + first), m, features, out, up, diag, count);
  }
};

template <class Cost>
double wavefront(const Cost& cost, std::size_t n, std::size_t m, double window) {
  thread_local std::vector<double> buffers[3];
  for (auto& b : buffers) b.assign(n + 1 + kPadding, kInf);
  // A diagonal's buffer and its cells' rows [first, last] (none when last < first).
  struct Diagonal {
    double* cells;
    std::size_t first, last;
  };
  Diagonal curr{buffers[0].data(), 0, 0}, prev1{buffers[1].data(), 1, 0}, prev2{buffers[2].data(), 1, 0};
  curr.cells[1] = cost.at(0, 0);  // diagonal 0; −1 and −2 have no cells
  DiagonalSpans spans(n, m, window);
  for (std::size_t k = 1; k + 2 <= n + m; ++k) {
    // Diagonal k takes the buffer of k − 3.
    const Diagonal old = prev2;
    prev2 = prev1;
    prev1 = curr;
    spans.advance(k);
    curr = {old.cells, spans.first(), spans.last()};
    std::size_t first = curr.first;
    // Row 0 is the reference's D(0, j) = cost + D(0, j − 1) rather than the min over three cells: equal for numbers,
    // but this way a NaN propagates along the row as it does there.
    if (first == 0) {
      curr.cells[1] = cost.at(0, k) + prev1.cells[1];
      first = 1;
    }
    if (first <= curr.last)
      cost.relax(k, first, curr.last - first + 1, curr.cells + first + 1, prev1.cells + first, prev2.cells + first);
    // Back to ∞ the cells of k − 3 that k did not overwrite: both ends of the span only move down the rows.
    for (std::size_t i = old.first; i <= old.last && i < curr.first; ++i) curr.cells[i + 1] = kInf;
  }
  return curr.cells[n] / double(n + m);
}

// The instruction set a test forced, or −1.
std::atomic<int> forced_isa{-1};

Kernels kernels() {
  using detail::DtwIsa;
  DtwIsa isa;
  if (const int forced = forced_isa.load(std::memory_order_relaxed); forced >= 0) {
    isa = DtwIsa(forced);
  } else {
    static const DtwIsa widest = detail::dtw_isa_supported(DtwIsa::avx2) ? DtwIsa::avx2 : DtwIsa::baseline;
    isa = widest;
  }
  switch (isa) {
#if RIS_DTW_X86
    case DtwIsa::avx2:
      return {relax_abs_avx2, relax_joint_avx2};
#endif
    default:
      return {relax_abs_baseline, relax_joint_baseline};
  }
}

}  // namespace

namespace detail {

bool dtw_isa_supported(DtwIsa isa) {
  switch (isa) {
    case DtwIsa::baseline:
      return true;
#if RIS_DTW_X86
    case DtwIsa::avx2:
      return __builtin_cpu_supports("avx2");
#endif
    default:
      return false;
  }
}

void dtw_force_isa(std::optional<DtwIsa> isa) {
  if (isa && !dtw_isa_supported(*isa))
    throw InputError(fmt::format("dtw: this processor lacks the instruction set {}", dtw_isa_name(*isa)));
  forced_isa.store(isa ? int(*isa) : -1, std::memory_order_relaxed);
}

}  // namespace detail

double dtw(const double* x, std::size_t n, const double* y, std::size_t m, double window) {
  if (n == 0 || m == 0) throw InputError("dtw: an empty sequence");
  thread_local std::vector<double> yr;
  yr.assign(y, y + m);
  std::reverse(yr.begin(), yr.end());
  return wavefront(AbsCost{x, yr.data(), m, kernels().abs}, n, m, window);
}

double discrepancy(const FeatureTrajectory& a, const FeatureTrajectory& b, const DtwParams& params) {
  params.validate();
  if (a.samples() == 0 || b.samples() == 0) throw InputError("discrepancy: an empty trajectory");
  if (a.features() != b.features())
    throw InputError(fmt::format("discrepancy: {} features against {}", a.features(), b.features()));
  const std::size_t n = a.samples(), m = b.samples();
  if (params.mode == DtwMode::rms) {
    if (n != m)
      throw InputError(fmt::format("discrepancy: mode rms pairs sample k with sample k, but the trajectories have {} and {} "
                                   "samples (resample them alike)",
                                   n, m));
    return std::sqrt((a.values - b.values).rowwise().squaredNorm().mean());
  }
  if (params.mode == DtwMode::joint) {
    const auto features = std::size_t(a.features());
    if (features == 0) return 0.0;  // every local cost is the norm of an empty vector
    thread_local std::vector<double> br;
    br.resize(m * features);
    for (std::size_t f = 0; f < features; ++f)
      for (std::size_t j = 0; j < m; ++j) br[f * m + (m - 1 - j)] = b.values(Eigen::Index(j), Eigen::Index(f));
    return wavefront(JointCost{a.values.data(), br.data(), n, m, features, kernels().joint}, n, m, params.window);
  }
  double d = 0.0;
  thread_local std::vector<double> x, y;
  for (Eigen::Index f = 0; f < a.features(); ++f) {
    x.assign(a.values.col(f).begin(), a.values.col(f).end());
    y.assign(b.values.col(f).begin(), b.values.col(f).end());
    d += dtw(x.data(), n, y.data(), m, params.window);
  }
  return d;
}

}  // namespace ris::execution
