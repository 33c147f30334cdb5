#include "ris/execution/dtw.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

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

// The accumulated-cost recurrence over two rows within the band, with the local cost `cost(i, j)`. Only the
// cells a row reads outside the previous row's band are reset, so a band costs O(N · band width).
template <typename Cost>
double accumulate(std::size_t n, std::size_t m, double window, Cost cost) {
  thread_local std::vector<double> prev, curr;
  prev.assign(m, kInf);
  curr.assign(m, kInf);
  std::size_t prev_lo = 0, prev_hi = 0;
  bool first = true;
  for (std::size_t i = 0; i < n; ++i) {
    const auto [lo, hi] = sakoe_chiba_band(i, n, m, window);
    if (!first) {
      // Cells of prev this row reads but the previous row did not write (the band only moves right).
      for (std::size_t j = prev_hi + 1; j <= hi; ++j) prev[j] = kInf;
      for (std::size_t j = (lo > 0 ? lo - 1 : 0); j < prev_lo; ++j) prev[j] = kInf;
    }
    if (lo > 0) curr[lo - 1] = kInf;
    for (std::size_t j = lo; j <= hi; ++j) {
      double best;
      if (i == 0 && j == 0) {
        best = 0.0;
      } else {
        best = kInf;
        if (i > 0) best = std::min(best, prev[j]);
        if (j > lo) best = std::min(best, curr[j - 1]);
        if (i > 0 && j > 0) best = std::min(best, prev[j - 1]);
      }
      curr[j] = best + cost(i, j);
    }
    std::swap(prev, curr);
    prev_lo = lo;
    prev_hi = hi;
    first = false;
  }
  return prev[m - 1] / double(n + m);
}
}  // namespace

double dtw(const double* x, std::size_t n, const double* y, std::size_t m, double window) {
  if (n == 0 || m == 0) throw InputError("dtw: an empty sequence");
  if (window < 1.0) return accumulate(n, m, window, [&](std::size_t i, std::size_t j) { return std::abs(x[i] - y[j]); });
  // No band: one row updated in place, the diagonal predecessor carried in a register, no branches inside.
  thread_local std::vector<double> row;
  row.resize(m);
  row[0] = std::abs(x[0] - y[0]);
  for (std::size_t j = 1; j < m; ++j) row[j] = row[j - 1] + std::abs(x[0] - y[j]);
  for (std::size_t i = 1; i < n; ++i) {
    const double xi = x[i];
    double diag = row[0];
    row[0] += std::abs(xi - y[0]);
    for (std::size_t j = 1; j < m; ++j) {
      const double up = row[j];
      row[j] = std::abs(xi - y[j]) + std::min(std::min(up, row[j - 1]), diag);
      diag = up;
    }
  }
  return row[m - 1] / double(n + m);
}

double discrepancy(const FeatureTrajectory& a, const FeatureTrajectory& b, const DtwParams& params) {
  params.validate();
  if (a.samples() == 0 || b.samples() == 0) throw InputError("discrepancy: an empty trajectory");
  if (a.features() != b.features())
    throw InputError(fmt::format("discrepancy: {} features against {}", a.features(), b.features()));
  const std::size_t n = a.samples(), m = b.samples();
  if (params.mode == DtwMode::joint)
    return accumulate(n, m, params.window, [&](std::size_t i, std::size_t j) {
      return (a.values.row(Eigen::Index(i)) - b.values.row(Eigen::Index(j))).norm();
    });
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
