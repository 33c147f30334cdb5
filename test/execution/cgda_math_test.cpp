#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "ris/core/error.h"
#include "ris/execution/action_library.h"
#include "ris/execution/dtw.h"
#include "ris/execution/generalization.h"
#include "support/test_util.h"

namespace ris::execution {
namespace {

// A circle traced `loops` times in `seconds`, sampled at `hz`, with Gaussian noise.
FeatureTrajectory circle(double seconds, double hz, double radius, int loops, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  FeatureTrajectory t;
  const int count = int(seconds * hz) + 1;
  t.values.resize(count, 3);
  for (int k = 0; k < count; ++k) {
    const double s = double(k) / (count - 1), a = 2 * M_PI * loops * s;
    t.times.push_back(10.0 + s * seconds);  // any start time
    t.values.row(k) << radius * std::cos(a) + n(rng), radius * std::sin(a) + n(rng), 0.4 + n(rng);
  }
  return t;
}

TEST(Generalization, OneIntervalPerSecondAndTheInterpolationPassesThroughTheMeans) {
  std::mt19937_64 rng(3);
  std::vector<FeatureTrajectory> reps;
  for (double seconds : {4.6, 5.0, 5.4, 5.2, 4.8}) reps.push_back(circle(seconds, 20, 0.1, 1, 0.002, rng));
  const Generalization g = generalize(reps);
  ASSERT_EQ(g.centres().size(), 5u);  // mean duration 5 s
  EXPECT_NEAR(g.mean_duration_s(), 5.0, 1e-12);
  for (std::size_t i = 0; i < g.centres().size(); ++i)
    EXPECT_LT((g(g.centres()[i]) - g.means().row(Eigen::Index(i)).transpose()).norm(), 1e-9) << "Eq. 6.5 at point " << i;
  // An interval's mean is the mean of the samples in its share of the execution: the circle at that phase,
  // pulled inward by averaging over the interval's arc.
  const double a = 2 * M_PI * g.centres()[1];
  const double shrink = std::sin(M_PI / 5) / (M_PI / 5);
  EXPECT_NEAR(g.means()(1, 0), 0.1 * shrink * std::cos(a), 0.006);
  EXPECT_NEAR(g.means()(1, 1), 0.1 * shrink * std::sin(a), 0.006);
  // Outside the interval centres the thesis' RBF extrapolates; ris holds the end means.
  GeneralizeParams thesis;
  thesis.ends = Ends::rbf;
  const Generalization t = generalize(reps, thesis);
  EXPECT_LT((g(0.0) - g.means().row(0).transpose()).norm(), 1e-12);
  EXPECT_LT((t(g.centres()[2]) - g(g.centres()[2])).norm(), 1e-12) << "the same inside";
  const Eigen::VectorXd slope = -t.weights().colwise().sum().transpose();
  EXPECT_LT((t(0.0) - (t(g.centres()[0]) - g.centres()[0] * slope)).norm(), 1e-9) << "linear beyond the first centre";
  // The JSON round trip keeps the function.
  const Generalization back = Generalization::from_json(t.to_json());
  EXPECT_LT((back(0.02) - t(0.02)).norm(), 1e-12);
  RIS_EXPECT_THROW_MSG(generalize({}), InputError, "no repetitions");
  FeatureTrajectory bad = reps[0];
  bad.times[3] = bad.times[2];
  RIS_EXPECT_THROW_MSG(generalize({bad}), InputError, "time 3");
  FeatureTrajectory two = reps[0];
  two.values.conservativeResize(Eigen::NoChange, 2);
  RIS_EXPECT_THROW_MSG(generalize({reps[0], two}), InputError, "repetition 1 has 2 features");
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

TEST(ActionLibrary, RecognizesByEffectsAndSurvivesSaveAndLoad) {
  std::mt19937_64 rng(8);
  ActionLibrary lib({"x", "y", "z"});
  std::vector<FeatureTrajectory> circles, lines;
  for (int i = 0; i < 5; ++i) {
    circles.push_back(circle(5.0 + 0.2 * i, 20, 0.08, 2, 0.002, rng));
    FeatureTrajectory l = circle(4.0, 20, 0.0, 1, 0.002, rng);
    for (Eigen::Index k = 0; k < l.values.rows(); ++k) l.values(k, 0) += 0.2 * double(k) / double(l.values.rows() - 1);
    lines.push_back(l);
  }
  lib.teach("wax", circles);
  lib.teach("push", lines);
  const auto ranking = lib.recognize(circle(6.0, 15, 0.08, 2, 0.003, rng));
  ASSERT_EQ(ranking.size(), 2u);
  EXPECT_EQ(ranking[0].name, "wax");
  EXPECT_LT(ranking[0].discrepancy, ranking[1].discrepancy);
  const test::TempDir dir;
  lib.save(dir / "actions.json");
  const ActionLibrary back = ActionLibrary::load(dir / "actions.json");
  EXPECT_EQ(back.names(), lib.names());
  EXPECT_EQ(back.recognize(lines[0])[0].name, "push");
  RIS_EXPECT_THROW_MSG(lib.get("lift"), InputError, "'lift'", "wax, push");
  RIS_EXPECT_THROW_MSG(ActionLibrary().recognize(lines[0]), InputError, "empty");
  std::ofstream(dir / "bad.json") << "{not json";
  RIS_EXPECT_THROW_MSG(ActionLibrary::load(dir / "bad.json"), InputError, "bad.json");
  RIS_EXPECT_THROW_MSG(ActionLibrary::load(dir / "missing.json"), InputError, "missing.json");
}

}  // namespace
}  // namespace ris::execution
