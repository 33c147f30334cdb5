// What every predictor shares (prediction.h, detail/predictor_support.h): the query resolved against the
// dictionary, each word's context, the finish of a prediction (raw point, undefined angles, duplicates, the
// contradiction check) and the prediction's JSON.
#include "ris/inference/prediction.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "ris/inference/detail/predictor_support.h"
#include "ris/inference/model_cache.h"
#include "ris/inference/predictor_factory.h"
#include "support/test_util.h"

namespace ris::inference {
namespace {

using features::FeatureDef;
using features::FeatureSchema;
using grounding::SemanticPointCloud;
using grounding::WordId;

// A position x in metres over [0, 2] and a periodic hue in degrees: normalized (x / 2, cos θ / 2π, sin θ / 2π).
FeatureSchema position_and_hue() {
  return FeatureSchema({FeatureDef{"x", "m", 0.0, 2.0, false}, FeatureDef{"hue", "deg", 0.0, 360.0, true}});
}

SemanticPointCloud words_abc() {
  SemanticPointCloud c(FeatureSchema::identity(2));
  c.push({"a", "b"}, Eigen::Vector2d(0.1, 0.2));
  c.push({"c"}, Eigen::Vector2d(0.3, 0.4));
  return c;
}

// "left" and "right" at opposite sides, never taught together; "top" taught with neither but overlapping both.
SemanticPointCloud left_right_top() {
  SemanticPointCloud c(FeatureSchema::identity(2));
  for (int i = 0; i < 6; ++i) {
    c.push({"left"}, Eigen::Vector2d(0.15 + 0.02 * (i % 3), 0.1 + 0.15 * i));
    c.push({"right"}, Eigen::Vector2d(0.85 - 0.02 * (i % 3), 0.12 + 0.15 * i));
    c.push({"top"}, Eigen::Vector2d(0.1 + 0.15 * i, 0.85 - 0.02 * (i % 3)));
  }
  return c;
}

bool has_warning(const Prediction& p, const std::string& part) {
  for (const std::string& w : p.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

TEST(ResolveQuery, DistinctWordsInOrderEveryOccurrenceAndTheDuplicates) {
  const SemanticPointCloud c = words_abc();
  const WordId a = c.word_id("a"), b = c.word_id("b"), cc = c.word_id("c");
  const Query q = resolve_query(c, {"c", "A", "b", "a", "c", "a"});
  EXPECT_EQ(q.words, (std::vector<WordId>{cc, a, b}));
  EXPECT_EQ(q.occurrences, (std::vector<WordId>{cc, a, b, a, cc, a}));
  // Each repeated word once, in the order it was first repeated, in its dictionary spelling.
  EXPECT_EQ(q.duplicates, (std::vector<std::string>{"a", "c"}));
  const Query single = resolve_query(c, {"b"});
  EXPECT_EQ(single.words, std::vector<WordId>{b});
  EXPECT_TRUE(single.duplicates.empty());
}

TEST(ResolveQuery, AnEmptyQueryAnEmptyCloudAndAnUnknownWordAreNamed) {
  RIS_EXPECT_THROW_MSG(resolve_query(words_abc(), {}), InputError, "the query has no words");
  RIS_EXPECT_THROW_MSG(resolve_query(SemanticPointCloud(), {"a"}), InputError, "knowledge store is empty");
  RIS_EXPECT_THROW_MSG(resolve_query(words_abc(), {"a", "bb"}), UnknownWordError, "unknown word 'bb'");
  try {
    resolve_query(words_abc(), {"a", "d"});
    ADD_FAILURE() << "an unknown word must throw";
  } catch (const UnknownWordError& e) {
    EXPECT_EQ(e.word(), "d");
  }
}

TEST(QueryContext, TheQueryLessOneOccurrenceOfTheWord) {
  const SemanticPointCloud c = words_abc();
  const WordId a = c.word_id("a"), b = c.word_id("b"), cc = c.word_id("c");
  const Query q = resolve_query(c, {"a", "b", "a", "c"});
  EXPECT_EQ(q.context_of(a), (std::vector<WordId>{b, a, cc}));  // the first "a" is the word itself
  EXPECT_EQ(q.context_of(b), (std::vector<WordId>{a, a, cc}));
  EXPECT_EQ(q.context_of(cc), (std::vector<WordId>{a, b, a}));
  using Counts = std::vector<std::pair<WordId, std::size_t>>;
  EXPECT_EQ(q.context_counts(a), (Counts{{b, 1}, {a, 1}, {cc, 1}}));
  EXPECT_EQ(q.context_counts(b), (Counts{{a, 2}, {cc, 1}}));
  EXPECT_EQ(q.context_counts(cc), (Counts{{a, 2}, {b, 1}}));
  // A single word has no context.
  const Query one = resolve_query(c, {"b"});
  EXPECT_TRUE(one.context_of(b).empty());
  EXPECT_TRUE(one.context_counts(b).empty());
}

TEST(FinishPrediction, TheRawPointUndefinedAnglesAndDuplicates) {
  SemanticPointCloud c(position_and_hue());
  c.push({"red"}, Eigen::Vector2d(0.5, 90.0));
  c.push({"red"}, Eigen::Vector2d(1.5, 270.0));
  WordStatsCache cache;
  const Query q = resolve_query(c, {"red", "red"});

  // A defined angle: θ = π / 2 is a hue of 90°; x = 0.25 · 2 m.
  Prediction p;
  p.normalized = Eigen::Vector3d(0.25, 0.0, 1.0 / (2.0 * std::numbers::pi));
  p.undefined_angles = {7};  // stale: replaced
  finish_prediction(c, q, cache, p);
  ASSERT_EQ(p.point.size(), 2);
  EXPECT_NEAR(p.point[0], 0.5, 1e-12);
  EXPECT_NEAR(p.point[1], 90.0, 1e-9);
  EXPECT_TRUE(p.undefined_angles.empty());
  EXPECT_EQ(p.duplicates, std::vector<std::string>{"red"});
  EXPECT_FALSE(p.low_confidence);
  EXPECT_TRUE(p.warnings.empty());

  // The mean of opposite hues has no angle: it is reported, named, and the hue set to its low end.
  Prediction opposite;
  opposite.normalized = Eigen::Vector3d(0.5, 0.0, 0.0);
  finish_prediction(c, resolve_query(c, {"red"}), cache, opposite);
  EXPECT_NEAR(opposite.point[0], 1.0, 1e-12);
  EXPECT_EQ(opposite.point[1], 0.0);
  EXPECT_EQ(opposite.undefined_angles, std::vector<std::size_t>{1});
  EXPECT_TRUE(has_warning(opposite, "'hue' has no defined angle")) << testing::PrintToString(opposite.warnings);
  EXPECT_TRUE(opposite.duplicates.empty());
  EXPECT_FALSE(opposite.low_confidence) << "an undefined angle is a warning, not a contradiction";
}

TEST(FinishPrediction, WordsNeverTaughtTogetherWhoseDataDoNotOverlapAreLowConfidence) {
  SemanticPointCloud c = left_right_top();
  WordStatsCache cache;
  Prediction bad;
  bad.normalized = Eigen::Vector2d(0.5, 0.5);
  finish_prediction(c, resolve_query(c, {"left", "right"}), cache, bad);
  EXPECT_TRUE(bad.low_confidence);
  EXPECT_TRUE(has_warning(bad, "'left' and 'right' were never taught together"))
      << testing::PrintToString(bad.warnings);
  EXPECT_TRUE(has_warning(bad, "Mahalanobis distance"));
  // Overlapping words are fine though never taught together.
  Prediction fine;
  fine.normalized = Eigen::Vector2d(0.2, 0.8);
  finish_prediction(c, resolve_query(c, {"top", "left"}), cache, fine);
  EXPECT_FALSE(fine.low_confidence);
  EXPECT_TRUE(fine.warnings.empty()) << testing::PrintToString(fine.warnings);
  // Three words: only the contradictory pair is named.
  Prediction three;
  three.normalized = Eigen::Vector2d(0.5, 0.8);
  finish_prediction(c, resolve_query(c, {"top", "left", "right"}), cache, three);
  EXPECT_TRUE(three.low_confidence);
  EXPECT_EQ(three.warnings.size(), 1u) << testing::PrintToString(three.warnings);
  EXPECT_TRUE(has_warning(three, "'left' and 'right'"));
  // Once taught together, they are not contradictory any more.
  c.push({"left", "right"}, Eigen::Vector2d(0.5, 0.5));
  Prediction together;
  together.normalized = Eigen::Vector2d(0.5, 0.5);
  finish_prediction(c, resolve_query(c, {"left", "right"}), cache, together);
  EXPECT_FALSE(together.low_confidence);
  EXPECT_TRUE(together.warnings.empty()) << testing::PrintToString(together.warnings);
}

TEST(FinishPrediction, APredictorsOwnModelsDecideTheContradiction) {
  const SemanticPointCloud c = left_right_top();
  WordStatsCache cache;
  const Query q = resolve_query(c, {"left", "right"});
  // Wide Gaussians overlap although the clouds do not...
  const Eigen::VectorXd left_mean = Eigen::Vector2d(0.15, 0.5), right_mean = Eigen::Vector2d(0.85, 0.5);
  const Eigen::MatrixXd wide = Eigen::MatrixXd::Identity(2, 2) * 10.0, narrow = Eigen::MatrixXd::Identity(2, 2) * 1e-4;
  const std::vector<WordGaussian> overlapping = {{&left_mean, &wide}, {&right_mean, &wide}};
  Prediction p;
  p.normalized = Eigen::Vector2d(0.5, 0.5);
  finish_prediction(c, q, cache, p, &overlapping);
  EXPECT_FALSE(p.low_confidence);
  EXPECT_TRUE(p.warnings.empty()) << testing::PrintToString(p.warnings);
  // ... and narrow ones far apart do not: the Mahalanobis distance is 0.7 / sqrt(2e-4) = 49.50.
  const std::vector<WordGaussian> apart = {{&left_mean, &narrow}, {&right_mean, &narrow}};
  Prediction far_apart;
  far_apart.normalized = Eigen::Vector2d(0.5, 0.5);
  finish_prediction(c, q, cache, far_apart, &apart);
  EXPECT_TRUE(far_apart.low_confidence);
  EXPECT_TRUE(has_warning(far_apart, "'left' and 'right'"));
  EXPECT_TRUE(has_warning(far_apart, "49.50")) << testing::PrintToString(far_apart.warnings);
  // Even the same model twice is no contradiction when the means coincide.
  const std::vector<WordGaussian> same = {{&left_mean, &narrow}, {&left_mean, &narrow}};
  Prediction r;
  r.normalized = Eigen::Vector2d(0.5, 0.5);
  finish_prediction(c, q, cache, r, &same);
  EXPECT_FALSE(r.low_confidence);
}

TEST(PredictionJson, EveryFieldByNameWithTheFeaturesNamedByTheSchema) {
  Prediction p;
  p.algorithm = "enhanced";
  p.point = Eigen::Vector2d(0.5, 90.0);
  p.normalized = Eigen::Vector3d(0.25, 0.0, 0.125);
  p.precision = Eigen::MatrixXd(Eigen::MatrixXd::Identity(3, 3));
  p.m_dimension = 1;
  p.least_squares = true;
  p.overdetermined = false;
  p.low_confidence = true;
  p.warnings = {"'left' and 'right' were never taught together"};
  p.duplicates = {"red"};
  p.undefined_angles = {1};
  WordDiagnostics w;
  w.word = "red";
  w.model = "plane";
  w.points_used = 4;
  w.points_total = 6;
  w.cluster = 2;
  w.clusters = 3;
  w.normal_ambiguous = true;
  w.null_dimension = 2;
  w.residual = 1.5e-10;
  w.centre = Eigen::Vector2d(0.4, 80.0);
  p.words = {w};

  const nlohmann::json j = p.to_json(position_and_hue());
  EXPECT_EQ(j.at("algorithm"), "enhanced");
  EXPECT_EQ(j.at("point"), nlohmann::json({0.5, 90.0}));
  EXPECT_EQ(j.at("features"), (nlohmann::json{{"x", 0.5}, {"hue", 90.0}}));
  EXPECT_EQ(j.at("normalized"), nlohmann::json({0.25, 0.0, 0.125}));
  EXPECT_EQ(j.at("m_dimension"), 1);
  EXPECT_EQ(j.at("least_squares"), true);
  EXPECT_EQ(j.at("overdetermined"), false);
  EXPECT_EQ(j.at("low_confidence"), true);
  EXPECT_EQ(j.at("warnings"), nlohmann::json({"'left' and 'right' were never taught together"}));
  EXPECT_EQ(j.at("duplicates"), nlohmann::json({"red"}));
  EXPECT_EQ(j.at("undefined_angles"), nlohmann::json({1}));
  ASSERT_EQ(j.at("words").size(), 1u);
  const nlohmann::json& jw = j.at("words")[0];
  EXPECT_EQ(jw.at("word"), "red");
  EXPECT_EQ(jw.at("model"), "plane");
  EXPECT_EQ(jw.at("points_used"), 4);
  EXPECT_EQ(jw.at("points_total"), 6);
  EXPECT_EQ(jw.at("cluster"), 2);
  EXPECT_EQ(jw.at("clusters"), 3);
  EXPECT_EQ(jw.at("normal_ambiguous"), true);
  EXPECT_EQ(jw.at("null_dimension"), 2);
  EXPECT_EQ(jw.at("residual").get<double>(), 1.5e-10);
  EXPECT_EQ(jw.at("centre"), nlohmann::json({0.4, 80.0}));
  // The JSON survives its text.
  EXPECT_EQ(nlohmann::json::parse(j.dump()), j);
}

TEST(PredictionJson, FeaturesAreNamedOnlyAsFarAsBothThePointAndTheSchemaGo) {
  Prediction p;
  p.algorithm = "basic";
  p.point = Eigen::Vector3d(1.0, 2.0, 3.0);
  p.normalized = p.point;
  // A shorter schema names the first features only; the point is still given whole.
  const nlohmann::json shorter = p.to_json(FeatureSchema::identity(2));
  EXPECT_EQ(shorter.at("features"), (nlohmann::json{{"f0", 1.0}, {"f1", 2.0}}));
  EXPECT_EQ(shorter.at("point").size(), 3u);
  // A longer schema names as many as the point has.
  const nlohmann::json longer = p.to_json(FeatureSchema::identity(5));
  EXPECT_EQ(longer.at("features"), (nlohmann::json{{"f0", 1.0}, {"f1", 2.0}, {"f2", 3.0}}));
  // An empty prediction: empty lists and no features, the predictors' "no M" dimension.
  const nlohmann::json empty = Prediction().to_json(FeatureSchema::identity(2));
  EXPECT_TRUE(empty.at("features").is_object());
  EXPECT_TRUE(empty.at("features").empty());
  EXPECT_TRUE(empty.at("point").empty());
  EXPECT_TRUE(empty.at("words").is_array());
  EXPECT_TRUE(empty.at("words").empty());
  EXPECT_EQ(empty.at("m_dimension"), -1);
  EXPECT_EQ(empty.at("algorithm"), "");
}

TEST(FinishPrediction, APredictionOutsideTheSchemasRangeIsFlaggedByEveryPredictor) {
  // Two lines in a 0..100 px square that meet at (100, 110): the basic predictor's intersection lies outside.
  SemanticPointCloud cloud(FeatureSchema({{"x", "px", 0, 100, false}, {"y", "px", 0, 100, false}}));
  for (double x : {10.0, 20.0, 30.0}) {
    cloud.push({"lower"}, Eigen::Vector2d(x, x + 10));
    cloud.push({"upper"}, Eigen::Vector2d(x, 0.9 * x + 20));
  }
  const Prediction out = make_predictor("basic")->predict(cloud, {"lower", "upper"});
  EXPECT_NEAR(out.point[1], 110.0, 1e-6);
  EXPECT_EQ(out.out_of_range, std::vector<std::size_t>{1});
  ASSERT_FALSE(out.warnings.empty());
  EXPECT_NE(out.warnings.back().find("the predicted 'y' is 110 px, outside its range 0..100"), std::string::npos)
      << out.warnings.back();
  EXPECT_EQ(out.to_json(cloud.schema())["out_of_range"], nlohmann::json::array({1}));
  for (const std::string& name : predictor_names()) {
    SCOPED_TRACE(name);
    const Prediction in = make_predictor(name)->predict(cloud, {"lower"});
    EXPECT_TRUE(in.out_of_range.empty());
    // Whatever the predictor, the flag follows the point.
    Prediction p = make_predictor(name)->predict(cloud, {"lower", "upper"});
    const bool outside = p.point[0] > 100 + 1e-4 || p.point[0] < -1e-4 || p.point[1] > 100 + 1e-4 || p.point[1] < -1e-4;
    EXPECT_EQ(!p.out_of_range.empty(), outside) << p.point.transpose();
  }
}

}  // namespace
}  // namespace ris::inference
