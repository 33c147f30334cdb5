#include "ris/execution/dtw.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "reference/reference.h"
#include "trajectories.h"
#include "support/test_util.h"

namespace ris::execution {
namespace {

TEST(DtwParams, JsonRoundTripsAndNamesBadFields) {
  DtwParams p;
  p.mode = DtwMode::joint;
  p.window = 0.25;
  const DtwParams q = DtwParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.mode, DtwMode::joint);
  EXPECT_EQ(q.window, 0.25);
  EXPECT_EQ(p.to_json()["mode"], "joint");
  EXPECT_EQ(DtwParams::from_json({{"mode", "per-dimension"}}).mode, DtwMode::per_dimension);
  RIS_EXPECT_THROW_MSG(DtwParams::from_json({{"window", "wide"}}), InputError,
                       "dtw.window: expected a number, got 'wide'");
  RIS_EXPECT_THROW_MSG(DtwParams::from_json({{"band", 0.5}}), InputError, "dtw.band", "unknown field 'band'");
  RIS_EXPECT_THROW_MSG(DtwParams::from_json({{"mode", "per_dimension"}}), InputError,
                       "dtw.mode: expected per-dimension, joint or rms, got 'per_dimension'");
  EXPECT_EQ(DtwParams::from_json({{"mode", "rms"}}).mode, DtwMode::rms);
  RIS_EXPECT_THROW_MSG(DtwParams::from_json({{"window", 0.0}}), InputError, "window = 0");
}

TEST(Dtw, TheWavefrontEqualsTheFullMatrixReference) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> len(1, 60);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> x(std::size_t(len(rng))), y(std::size_t(len(rng)));
    for (auto& v : x) v = u(rng);
    for (auto& v : y) v = u(rng);
    EXPECT_NEAR(dtw(x.data(), x.size(), y.data(), y.size()), dtw_reference(x.data(), x.size(), y.data(), y.size()), 1e-12);
  }
  // Identical sequences cost 0; a time-stretched copy costs (almost) 0 too, unlike a pointwise distance.
  std::vector<double> a, b;
  for (int k = 0; k < 40; ++k) a.push_back(std::sin(k * 0.2));
  for (int k = 0; k < 80; ++k) b.push_back(std::sin(k * 0.1));
  EXPECT_EQ(dtw(a.data(), a.size(), a.data(), a.size()), 0.0);
  EXPECT_LT(dtw(a.data(), a.size(), b.data(), b.size()), 0.03);  // the in-between samples of b cost a little
  std::vector<double> flat(80, 0.0);
  EXPECT_GT(dtw(a.data(), a.size(), flat.data(), flat.size()), 0.15);  // a flat line cannot be warped into a sine
  // With a band: the same as the full-matrix reference with the band, finite, never below the unbanded cost.
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> x(std::size_t(len(rng))), y(std::size_t(len(rng)));
    for (auto& v : x) v = u(rng);
    for (auto& v : y) v = u(rng);
    for (const double w : {0.05, 0.2, 0.5}) {
      const double banded = dtw(x.data(), x.size(), y.data(), y.size(), w);
      ASSERT_TRUE(std::isfinite(banded)) << x.size() << "x" << y.size() << " w " << w;
      EXPECT_NEAR(banded, dtw_reference(x.data(), x.size(), y.data(), y.size(), w), 1e-12);
      EXPECT_GE(banded, dtw(x.data(), x.size(), y.data(), y.size()) - 1e-12);
    }
  }
  RIS_EXPECT_THROW_MSG(dtw(a.data(), 0, b.data(), b.size()), InputError, "empty");
}

// The instruction sets this processor runs (the tests force each in turn with detail::dtw_force_isa).
std::vector<detail::DtwIsa> supported_isas() {
  std::vector<detail::DtwIsa> isas;
  for (const auto isa : {detail::DtwIsa::baseline, detail::DtwIsa::avx2})
    if (detail::dtw_isa_supported(isa)) isas.push_back(isa);
  return isas;
}
// Gives dtw back its own choice of instruction set at the end of a test.
struct WidestIsaAfterwards {
  ~WidestIsaAfterwards() { detail::dtw_force_isa(std::nullopt); }
};

std::vector<double> uniform(std::size_t n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> v(n);
  for (auto& x : v) x = u(rng);
  return v;
}

// The joint mode by the textbook recurrence over the full matrix, cells outside the band infinite (the shared
// dtw_joint_reference has no band).
double joint_reference(const FeatureTrajectory& a, const FeatureTrajectory& b, double window) {
  const std::size_t n = a.samples(), m = b.samples();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(n, std::vector<double>(m, inf));
  for (std::size_t i = 0; i < n; ++i) {
    const auto [lo, hi] = sakoe_chiba_band(i, n, m, window);
    for (std::size_t j = lo; j <= hi; ++j) {
      const double c = (a.values.row(Eigen::Index(i)) - b.values.row(Eigen::Index(j))).norm();
      if (i == 0 && j == 0) d[i][j] = c;
      else if (i == 0) d[i][j] = c + d[i][j - 1];
      else if (j == 0) d[i][j] = c + d[i - 1][j];
      else d[i][j] = c + std::min({d[i - 1][j], d[i][j - 1], d[i - 1][j - 1]});
    }
  }
  return d[n - 1][m - 1] / double(n + m);
}

FeatureTrajectory random_trajectory(std::size_t samples, Eigen::Index features, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  FeatureTrajectory t;
  t.values = Eigen::MatrixXd::NullaryExpr(Eigen::Index(samples), features, [&] { return u(rng); });
  for (std::size_t k = 0; k < samples; ++k) t.times.push_back(double(k));
  return t;
}

constexpr double kWindows[] = {0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0};

// The wavefront does the reference's arithmetic cell by cell in the reference's order, so the costs are equal to the
// last bit, with every instruction set, for every shape (1 × M and N × 1 included) and band.
TEST(Dtw, EveryInstructionSetEqualsTheFullMatrixReferenceExactly) {
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> len(1, 70);
  std::vector<std::pair<std::size_t, std::size_t>> shapes = {{1, 1}, {1, 2}, {2, 1}, {1, 70}, {70, 1}, {2, 2},
                                                            {3, 70}, {70, 3}, {500, 500}, {513, 487}};
  for (std::size_t k = 1; k <= 70; ++k) {
    shapes.emplace_back(1, k);
    shapes.emplace_back(k, 1);
    shapes.emplace_back(k, k);
  }
  for (int trial = 0; trial < 400; ++trial) shapes.emplace_back(len(rng), len(rng));
  const WidestIsaAfterwards restore;
  for (const auto isa : supported_isas()) {
    detail::dtw_force_isa(isa);
    for (const auto& [n, m] : shapes) {
      const auto x = uniform(n, rng), y = uniform(m, rng);
      for (const double w : kWindows) {
        if (n * m > 10000 && w != 0.1 && w != 1.0) continue;  // the long ones: one band and none
        const double fast = dtw(x.data(), n, y.data(), m, w);
        ASSERT_TRUE(std::isfinite(fast)) << detail::dtw_isa_name(isa) << " " << n << "x" << m << " w " << w;
        ASSERT_EQ(fast, dtw_reference(x.data(), n, y.data(), m, w))
            << detail::dtw_isa_name(isa) << " " << n << "x" << m << " w " << w;
      }
    }
  }
}

// A NaN sample makes its whole row or column NaN. Without a band every path then is NaN; with one, a cell beside the
// band may take the finite or infinite neighbour instead, depending on the order of std::min's comparisons. Either
// way the result is the reference's, which the wavefront reproduces comparison for comparison.
TEST(Dtw, ANanSampleGivesTheReferencesResultWithEveryInstructionSet) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<std::size_t> len(1, 40);
  const WidestIsaAfterwards restore;
  for (const auto isa : supported_isas()) {
    detail::dtw_force_isa(isa);
    for (int trial = 0; trial < 200; ++trial) {
      const std::size_t n = len(rng), m = len(rng);
      auto x = uniform(n, rng), y = uniform(m, rng);
      if (trial % 2) {
        x[rng() % n] = std::nan("");
      } else {
        y[rng() % m] = std::nan("");
      }
      EXPECT_TRUE(std::isnan(dtw(x.data(), n, y.data(), m))) << detail::dtw_isa_name(isa) << " " << n << "x" << m;
      for (const double w : kWindows) {
        const double fast = dtw(x.data(), n, y.data(), m, w), reference = dtw_reference(x.data(), n, y.data(), m, w);
        EXPECT_TRUE(std::isnan(reference) ? std::isnan(fast) : fast == reference)
            << detail::dtw_isa_name(isa) << " " << n << "x" << m << " w " << w << ": " << fast << " against "
            << reference;
      }
    }
  }
}

TEST(Dtw, BothModesEqualTheirFullMatrixReferencesExactlyWithEveryInstructionSet) {
  std::mt19937_64 rng(13);
  std::uniform_int_distribution<std::size_t> len(1, 70);
  std::uniform_int_distribution<Eigen::Index> features(1, 5);
  const WidestIsaAfterwards restore;
  for (const auto isa : supported_isas()) {
    detail::dtw_force_isa(isa);
    for (int trial = 0; trial < 150; ++trial) {
      const Eigen::Index f = features(rng);
      // 1 × M and N × 1 first.
      const std::size_t n = trial == 0 ? 1 : trial == 1 ? 40 : len(rng);
      const std::size_t m = trial == 0 ? 40 : trial == 1 ? 1 : len(rng);
      const FeatureTrajectory a = random_trajectory(n, f, rng), b = random_trajectory(m, f, rng);
      for (const double w : kWindows) {
        DtwParams params;
        params.window = w;
        double sum = 0.0;
        for (Eigen::Index k = 0; k < f; ++k)
          sum += dtw_reference(a.values.col(k).data(), n, b.values.col(k).data(), m, w);
        EXPECT_EQ(discrepancy(a, b, params), sum) << detail::dtw_isa_name(isa) << " " << n << "x" << m << " w " << w;
        params.mode = DtwMode::joint;
        EXPECT_EQ(discrepancy(a, b, params), joint_reference(a, b, w))
            << detail::dtw_isa_name(isa) << " " << n << "x" << m << "x" << f << " w " << w;
        if (w == 1.0) {
          EXPECT_EQ(discrepancy(a, b, params), dtw_joint_reference(a, b));
        }
      }
    }
  }
}

TEST(Dtw, TrajectoriesWithoutFeaturesCostNothingInBothModes) {
  FeatureTrajectory a, b;
  a.times = {0, 1, 2};
  b.times = {0, 1};
  a.values.resize(3, 0);
  b.values.resize(2, 0);
  DtwParams joint;
  joint.mode = DtwMode::joint;
  EXPECT_EQ(discrepancy(a, b), 0.0);
  EXPECT_EQ(discrepancy(a, b, joint), dtw_joint_reference(a, b));
  EXPECT_EQ(discrepancy(a, b, joint), 0.0);
}

TEST(Dtw, TheInstructionSetsAreNamedAndTheBaselineIsAlwaysThere) {
  EXPECT_TRUE(detail::dtw_isa_supported(detail::DtwIsa::baseline));
  EXPECT_STREQ(detail::dtw_isa_name(detail::DtwIsa::avx2), "avx2");
  if (!detail::dtw_isa_supported(detail::DtwIsa::avx2))
    RIS_EXPECT_THROW_MSG(detail::dtw_force_isa(detail::DtwIsa::avx2), InputError, "lacks the instruction set avx2");
}

// Four samples at t = 0..3 of two features, row by row.
FeatureTrajectory four_samples(std::initializer_list<double> rows) {
  FeatureTrajectory t;
  t.times = {0, 1, 2, 3};
  t.values.resize(4, 2);
  auto it = rows.begin();
  for (Eigen::Index r = 0; r < 4; ++r)
    for (Eigen::Index c = 0; c < 2; ++c) t.values(r, c) = *it++;
  return t;
}

TEST(Dtw, DiscrepancySumsTheFeaturesAndTheJointModeKeepsThemTogether) {
  const FeatureTrajectory p = four_samples({0, 0, 1, 0, 1, 1, 1, 1});
  const FeatureTrajectory q = four_samples({0, 0, 0, 1, 1, 1, 1, 1});  // y rises first instead of x
  const double x_cost = dtw(p.values.col(0).data(), 4, q.values.col(0).data(), 4);
  const double y_cost = dtw(p.values.col(1).data(), 4, q.values.col(1).data(), 4);
  EXPECT_NEAR(discrepancy(p, q), x_cost + y_cost, 1e-15);
  EXPECT_EQ(discrepancy(p, q), 0.0) << "each feature warps on its own";
  DtwParams joint;
  joint.mode = DtwMode::joint;
  EXPECT_GT(discrepancy(p, q, joint), 0.0) << "one path for both: the order of the moves matters";
  EXPECT_NEAR(discrepancy(p, q, joint), dtw_joint_reference(p, q), 1e-15);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 50; ++trial) {
    FeatureTrajectory a, b;
    a.values = Eigen::MatrixXd::NullaryExpr(10 + trial % 7, 3, [&] { return u(rng); });
    b.values = Eigen::MatrixXd::NullaryExpr(5 + trial % 11, 3, [&] { return u(rng); });
    for (Eigen::Index k = 0; k < a.values.rows(); ++k) a.times.push_back(double(k));
    for (Eigen::Index k = 0; k < b.values.rows(); ++k) b.times.push_back(double(k));
    EXPECT_NEAR(discrepancy(a, b, joint), dtw_joint_reference(a, b), 1e-12);
  }
  FeatureTrajectory r = p;
  r.values.conservativeResize(Eigen::NoChange, 1);
  RIS_EXPECT_THROW_MSG(discrepancy(p, r), InputError, "2 features against 1");
}

TEST(Dtw, TheRmsModePairsSamplesByIndexAndForgivesNoLag) {
  // x rises one sample late: DTW aligns the rise for free, the time-normalized RMS does not.
  const FeatureTrajectory p = four_samples({0, 0, 1, 0, 2, 0, 2, 0});
  const FeatureTrajectory q = four_samples({0, 0, 0, 0, 1, 0, 2, 0});
  DtwParams rms;
  rms.mode = DtwMode::rms;
  EXPECT_EQ(discrepancy(p, q), 0.0) << "per-dimension DTW warps the lag away";
  EXPECT_NEAR(discrepancy(p, q, rms), std::sqrt((1.0 + 1.0) / 4.0), 1e-15);  // two samples 1 off, of four
  EXPECT_EQ(discrepancy(p, p, rms), 0.0);
  // The features together: a constant offset (3, 4) is 5 off at every sample.
  FeatureTrajectory shifted = p;
  shifted.values.col(0).array() += 3.0;
  shifted.values.col(1).array() += 4.0;
  EXPECT_NEAR(discrepancy(p, shifted, rms), 5.0, 1e-12);
  FeatureTrajectory longer = p;
  longer.values.conservativeResize(5, Eigen::NoChange);
  longer.values.row(4) << 2, 0;
  longer.times.push_back(4);
  RIS_EXPECT_THROW_MSG(discrepancy(p, longer, rms), InputError, "mode rms", "4 and 5 samples");
}

}  // namespace
}  // namespace ris::execution
