// Feature trajectories (thesis 6.1): validation naming the problem, time rescaling, linear interpolation,
// uniform resampling and the JSON form.
#include "ris/execution/feature_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "support/test_util.h"
#include "trajectories.h"

namespace ris::execution {
namespace {

// Three samples of two features at t = 1, 2, 4 s: (0, 10), (1, 30), (3, 30).
FeatureTrajectory three_samples() {
  FeatureTrajectory t;
  t.times = {1.0, 2.0, 4.0};
  t.values.resize(3, 2);
  t.values << 0.0, 10.0, 1.0, 30.0, 3.0, 30.0;
  return t;
}

TEST(FeatureTrajectories, SizesAndDuration) {
  const FeatureTrajectory t = three_samples();
  EXPECT_EQ(t.samples(), 3u);
  EXPECT_EQ(t.features(), 2);
  EXPECT_DOUBLE_EQ(t.duration(), 3.0);
  EXPECT_EQ(FeatureTrajectory().duration(), 0.0);
  EXPECT_EQ(FeatureTrajectory().samples(), 0u);
  EXPECT_NO_THROW(t.validate());
}

TEST(FeatureTrajectories, ValidateNamesTheProblemAndTheTrajectory) {
  FeatureTrajectory t = three_samples();
  t.times.push_back(5.0);
  RIS_EXPECT_THROW_MSG(t.validate("demo 2"), InputError, "demo 2", "4 times for 3 samples");

  FeatureTrajectory one;
  one.times = {0.0};
  one.values = Eigen::MatrixXd::Zero(1, 2);
  RIS_EXPECT_THROW_MSG(one.validate(), InputError, "trajectory", "1 samples", "at least 2");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory().validate("empty"), InputError, "empty: 0 samples");

  FeatureTrajectory no_features;
  no_features.times = {0.0, 1.0};
  no_features.values.resize(2, 0);
  RIS_EXPECT_THROW_MSG(no_features.validate(), InputError, "no features");

  t = three_samples();
  t.times[2] = 2.0;  // equal to the previous time: not strictly increasing
  RIS_EXPECT_THROW_MSG(t.validate(), InputError, "time 2", "(2 s) does not follow 2 s");
  t.times[2] = 1.5;
  RIS_EXPECT_THROW_MSG(t.validate(), InputError, "time 2", "(1.5 s) does not follow 2 s");
  t.times[1] = std::numeric_limits<double>::quiet_NaN();
  RIS_EXPECT_THROW_MSG(t.validate(), InputError, "time 1 is not finite");

  t = three_samples();
  t.values(2, 1) = std::numeric_limits<double>::infinity();
  RIS_EXPECT_THROW_MSG(t.validate("reach"), InputError, "reach", "feature 1 of sample 2 is not finite");
  t.values(0, 0) = std::numeric_limits<double>::quiet_NaN();
  RIS_EXPECT_THROW_MSG(t.validate(), InputError, "feature 0 of sample 0", "not finite");  // the first one
}

TEST(FeatureTrajectories, RescaledTimeRunsFromZeroToOneWithTheSameValues) {
  const FeatureTrajectory t = three_samples();
  const FeatureTrajectory r = t.rescaled();
  ASSERT_EQ(r.times.size(), 3u);
  EXPECT_EQ(r.times[0], 0.0);
  EXPECT_DOUBLE_EQ(r.times[1], 1.0 / 3.0);
  EXPECT_EQ(r.times[2], 1.0);  // exactly
  EXPECT_TRUE(r.values == t.values);
  EXPECT_DOUBLE_EQ(r.duration(), 1.0);
  EXPECT_NO_THROW(r.validate());
  // A start far from 0 and a span that does not divide evenly still end at exactly 1.
  std::mt19937_64 rng(3);
  const FeatureTrajectory c = circle(2.7, 33.0, 0.1, 1, 1e-12, rng);
  const FeatureTrajectory rc = c.rescaled();
  EXPECT_EQ(rc.times.front(), 0.0);
  EXPECT_EQ(rc.times.back(), 1.0);
  for (std::size_t k = 1; k < rc.times.size(); ++k) {
    EXPECT_GT(rc.times[k], rc.times[k - 1]);
    EXPECT_NEAR(rc.times[k], (c.times[k] - c.times.front()) / c.duration(), 1e-12);
  }
  // Rescaling validates first.
  FeatureTrajectory bad = t;
  bad.times[1] = 0.5;
  RIS_EXPECT_THROW_MSG(bad.rescaled(), InputError, "time 1", "does not follow");
}

TEST(FeatureTrajectories, AtInterpolatesLinearlyAndHoldsOutsideTheSamples) {
  const FeatureTrajectory t = three_samples();
  EXPECT_TRUE(t.at(1.0).isApprox(Eigen::Vector2d(0.0, 10.0)));
  EXPECT_TRUE(t.at(1.5).isApprox(Eigen::Vector2d(0.5, 20.0)));
  EXPECT_TRUE(t.at(2.0).isApprox(Eigen::Vector2d(1.0, 30.0)));
  EXPECT_TRUE(t.at(3.0).isApprox(Eigen::Vector2d(2.0, 30.0)));
  EXPECT_TRUE(t.at(3.5).isApprox(Eigen::Vector2d(2.5, 30.0)));
  EXPECT_TRUE(t.at(4.0).isApprox(Eigen::Vector2d(3.0, 30.0)));
  // Held before the first and after the last sample.
  EXPECT_EQ(t.at(-100.0), Eigen::Vector2d(0.0, 10.0));
  EXPECT_EQ(t.at(0.999), Eigen::Vector2d(0.0, 10.0));
  EXPECT_EQ(t.at(4.001), Eigen::Vector2d(3.0, 30.0));
  EXPECT_EQ(t.at(1e9), Eigen::Vector2d(3.0, 30.0));
  EXPECT_EQ(t.at(1.25).size(), 2);
  RIS_EXPECT_THROW_MSG(FeatureTrajectory().at(0.0), InputError, "trajectory: empty");
}

TEST(FeatureTrajectories, ResampledIsUniformOverTheSameSpanAndFollowsTheInterpolation) {
  const FeatureTrajectory t = three_samples();
  const FeatureTrajectory r = t.resampled(7);  // every 0.5 s from 1 to 4 s
  ASSERT_EQ(r.samples(), 7u);
  ASSERT_EQ(r.values.rows(), 7);
  ASSERT_EQ(r.features(), 2);
  for (int k = 0; k < 7; ++k) {
    EXPECT_NEAR(r.times[static_cast<std::size_t>(k)], 1.0 + 0.5 * k, 1e-12) << k;
    EXPECT_TRUE(r.values.row(k).transpose().isApprox(t.at(1.0 + 0.5 * k))) << k;
  }
  EXPECT_TRUE(r.values.row(1).transpose().isApprox(Eigen::Vector2d(0.5, 20.0)));
  EXPECT_TRUE(r.values.row(4).transpose().isApprox(Eigen::Vector2d(2.0, 30.0)));
  EXPECT_EQ(r.times.front(), t.times.front());
  EXPECT_DOUBLE_EQ(r.times.back(), t.times.back());
  EXPECT_NO_THROW(r.validate());
  // Two samples keep the end points.
  const FeatureTrajectory two = t.resampled(2);
  ASSERT_EQ(two.samples(), 2u);
  EXPECT_TRUE(two.values.row(0).transpose().isApprox(Eigen::Vector2d(0.0, 10.0)));
  EXPECT_TRUE(two.values.row(1).transpose().isApprox(Eigen::Vector2d(3.0, 30.0)));
  // A resampled circle stays on the circle (within the chord's sag).
  std::mt19937_64 rng(9);
  const FeatureTrajectory c = circle(4.0, 50.0, 0.2, 1, 1e-12, rng).resampled(64);
  for (Eigen::Index k = 0; k < c.values.rows(); ++k) {
    EXPECT_NEAR(c.values.row(k).head<2>().norm(), 0.2, 1e-3) << k;
  }

  RIS_EXPECT_THROW_MSG(t.resampled(1), InputError, "1 samples asked", "at least 2");
  RIS_EXPECT_THROW_MSG(t.resampled(-4), InputError, "-4 samples asked");
  FeatureTrajectory bad = t;
  bad.values(1, 0) = std::numeric_limits<double>::quiet_NaN();
  RIS_EXPECT_THROW_MSG(bad.resampled(5), InputError, "feature 0 of sample 1 is not finite");
}

TEST(FeatureTrajectories, JsonRoundTripsExactly) {
  std::mt19937_64 rng(4);
  const FeatureTrajectory c = circle(1.0, 20.0, 0.15, 2, 0.01, rng);
  const nlohmann::json j = c.to_json();
  ASSERT_TRUE(j["times"].is_array());
  ASSERT_TRUE(j["values"].is_array());
  EXPECT_EQ(j["times"].size(), c.samples());
  ASSERT_EQ(j["values"].size(), c.samples());
  EXPECT_EQ(j["values"][0].size(), 3u);
  EXPECT_EQ(j["values"][3][1].get<double>(), c.values(3, 1));  // one row per sample
  const FeatureTrajectory back = FeatureTrajectory::from_json(j);
  EXPECT_EQ(back.times, c.times);
  EXPECT_TRUE(back.values == c.values);
  // Through text as well.
  const FeatureTrajectory parsed = FeatureTrajectory::from_json(nlohmann::json::parse(j.dump()));
  EXPECT_TRUE(parsed.values == c.values);
  EXPECT_EQ(parsed.times, c.times);

  EXPECT_EQ(three_samples().to_json(),
            nlohmann::json::parse(R"({"times": [1.0, 2.0, 4.0], "values": [[0.0, 10.0], [1.0, 30.0], [3.0, 30.0]]})"));
}

TEST(FeatureTrajectories, BadJsonIsAnInputErrorNamingTheProblem) {
  using nlohmann::json;
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::object()), InputError, "trajectory: ", "times");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json({{"times", {0.0, 1.0}}}), InputError, "trajectory: ", "values");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::array()), InputError, "trajectory: ");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json({{"times", "soon"}, {"values", json::array()}}), InputError,
                       "trajectory: ");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [0, 1], "values": [1, 2]})")), InputError,
                       "trajectory: ");  // rows that are not arrays
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [0, 1], "values": {"a": [1]}})")),
                       InputError, "'values' must be an array of rows");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [0, 1], "values": [[1, 2], [3]]})")),
                       InputError, "row 1 has 1 features, row 0 has 2");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [0, 1], "values": [[1, "x"], [3, 4]]})")),
                       InputError, "trajectory: ");
  // What parses is validated.
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [0, 1, 2], "values": [[1], [2]]})")),
                       InputError, "3 times for 2 samples");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [1, 0], "values": [[1], [2]]})")),
                       InputError, "time 1 (0 s) does not follow 1 s");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [0], "values": [[1]]})")), InputError,
                       "1 samples");
  RIS_EXPECT_THROW_MSG(FeatureTrajectory::from_json(json::parse(R"({"times": [0, 1], "values": [[], []]})")),
                       InputError, "no features");
}

}  // namespace
}  // namespace ris::execution
