// The per-word model cache of the predictors: a cached model equals a freshly fitted one, is kept between
// queries, and is recomputed when the word's points, the schema or the cloud change; the prior variance.
#include "ris/inference/model_cache.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ris/grounding/semantic_point_cloud.h"
#include "ris/inference/word_model.h"
#include "support/test_util.h"

namespace ris::inference {
namespace {

using features::FeatureSchema;
using grounding::SemanticPointCloud;
using grounding::WordId;

// Exact equality of the cached moments with those computed now from the word's points.
void expect_fresh_moments(const PointStats& cached, const SemanticPointCloud& cloud, WordId w) {
  const PointStats fresh = compute_moments(cloud.normalized_points(w));
  EXPECT_EQ(cached.count, fresh.count) << cloud.word(w);
  EXPECT_EQ(cached.count, cloud.points_of(w).size()) << cloud.word(w);
  ASSERT_EQ(cached.mean.size(), fresh.mean.size()) << cloud.word(w);
  EXPECT_TRUE(cached.mean == fresh.mean) << cloud.word(w) << ": " << cached.mean.transpose() << " vs "
                                         << fresh.mean.transpose();
  EXPECT_TRUE(cached.covariance == fresh.covariance) << cloud.word(w);
}

void expect_fresh_plane(const Hyperplane& cached, const SemanticPointCloud& cloud, WordId w) {
  const Hyperplane fresh = fit_hyperplane(compute_moments(cloud.normalized_points(w)));
  ASSERT_EQ(cached.normal.size(), fresh.normal.size()) << cloud.word(w);
  EXPECT_TRUE(cached.normal == fresh.normal) << cloud.word(w);
  EXPECT_EQ(cached.offset, fresh.offset) << cloud.word(w);
  EXPECT_TRUE(cached.centre == fresh.centre) << cloud.word(w);
  EXPECT_EQ(cached.null_dimension, fresh.null_dimension) << cloud.word(w);
}

// Per normalized dimension, the population variance over every push, floored.
Eigen::VectorXd expected_prior(const SemanticPointCloud& cloud) {
  const Eigen::MatrixXd all = cloud.normalized_pushes();
  Eigen::VectorXd v(all.cols());
  for (Eigen::Index c = 0; c < all.cols(); ++c) {
    const double mean = all.col(c).mean();
    v[c] = std::max((all.col(c).array() - mean).square().sum() / static_cast<double>(all.rows()),
                    WordStatsCache::kVarianceFloor);
  }
  return v;
}

TEST(ModelCache, CachedModelsEqualFreshlyFittedOnes) {
  const SemanticPointCloud cloud = test::random_cloud(3, 6, 80, 4);
  WordStatsCache cache;
  for (WordId w = 0; w < cloud.word_count(); ++w) {
    SCOPED_TRACE(cloud.word(w));
    EXPECT_TRUE(cache.points(cloud, w) == cloud.normalized_points(w));
    expect_fresh_moments(cache.moments(cloud, w), cloud, w);
    expect_fresh_plane(cache.hyperplane(cloud, w), cloud, w);
    // Moments only: no eigen-decomposition.
    EXPECT_EQ(cache.moments(cloud, w).eigenvalues.size(), 0);
    // The plane passes through the word's centre of mass with a unit normal.
    const Hyperplane& h = cache.hyperplane(cloud, w);
    EXPECT_NEAR(h.normal.norm(), 1.0, 1e-12);
    EXPECT_NEAR(h.normal.dot(h.centre), h.offset, 1e-12);
    EXPECT_TRUE(h.centre == cache.moments(cloud, w).mean);
  }
  // In any order of the calls: a plane asked first, then the moments and points.
  WordStatsCache other;
  const WordId w = cloud.word_id("w2");
  expect_fresh_plane(other.hyperplane(cloud, w), cloud, w);
  expect_fresh_moments(other.moments(cloud, w), cloud, w);
  EXPECT_TRUE(other.points(cloud, w) == cloud.normalized_points(w));
}

TEST(ModelCache, AModelIsKeptBetweenQueriesUntilItsWordChanges) {
  SemanticPointCloud cloud = test::random_cloud(5, 4, 40, 3);
  WordStatsCache cache;
  const WordId a = cloud.word_id("w0"), b = cloud.word_id("w1");
  cache.begin_query();
  const PointStats* a_stats = &cache.moments(cloud, a);
  const Hyperplane* b_plane = &cache.hyperplane(cloud, b);
  const PointStats a_before = *a_stats;
  cache.begin_query();
  // What was returned before the query is still there (the cache did not forget it) and still right.
  EXPECT_EQ(&cache.moments(cloud, a), a_stats);
  EXPECT_EQ(&cache.hyperplane(cloud, b), b_plane);
  expect_fresh_moments(*a_stats, cloud, a);
  expect_fresh_plane(*b_plane, cloud, b);
  // A push of "w0" alone: its model follows, "w1"'s is kept.
  cloud.push({"w0"}, Eigen::Vector3d(5.0, 5.0, 5.0));
  cache.begin_query();
  const PointStats& a_after = cache.moments(cloud, a);
  EXPECT_EQ(a_after.count, a_before.count + 1);
  EXPECT_FALSE(a_after.mean == a_before.mean);
  expect_fresh_moments(a_after, cloud, a);
  expect_fresh_plane(cache.hyperplane(cloud, a), cloud, a);
  EXPECT_EQ(cache.points(cloud, a).rows(), static_cast<Eigen::Index>(a_after.count));
  EXPECT_EQ(&cache.hyperplane(cloud, b), b_plane);
  expect_fresh_plane(cache.hyperplane(cloud, b), cloud, b);
  // A push naming both words updates both.
  cloud.push({"w1", "w0"}, Eigen::Vector3d(-5.0, 0.0, 5.0));
  expect_fresh_moments(cache.moments(cloud, a), cloud, a);
  expect_fresh_moments(cache.moments(cloud, b), cloud, b);
  expect_fresh_plane(cache.hyperplane(cloud, b), cloud, b);
}

TEST(ModelCache, ANewSchemaRenormalizesEveryModel) {
  SemanticPointCloud cloud(FeatureSchema::identity(2));
  for (int i = 0; i < 6; ++i) {
    cloud.push({"near"}, Eigen::Vector2d(0.1 * i, 0.2 + 0.01 * i));
    cloud.push({"far"}, Eigen::Vector2d(0.9 - 0.05 * i, 0.7 + 0.02 * (i % 2)));
  }
  WordStatsCache cache;
  const WordId n = cloud.word_id("near");
  const Eigen::VectorXd mean_before = cache.moments(cloud, n).mean;
  const Eigen::VectorXd prior_before = cache.prior_variance(cloud);
  // The same dimension, other ranges: [0, 2] and [0, 10] make every normalized value smaller.
  cloud.set_schema(
      FeatureSchema({features::FeatureDef{"f0", "", 0.0, 2.0, false}, features::FeatureDef{"f1", "", 0.0, 10.0, false}}));
  const PointStats& after = cache.moments(cloud, n);
  EXPECT_NEAR(after.mean[0], mean_before[0] / 2.0, 1e-12);
  EXPECT_NEAR(after.mean[1], mean_before[1] / 10.0, 1e-12);
  expect_fresh_moments(after, cloud, n);
  expect_fresh_plane(cache.hyperplane(cloud, n), cloud, n);
  EXPECT_TRUE(cache.points(cloud, n) == cloud.normalized_points(n));
  const Eigen::VectorXd& prior_after = cache.prior_variance(cloud);
  EXPECT_NEAR(prior_after[0], prior_before[0] / 4.0, 1e-12);
  EXPECT_TRUE(prior_after.isApprox(expected_prior(cloud)));
}

TEST(ModelCache, GrowthAndTheImputationOfOldPointsAreFollowed) {
  // "a" was taught before the Feature Space grew: its third feature is imputed with the mean of the pushes that
  // have it, which a later push of another word changes.
  SemanticPointCloud cloud(FeatureSchema::identity(2));
  cloud.push({"a"}, Eigen::Vector2d(0.1, 0.2));
  cloud.push({"a"}, Eigen::Vector2d(0.3, 0.2));
  WordStatsCache cache;
  const WordId a = cloud.word_id("a");
  ASSERT_EQ(cache.moments(cloud, a).mean.size(), 2);
  cloud.push({"b"}, Eigen::Vector3d(0.5, 0.5, 0.2), {}, {.allow_growth = true});
  const PointStats& grown = cache.moments(cloud, a);
  ASSERT_EQ(grown.mean.size(), 3);
  EXPECT_NEAR(grown.mean[2], 0.2, 1e-12);
  EXPECT_EQ(cache.points(cloud, a).cols(), 3);
  EXPECT_EQ(cache.prior_variance(cloud).size(), 3);
  cloud.push({"b"}, Eigen::Vector3d(0.5, 0.5, 0.8));
  EXPECT_NEAR(cache.moments(cloud, a).mean[2], 0.5, 1e-12);
  expect_fresh_moments(cache.moments(cloud, a), cloud, a);
  expect_fresh_plane(cache.hyperplane(cloud, a), cloud, a);
  EXPECT_TRUE(cache.points(cloud, a) == cloud.normalized_points(a));
}

TEST(ModelCache, TwoCloudsAreNeverConfused) {
  // The same words and revisions in two clouds, with other points: a copy diverging from its original.
  SemanticPointCloud first(FeatureSchema::identity(2));
  first.push({"w"}, Eigen::Vector2d(0.1, 0.1));
  first.push({"w"}, Eigen::Vector2d(0.2, 0.3));
  SemanticPointCloud second = first;
  first.push({"w"}, Eigen::Vector2d(0.0, 0.0));
  second.push({"w"}, Eigen::Vector2d(0.9, 0.9));
  const WordId w = first.word_id("w");
  ASSERT_EQ(first.revision(w), second.revision(w));
  ASSERT_EQ(first.revision(), second.revision());
  WordStatsCache cache;
  expect_fresh_moments(cache.moments(first, w), first, w);
  EXPECT_NEAR(cache.moments(first, w).mean[0], 0.1, 1e-12);
  expect_fresh_moments(cache.moments(second, w), second, w);
  EXPECT_NEAR(cache.moments(second, w).mean[0], 0.4, 1e-12);
  EXPECT_TRUE(cache.points(second, w) == second.normalized_points(w));
  EXPECT_TRUE(cache.prior_variance(second).isApprox(expected_prior(second)));
  // And back.
  expect_fresh_plane(cache.hyperplane(first, w), first, w);
  EXPECT_TRUE(cache.prior_variance(first).isApprox(expected_prior(first)));
  // A cloud of another dimension.
  const SemanticPointCloud wide = test::random_cloud(8, 3, 30, 5);
  const WordId w0 = wide.word_id("w0");
  EXPECT_EQ(cache.moments(wide, w0).mean.size(), 5);
  expect_fresh_moments(cache.moments(wide, w0), wide, w0);
}

TEST(ModelCache, ThePriorIsThePopulationVarianceOfEveryPushFloored) {
  SemanticPointCloud cloud(FeatureSchema::identity(3));
  // Feature 0 takes 0, 0.2, 0.4, 0.6 (variance 0.05); feature 1 is constant (floored); feature 2 is 0 or 1.
  cloud.push({"a"}, Eigen::Vector3d(0.0, 0.5, 0.0));
  cloud.push({"a", "b"}, Eigen::Vector3d(0.2, 0.5, 1.0));
  cloud.push({"b"}, Eigen::Vector3d(0.4, 0.5, 0.0));
  cloud.push({"c"}, Eigen::Vector3d(0.6, 0.5, 1.0));
  WordStatsCache cache;
  const Eigen::VectorXd& prior = cache.prior_variance(cloud);
  ASSERT_EQ(prior.size(), 3);
  EXPECT_NEAR(prior[0], 0.05, 1e-12);  // over pushes, not points: the push of two words counts once
  EXPECT_EQ(prior[1], WordStatsCache::kVarianceFloor);
  EXPECT_NEAR(prior[2], 0.25, 1e-12);
  EXPECT_TRUE(prior.isApprox(expected_prior(cloud)));
  // Recomputed after a push.
  cloud.push({"c"}, Eigen::Vector3d(1.0, 0.5, 1.0));
  const Eigen::VectorXd& again = cache.prior_variance(cloud);
  EXPECT_TRUE(again.isApprox(expected_prior(cloud)));
  EXPECT_GT(again[0], 0.05);
  EXPECT_EQ(again[1], WordStatsCache::kVarianceFloor);
}

TEST(ModelCache, DisabledItRecomputesEveryQueryAndGivesTheSameModels) {
  SemanticPointCloud cloud = test::random_cloud(11, 5, 50, 3);
  WordStatsCache off(false), on(true);
  const WordId w = cloud.word_id("w3");
  for (int query = 0; query < 3; ++query) {
    off.begin_query();
    on.begin_query();
    expect_fresh_moments(off.moments(cloud, w), cloud, w);
    expect_fresh_plane(off.hyperplane(cloud, w), cloud, w);
    EXPECT_TRUE(off.points(cloud, w) == cloud.normalized_points(w));
    // The two give the same models.
    EXPECT_TRUE(off.moments(cloud, w).mean == on.moments(cloud, w).mean);
    EXPECT_TRUE(off.hyperplane(cloud, w).normal == on.hyperplane(cloud, w).normal);
    // The prior follows the cloud in both.
    EXPECT_TRUE(off.prior_variance(cloud).isApprox(expected_prior(cloud)));
    EXPECT_TRUE(on.prior_variance(cloud) == off.prior_variance(cloud));
    cloud.push({"w3"}, Eigen::Vector3d(0.5, 0.5, 0.1 * query));
  }
  EXPECT_TRUE(off.prior_variance(cloud).isApprox(expected_prior(cloud)));
  EXPECT_EQ(off.moments(cloud, w).count, cloud.points_of(w).size());
}

}  // namespace
}  // namespace ris::inference
