#include "ris/inference/basic_predictor.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "ris/inference/affine.h"
#include "support/test_util.h"

namespace ris::inference {
namespace {

using features::FeatureSchema;
using grounding::SemanticPointCloud;

// "top": y ≈ 0.8 with x spread; "left": x ≈ 0.2 with y spread (the spatial words in miniature).
SemanticPointCloud top_left_cloud() {
  SemanticPointCloud c(FeatureSchema::identity(2));
  for (int i = 0; i < 5; ++i) {
    c.push({"top"}, Eigen::Vector2d(0.1 + 0.2 * i, 0.8 + 0.01 * (i % 2)));
    c.push({"left"}, Eigen::Vector2d(0.2 + 0.01 * (i % 2), 0.1 + 0.2 * i));
  }
  return c;
}

}  // namespace

TEST(BasicPredictor, IntersectionOfTwoLinesIn2D) {
  const SemanticPointCloud c = top_left_cloud();
  BasicPredictor p;
  const Prediction r = p.predict(c, {"top", "left"});
  // q = n = 2: the intersection point of the two fitted lines.
  EXPECT_NEAR(r.point[0], 0.205, 0.01);
  EXPECT_NEAR(r.point[1], 0.805, 0.01);
  EXPECT_EQ(r.m_dimension, 0);
  ASSERT_EQ(r.words.size(), 2u);
  EXPECT_EQ(r.words[0].model, "plane");
  EXPECT_LT(r.words[0].residual, 1e-9);
  EXPECT_LT(r.words[1].residual, 1e-9);
  EXPECT_FALSE(r.low_confidence);
}

TEST(BasicPredictor, SingleWordGivesCentreOfMass) {
  const SemanticPointCloud c = top_left_cloud();
  BasicPredictor p;
  const Prediction r = p.predict(c, {"top"});
  EXPECT_NEAR(r.point[0], 0.5, 1e-12);
  EXPECT_NEAR(r.point[1], 0.804, 1e-12);
  EXPECT_EQ(r.words[0].model, "centre");
}

TEST(BasicPredictor, SpecialCaseQEqualsNMatchesGeneralProjection) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const SemanticPointCloud c = test::random_cloud(seed, 6, 120, 3);
    BasicPredictor p;
    const Prediction special = p.predict(c, {"w0", "w1", "w2"});
    // The general path: the same planes, intersected, projected and averaged.
    std::vector<Hyperplane> planes;
    Prediction general;
    for (const char* w : {"w0", "w1", "w2"}) {
      planes.push_back(fit_hyperplane(compute_stats(c.normalized_points(c.word_id(w)))));
      general.words.emplace_back();
    }
    intersect_project_average(planes, {true, true, true}, general);
    EXPECT_LT((special.normalized - general.normalized).norm(), 1e-8) << "seed " << seed;
  }
}

TEST(BasicPredictor, SeededCloudsPredictionLiesOnEveryPlaneWithoutNaN) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const int dim = 2 + static_cast<int>(seed % 10);
    const SemanticPointCloud c = test::random_cloud(seed, 12, 200, dim);
    BasicPredictor p;
    const int q = 1 + static_cast<int>(seed % static_cast<std::uint64_t>(std::min(dim, 4)));
    std::vector<std::string> words;
    for (int i = 0; i < q; ++i) words.push_back("w" + std::to_string(i));
    const Prediction r = p.predict(c, words);
    ASSERT_TRUE(r.point.allFinite()) << "seed " << seed;
    if (q == 1) {
      const Eigen::VectorXd com = c.normalized_points(c.word_id("w0")).colwise().mean().transpose();
      EXPECT_LT((r.normalized - com).norm(), 1e-12) << "q = 1 gives the centre of mass, seed " << seed;
    } else {
      for (const WordDiagnostics& w : r.words) EXPECT_LT(w.residual, 1e-9) << w.word << ", seed " << seed;
      EXPECT_EQ(r.m_dimension, dim - q);
    }
  }
}

TEST(BasicPredictor, MoreWordsThanDimensionsIsLeastSquaresAndReported) {
  SemanticPointCloud c = top_left_cloud();
  for (int i = 0; i < 5; ++i) c.push({"diag"}, Eigen::Vector2d(0.1 * i, 0.1 * i + 0.02 * (i % 2)));
  BasicPredictor p;
  const Prediction r = p.predict(c, {"top", "left", "diag"});
  EXPECT_TRUE(r.overdetermined);
  EXPECT_TRUE(r.least_squares);
  EXPECT_TRUE(r.point.allFinite());
  EXPECT_FALSE(r.warnings.empty());
}

TEST(BasicPredictor, DegenerateWordsAreFlaggedAndFinite) {
  SemanticPointCloud c(FeatureSchema::identity(4));
  c.push({"one"}, Eigen::Vector4d(0.1, 0.2, 0.3, 0.4));
  for (int i = 0; i < 3; ++i) c.push({"same"}, Eigen::Vector4d(0.5, 0.5, 0.5, 0.5));
  c.push({"few"}, Eigen::Vector4d(0.0, 0.0, 0.0, 0.0));
  c.push({"few"}, Eigen::Vector4d(1.0, 0.0, 0.0, 0.0));
  BasicPredictor p;
  const Prediction r = p.predict(c, {"one", "same", "few"});
  ASSERT_TRUE(r.point.allFinite());
  for (const WordDiagnostics& w : r.words) EXPECT_TRUE(w.normal_ambiguous) << w.word;
  EXPECT_EQ(r.words[0].null_dimension, 4u);
  EXPECT_EQ(r.words[2].null_dimension, 3u);
  EXPECT_FALSE(r.warnings.empty());
  // Deterministic: the same query again gives the same point.
  EXPECT_TRUE(p.predict(c, {"one", "same", "few"}).point.isApprox(r.point));
}

TEST(BasicPredictor, DuplicateWordsCountOnceAndAreReported) {
  const SemanticPointCloud c = top_left_cloud();
  BasicPredictor p;
  const Prediction once = p.predict(c, {"top", "left"});
  const Prediction twice = p.predict(c, {"top", "left", "top"});
  EXPECT_TRUE(twice.point.isApprox(once.point));
  EXPECT_EQ(twice.duplicates, std::vector<std::string>{"top"});
}

TEST(BasicPredictor, UnknownWordNamesItAndSuggestsNeighbours) {
  const SemanticPointCloud c = top_left_cloud();
  BasicPredictor p;
  RIS_EXPECT_THROW_MSG(p.predict(c, {"top", "lefft"}), UnknownWordError, "unknown word 'lefft'");
  RIS_EXPECT_THROW_MSG(p.predict(c, {"top", "lefft"}), UnknownWordError, "nearest known words: left");
  try {
    p.predict(c, {"tpo"});
    ADD_FAILURE() << "an unknown word must throw";
  } catch (const UnknownWordError& e) {
    EXPECT_EQ(e.word(), "tpo");
  }
}

TEST(BasicPredictor, EmptyCloudAndEmptyQueryAreClearErrors) {
  BasicPredictor p;
  RIS_EXPECT_THROW_MSG(p.predict(SemanticPointCloud(), {"red"}), InputError, "knowledge store is empty");
  RIS_EXPECT_THROW_MSG(p.predict(top_left_cloud(), {}), InputError, "no words");
}

TEST(BasicPredictor, CachedAndUncachedAgreeAndCacheFollowsNewPushes) {
  SemanticPointCloud c = top_left_cloud();
  BasicPredictor cached, fresh({.cache_models = false});
  EXPECT_TRUE(cached.predict(c, {"top", "left"}).point.isApprox(fresh.predict(c, {"top", "left"}).point));
  c.push({"top"}, Eigen::Vector2d(0.5, 0.95));
  EXPECT_TRUE(cached.predict(c, {"top", "left"}).point.isApprox(fresh.predict(c, {"top", "left"}).point));
}

TEST(BasicPredictor, ContradictoryWordsAreLowConfidence) {
  SemanticPointCloud c(FeatureSchema::identity(2));
  for (int i = 0; i < 6; ++i) {
    c.push({"left"}, Eigen::Vector2d(0.15 + 0.02 * (i % 3), 0.1 + 0.15 * i));
    c.push({"right"}, Eigen::Vector2d(0.85 - 0.02 * (i % 3), 0.12 + 0.15 * i));
    c.push({"top"}, Eigen::Vector2d(0.1 + 0.15 * i, 0.85 - 0.02 * (i % 3)));
  }
  BasicPredictor p;
  const Prediction bad = p.predict(c, {"left", "right"});
  EXPECT_TRUE(bad.low_confidence);
  bool named = false;
  for (const std::string& w : bad.warnings) named = named || w.find("'left' and 'right'") != std::string::npos;
  EXPECT_TRUE(named);
  EXPECT_FALSE(p.predict(c, {"top", "left"}).low_confidence);
}

TEST(BasicPredictor, CacheFollowsImputationAfterGrowth) {
  // "a" was taught before the Feature Space grew: its third feature is imputed from the pushes that have it,
  // which later pushes of another word change.
  SemanticPointCloud c(FeatureSchema::identity(2));
  c.push({"a"}, Eigen::Vector2d(0.1, 0.2));
  c.push({"a"}, Eigen::Vector2d(0.3, 0.2));
  c.push({"b"}, Eigen::Vector3d(0.5, 0.5, 0.2), {}, {.allow_growth = true});
  BasicPredictor cached, fresh({.cache_models = false});
  EXPECT_NEAR(cached.predict(c, {"a"}).point[2], 0.2, 1e-12);
  c.push({"b"}, Eigen::Vector3d(0.5, 0.5, 0.8));
  EXPECT_NEAR(fresh.predict(c, {"a"}).point[2], 0.5, 1e-12);
  EXPECT_NEAR(cached.predict(c, {"a"}).point[2], 0.5, 1e-12);
}

TEST(BasicPredictor, CacheNeverConfusesTwoClouds) {
  SemanticPointCloud c(FeatureSchema::identity(2));
  c.push({"w"}, Eigen::Vector2d(0.1, 0.1));
  BasicPredictor p;
  EXPECT_NEAR(p.predict(c, {"w"}).point[0], 0.1, 1e-12);
  // Another cloud at the same address, with the same word ids and revisions.
  SemanticPointCloud other(FeatureSchema::identity(2));
  other.push({"w"}, Eigen::Vector2d(0.9, 0.9));
  c = other;
  EXPECT_NEAR(p.predict(c, {"w"}).point[0], 0.9, 1e-12);
}

TEST(BasicParams, JsonRoundTripsAndNamesBadFields) {
  BasicParams p;
  p.cache_models = false;
  const BasicParams q = BasicParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_FALSE(q.cache_models);
  RIS_EXPECT_THROW_MSG(BasicParams::from_json({{"cache_models", "no"}}), InputError,
                       "basic.cache_models: expected true or false, got 'no'");
  RIS_EXPECT_THROW_MSG(BasicParams::from_json({{"cache", false}}), InputError, "basic.cache", "unknown field 'cache'");
}

}  // namespace ris::inference
