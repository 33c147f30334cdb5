#include "ris/inference/enhanced_predictor.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::inference {
namespace {

// "left" means x ≈ 0.15 with "my" and x ≈ 0.85 with "your"; "top" is y ≈ 0.85; "middle" is a cross.
grounding::SemanticPointCloud possessive_cloud() {
  grounding::SemanticPointCloud c(features::FeatureSchema::identity(2));
  for (int i = 0; i < 8; ++i) {
    const double t = 0.05 + 0.9 * i / 7.0, w = 0.02 * (i % 3);
    c.push({"my", "left"}, Eigen::Vector2d(0.12 + w, t));
    c.push({"your", "left"}, Eigen::Vector2d(0.86 + w, t));
    c.push({"my", "top"}, Eigen::Vector2d(t, 0.84 + w));
    c.push({"your", "top"}, Eigen::Vector2d(t, 0.86 + w));
    c.push({"middle"}, Eigen::Vector2d(0.48 + w, t));
    c.push({"middle"}, Eigen::Vector2d(t, 0.5 + w));
  }
  return c;
}

}  // namespace

TEST(EnhancedPredictor, CoOccurrencePicksTheClusterOfTheContext) {
  const grounding::SemanticPointCloud c = possessive_cloud();
  EnhancedPredictor p({.omega_max = 0.2, .theta_min = 0.0});
  const Prediction mine = p.predict(c, {"my", "left"});
  const Prediction yours = p.predict(c, {"your", "left"});
  ASSERT_EQ(mine.words.size(), 2u);
  EXPECT_EQ(mine.words[1].clusters, 2u);
  EXPECT_NE(mine.words[1].cluster, yours.words[1].cluster);
  EXPECT_NEAR(mine.words[1].centre[0], 0.14, 0.02);
  EXPECT_NEAR(yours.words[1].centre[0], 0.88, 0.02);
}

TEST(EnhancedPredictor, SphereWordOnlyProjectsItsCentre) {
  const grounding::SemanticPointCloud c = possessive_cloud();
  // Θ_min large enough for the cross-shaped "middle" (similar eigenvalues), small enough for "top".
  EnhancedPredictor p({.omega_max = 0.2, .theta_min = 0.03});
  const Prediction r = p.predict(c, {"top", "middle"});
  ASSERT_EQ(r.words.size(), 2u);
  EXPECT_EQ(r.words[0].model, "plane");
  EXPECT_EQ(r.words[1].model, "sphere");
  EXPECT_EQ(r.m_dimension, 1);  // M is the line of "top" alone
  // Both centres are projected on y ≈ 0.85; x stays between them.
  EXPECT_NEAR(r.point[1], 0.85, 0.03);
  EXPECT_NEAR(r.point[0], 0.5, 0.05);
  // With Θ_min = 0 every word is a plane.
  EnhancedPredictor planes({.omega_max = 0.2, .theta_min = 0.0});
  for (const WordDiagnostics& w : planes.predict(c, {"top", "middle"}).words) EXPECT_EQ(w.model, "plane");
}

TEST(EnhancedPredictor, AllSpheresAverageTheCentres) {
  grounding::SemanticPointCloud c(features::FeatureSchema::identity(2));
  c.push({"a"}, Eigen::Vector2d(0.0, 0.0));
  c.push({"a"}, Eigen::Vector2d(0.2, 0.2));
  c.push({"b"}, Eigen::Vector2d(0.8, 0.8));
  c.push({"b"}, Eigen::Vector2d(1.0, 1.0));
  EnhancedPredictor p({.omega_max = 1.0, .theta_min = 10.0});
  const Prediction r = p.predict(c, {"a", "b"});
  EXPECT_EQ(r.m_dimension, 2);
  EXPECT_NEAR(r.point[0], 0.5, 1e-12);
  EXPECT_NEAR(r.point[1], 0.5, 1e-12);
}

TEST(EnhancedPredictor, SingleWordUsesTheLargestCluster) {
  grounding::SemanticPointCloud c(features::FeatureSchema::identity(1));
  for (double v : {0.0, 0.01, 0.02}) c.push({"w"}, Eigen::VectorXd::Constant(1, v));
  c.push({"w"}, Eigen::VectorXd::Constant(1, 0.9));
  EnhancedPredictor p({.omega_max = 0.1});
  EXPECT_NEAR(p.predict(c, {"w"}).point[0], 0.01, 1e-12);
}

TEST(EnhancedPredictor, CentroidLinkageIsSelectable) {
  // A chain of points 0.4 apart: single linkage at ω_max = 0.5 keeps one cluster, centroid merging several.
  grounding::SemanticPointCloud c(features::FeatureSchema::identity(1));
  for (int i = 0; i <= 5; ++i) c.push({"w"}, Eigen::VectorXd::Constant(1, 0.4 * i));
  EnhancedPredictor single({.omega_max = 0.5, .linkage = Linkage::single});
  EnhancedPredictor centroid({.omega_max = 0.5, .linkage = Linkage::centroid});
  EXPECT_EQ(single.predict(c, {"w"}).words[0].clusters, 1u);
  EXPECT_GT(centroid.predict(c, {"w"}).words[0].clusters, 1u);
  EXPECT_TRUE(centroid.predict(possessive_cloud(), {"my", "top", "left"}).point.allFinite());
}

TEST(EnhancedPredictor, RepeatedContextWordsCountOnce) {
  // "red" has a cluster taught with "big" (2 points) and one taught with "long" (3 points). In
  // "big big long red" the context of "red" is {big, long}: 2 against 3, the "long" cluster wins. Counting
  // the repeated "big" twice would give 4 against 3.
  grounding::SemanticPointCloud c(features::FeatureSchema::identity(1));
  c.push({"big", "red"}, Eigen::VectorXd::Constant(1, 0.1));
  c.push({"big", "red"}, Eigen::VectorXd::Constant(1, 0.12));
  for (double v : {0.9, 0.92, 0.94}) c.push({"long", "red"}, Eigen::VectorXd::Constant(1, v));
  EnhancedPredictor p({.omega_max = 0.1});
  EXPECT_NEAR(p.predict(c, {"big", "red"}).words[1].centre[0], 0.11, 1e-9);
  EXPECT_NEAR(p.predict(c, {"big", "big", "long", "red"}).words[2].centre[0], 0.92, 1e-9);
}

TEST(EnhancedParams, JsonRoundTripsAndNamesBadFields) {
  EnhancedParams p;
  p.omega_max = 0.2;
  p.theta_min = 0.01;
  p.linkage = Linkage::centroid;
  p.cache_models = false;
  const EnhancedParams q = EnhancedParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.omega_max, 0.2);
  EXPECT_EQ(q.theta_min, 0.01);
  EXPECT_EQ(q.linkage, Linkage::centroid);
  EXPECT_FALSE(q.cache_models);
  EXPECT_EQ(p.to_json()["linkage"], "centroid");
  RIS_EXPECT_THROW_MSG(EnhancedParams::from_json({{"omega_max", "far"}}), InputError,
                       "enhanced.omega_max: expected a number, got 'far'");
  RIS_EXPECT_THROW_MSG(EnhancedParams::from_json({{"omega", 1}}), InputError, "enhanced.omega",
                       "unknown field 'omega'");
  RIS_EXPECT_THROW_MSG(EnhancedParams::from_json({{"linkage", "complete"}}), InputError,
                       "enhanced.linkage: expected single or centroid, got 'complete'");
  RIS_EXPECT_THROW_MSG(EnhancedParams::from_json({{"theta_min", -1.0}}), InputError, "theta_min");
}

}  // namespace ris::inference
