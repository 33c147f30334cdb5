#include "ris/execution/dtw.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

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
                       "dtw.mode: expected per-dimension or joint, got 'per_dimension'");
  RIS_EXPECT_THROW_MSG(DtwParams::from_json({{"window", 0.0}}), InputError, "window = 0");
}

TEST(Dtw, TheTwoRowRecurrenceEqualsTheFullMatrixReference) {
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

TEST(Dtw, DiscrepancySumsTheFeaturesAndTheJointModeKeepsThemTogether) {
  FeatureTrajectory p, q;
  p.times = q.times = {0, 1, 2, 3};
  p.values.resize(4, 2);
  q.values.resize(4, 2);
  p.values << 0, 0, 1, 0, 1, 1, 1, 1;
  q.values << 0, 0, 0, 1, 1, 1, 1, 1;  // y rises first instead of x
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

}  // namespace
}  // namespace ris::execution
