#include "ris/inference/contextual_gaussian_predictor.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "ris/core/error.h"
#include "support/test_util.h"

using namespace ris;
using namespace ris::inference;
using features::FeatureSchema;
using grounding::SemanticPointCloud;

TEST(ContextualPredictor, ProductOfTwoGaussiansIsPrecisionWeighted) {
  // "top": y tight at 0.8, x spread; "left": x tight at 0.2, y spread. Never taught together.
  SemanticPointCloud c(FeatureSchema::identity(2));
  for (int i = 0; i < 20; ++i) {
    const double t = i / 19.0, w = 0.01 * ((i % 3) - 1);
    c.push({"top"}, Eigen::Vector2d(t, 0.8 + w));
    c.push({"left"}, Eigen::Vector2d(0.2 + w, t));
  }
  ContextualGaussianPredictor p;
  const Prediction r = p.predict(c, {"top", "left"});
  EXPECT_NEAR(r.point[0], 0.2, 0.02);
  EXPECT_NEAR(r.point[1], 0.8, 0.02);
  ASSERT_TRUE(r.precision.has_value());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(*r.precision);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  EXPECT_EQ(r.words[0].model, "gaussian");
}

TEST(ContextualPredictor, ContextSelectsThePointsTaughtWithTheOtherWords) {
  SemanticPointCloud c(FeatureSchema::identity(2));
  for (int i = 0; i < 10; ++i) {
    const double t = 0.05 + 0.09 * i;
    c.push({"my", "left"}, Eigen::Vector2d(0.15, t));
    c.push({"your", "left"}, Eigen::Vector2d(0.85, t));
  }
  ContextualGaussianPredictor p;
  EXPECT_NEAR(p.predict(c, {"my", "left"}).point[0], 0.15, 1e-6);
  EXPECT_NEAR(p.predict(c, {"your", "left"}).point[0], 0.85, 1e-6);
  // Without context every "left" point counts.
  EXPECT_NEAR(p.predict(c, {"left"}).point[0], 0.5, 1e-6);
  EXPECT_EQ(p.predict(c, {"my", "left"}).words[1].points_used, 10u);
  EXPECT_EQ(p.predict(c, {"my", "left"}).words[1].cluster, 1u);  // context level 1
}

TEST(ContextualPredictor, ContradictionIsJudgedInContext) {
  // Over all its points "left" overlaps "right" (the robot's left is the demonstrator's right), but "my left"
  // and "my right" do not: the contextual predictor flags "my left right", and not "my left".
  SemanticPointCloud c(FeatureSchema::identity(2));
  for (int i = 0; i < 10; ++i) {
    const double t = 0.05 + 0.09 * i, w = 0.01 * (i % 3);
    c.push({"my", "left"}, Eigen::Vector2d(0.15 + w, t));
    c.push({"your", "left"}, Eigen::Vector2d(0.85 - w, t));
    c.push({"my", "right"}, Eigen::Vector2d(0.85 - w, t));
    c.push({"your", "right"}, Eigen::Vector2d(0.15 + w, t));
  }
  ContextualGaussianPredictor p;
  const Prediction bad = p.predict(c, {"my", "left", "right"});
  EXPECT_TRUE(bad.low_confidence);
  ASSERT_FALSE(bad.warnings.empty());
  EXPECT_NE(bad.warnings.front().find("'left' and 'right'"), std::string::npos);
  EXPECT_FALSE(p.predict(c, {"my", "left"}).low_confidence);
  EXPECT_FALSE(p.predict(c, {"your", "right"}).low_confidence);
}

TEST(ContextualPredictor, DuplicateWordIsItsOwnContext) {
  // "middle middle" means the centre cell: those points of "middle" taught with "middle" again.
  SemanticPointCloud c(FeatureSchema::identity(2));
  for (int i = 0; i < 6; ++i) {
    c.push({"top", "middle"}, Eigen::Vector2d(0.5, 0.85));
    c.push({"middle", "left"}, Eigen::Vector2d(0.15, 0.5));
    c.push({"middle", "middle"}, Eigen::Vector2d(0.52, 0.48));
  }
  ContextualGaussianPredictor p;
  const Prediction r = p.predict(c, {"middle", "middle"});
  EXPECT_NEAR(r.point[0], 0.52, 1e-6);
  EXPECT_NEAR(r.point[1], 0.48, 1e-6);
  EXPECT_EQ(r.duplicates, std::vector<std::string>{"middle"});
}

TEST(ContextualPredictor, DegenerateWordsStayFiniteAndPositiveDefinite) {
  SemanticPointCloud c(FeatureSchema::identity(5));
  Eigen::VectorXd f(5);
  f << 0.1, 0.2, 0.3, 0.4, 0.5;
  c.push({"one"}, f);
  for (int i = 0; i < 4; ++i) c.push({"same"}, Eigen::VectorXd::Constant(5, 0.7));
  c.push({"two"}, Eigen::VectorXd::Zero(5));
  c.push({"two"}, Eigen::VectorXd::Ones(5));
  ContextualGaussianPredictor p;
  for (const auto& q : std::vector<std::vector<std::string>>{{"one"}, {"same"}, {"one", "same", "two"}, {"two", "two"}}) {
    const Prediction r = p.predict(c, q);
    ASSERT_TRUE(r.point.allFinite());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(*r.precision);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  }
  // A single sample's word predicts that sample.
  EXPECT_TRUE(p.predict(c, {"one"}).point.isApprox(f, 1e-9));
}

TEST(ContextualPredictor, CachedAndUncachedAgree) {
  SemanticPointCloud c = test::random_cloud(4, 15, 300, 6);
  ContextualGaussianPredictor cached, fresh({.cache_models = false});
  for (int rep = 0; rep < 2; ++rep) {
    EXPECT_TRUE(cached.predict(c, {"w1", "w2", "w3"}).point.isApprox(fresh.predict(c, {"w1", "w2", "w3"}).point, 1e-12));
  }
  c.push({"w1"}, Eigen::VectorXd::Constant(6, 0.9));
  EXPECT_TRUE(cached.predict(c, {"w1", "w2", "w3"}).point.isApprox(fresh.predict(c, {"w1", "w2", "w3"}).point, 1e-12));
}

TEST(ContextualPredictor, TwoSamplesDoNotInventACorrelation) {
  // "a" was seen twice, at (0.1, 0.1) and (0.9, 0.9): two samples always look perfectly correlated. "b" pins
  // x at 0.8 and leaves y free. The diagonal model keeps "a"'s y at its mean; the full one slides along the
  // accidental correlation.
  SemanticPointCloud c(FeatureSchema::identity(2));
  c.push({"a"}, Eigen::Vector2d(0.1, 0.1));
  c.push({"a"}, Eigen::Vector2d(0.9, 0.9));
  for (int i = 0; i < 20; ++i) c.push({"b"}, Eigen::Vector2d(0.8 + 0.005 * (i % 3), i / 19.0));
  ContextualGaussianPredictor diagonal;
  ContextualGaussianPredictor full({.covariance = CovarianceModel::full});
  const Prediction d = diagonal.predict(c, {"a", "b"});
  const Prediction f = full.predict(c, {"a", "b"});
  EXPECT_NEAR(d.point[0], 0.8, 0.02);
  EXPECT_NEAR(d.point[1], 0.5, 0.05);
  EXPECT_GT(f.point[1], 0.7);
}

TEST(ContextualPredictor, BadParametersNameTheValue) {
  RIS_EXPECT_THROW_MSG(ContextualGaussianPredictor({.min_support = 0}), InputError, "min_support");
  RIS_EXPECT_THROW_MSG(ContextualGaussianPredictor({.prior_weight = 0.0}), InputError, "prior_weight");
  RIS_EXPECT_THROW_MSG(ContextualGaussianPredictor({.prior_scale = -1.0}), InputError, "prior_scale");
  RIS_EXPECT_THROW_MSG(parse_covariance_model("banded"), InputError, "'banded'");
}

TEST(ContextualPredictor, PeriodicHueAveragesAcrossZero) {
  // "red" taught at hue 2 and 178 (period 180): the prediction is red (near 0/180), not cyan (90).
  SemanticPointCloud c(FeatureSchema({{"hue", "deg", 0, 180, true}}));
  c.push({"red"}, Eigen::VectorXd::Constant(1, 2.0));
  c.push({"red"}, Eigen::VectorXd::Constant(1, 178.0));
  ContextualGaussianPredictor p;
  const double hue = p.predict(c, {"red"}).point[0];
  EXPECT_TRUE(hue < 1.0 || hue > 179.0) << hue;
}

TEST(ContextualParams, JsonRoundTripsAndNamesBadFields) {
  ContextualParams p;
  p.min_support = 3;
  p.prior_weight = 2.0;
  p.prior_scale = 0.25;
  p.covariance = CovarianceModel::full;
  p.cache_models = false;
  const ContextualParams q = ContextualParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.min_support, 3u);
  EXPECT_EQ(q.prior_weight, 2.0);
  EXPECT_EQ(q.prior_scale, 0.25);
  EXPECT_EQ(q.covariance, CovarianceModel::full);
  EXPECT_FALSE(q.cache_models);
  EXPECT_EQ(p.to_json()["covariance"], "full");
  RIS_EXPECT_THROW_MSG(ContextualParams::from_json({{"min_support", 1.5}}), InputError,
                       "contextual.min_support: expected an integer in [0, ", "got 1.5");
  RIS_EXPECT_THROW_MSG(ContextualParams::from_json({{"prior", 1.0}}), InputError, "contextual.prior",
                       "unknown field 'prior'");
  RIS_EXPECT_THROW_MSG(ContextualParams::from_json({{"covariance", "banded"}}), InputError,
                       "contextual.covariance: expected diagonal, shrunk or full, got 'banded'");
  RIS_EXPECT_THROW_MSG(ContextualParams::from_json({{"min_support", 0}}), InputError, "min_support must be at least 1");
}
