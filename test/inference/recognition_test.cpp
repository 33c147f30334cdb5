#include "ris/inference/recognition.h"

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "ris/core/error.h"
#include "ris/inference/contextual_gaussian_predictor.h"
#include "support/test_util.h"

using namespace ris;
using namespace ris::inference;
using features::FeatureSchema;

namespace {

Prediction at(const Eigen::VectorXd& z) {
  Prediction p;
  p.normalized = z;
  p.point = z;
  return p;
}

}  // namespace

TEST(Recognition, EuclideanRanksNearestFirstWithPositions) {
  const FeatureSchema s = FeatureSchema::identity(2);
  std::vector<features::SceneObject> scene{{"far", Eigen::Vector2d(0.9, 0.9), Eigen::Vector3d(1, 0, 0)},
                                 {"near", Eigen::Vector2d(0.2, 0.1), Eigen::Vector3d(0, 1, 0)},
                                 {"mid", Eigen::Vector2d(0.5, 0.5), std::nullopt}};
  const Ranking r = recognize(at(Eigen::Vector2d(0.1, 0.1)), s, scene, Metric::euclidean);
  ASSERT_EQ(r.matches.size(), 3u);
  EXPECT_EQ(r.matches[0].index, 1u);
  EXPECT_EQ(r.matches[1].index, 2u);
  EXPECT_EQ(r.matches[2].index, 0u);
  EXPECT_NEAR(r.matches[0].distance, 0.1, 1e-12);
  EXPECT_EQ(r.metric, "euclidean");
}

TEST(Recognition, PredictorMetricDiscountsFreeFeatures) {
  // The prediction pins feature 0 (precision 1e4) and leaves feature 1 free (precision 1).
  Prediction p = at(Eigen::Vector2d(0.5, 0.5));
  Eigen::Matrix2d precision;
  precision << 1e4, 0, 0, 1;
  p.precision = precision;
  const FeatureSchema s = FeatureSchema::identity(2);
  std::vector<features::SceneObject> scene{{"wrong colour, right size", Eigen::Vector2d(0.6, 0.5), std::nullopt},
                                 {"right colour, other size", Eigen::Vector2d(0.5, 0.9), std::nullopt}};
  EXPECT_EQ(recognize(p, s, scene, Metric::euclidean).matches[0].index, 0u);
  const Ranking r = recognize(p, s, scene, Metric::predictor);
  EXPECT_EQ(r.metric, "mahalanobis");
  EXPECT_EQ(r.matches[0].index, 1u);
}

TEST(Recognition, PeriodicHueWrapsAround) {
  const FeatureSchema s({{"hue", "deg", 0, 180, true}});
  std::vector<features::SceneObject> scene{{"cyan", Eigen::VectorXd::Constant(1, 90.0), std::nullopt},
                                 {"red", Eigen::VectorXd::Constant(1, 179.0), std::nullopt}};
  const Ranking r = recognize(at(s.normalize(Eigen::VectorXd::Constant(1, 0.0))), s, scene);
  EXPECT_EQ(r.matches[0].index, 1u);
  EXPECT_LT(r.matches[0].distance, 0.01);
}

TEST(Recognition, EmptySceneIsAnEmptyRanking) {
  EXPECT_TRUE(recognize(at(Eigen::Vector2d(0, 0)), FeatureSchema::identity(2), {}).matches.empty());
}

TEST(Recognition, BadObjectsNameThemselves) {
  const FeatureSchema s = FeatureSchema::identity(2);
  RIS_EXPECT_THROW_MSG(recognize(at(Eigen::Vector2d(0, 0)), s, {{"cup", Eigen::Vector3d(0, 0, 0), std::nullopt}}),
                        InputError, "('cup') has 3 features, expected 2");
  RIS_EXPECT_THROW_MSG(
      recognize(at(Eigen::Vector2d(0, 0)), s, {{"pen", Eigen::Vector2d(std::nan(""), 0), std::nullopt}}), InputError,
      "('pen') has a non-finite feature");
  RIS_EXPECT_THROW_MSG(parse_metric("cosine"), InputError, "'cosine'",
                       "metric: expected euclidean or predictor, got 'cosine'");
  EXPECT_EQ(parse_metric("euclidean"), Metric::euclidean);
  EXPECT_EQ(kMetrics.name(Metric::predictor), "predictor");
}

TEST(Recognition, EndToEndWithTheContextualPredictor) {
  grounding::SemanticPointCloud c(FeatureSchema({{"hue", "deg", 0, 180, true}, {"area", "px", 0, 1000, false}}));
  c.push({"red", "large"}, Eigen::Vector2d(1, 900));
  c.push({"red", "small"}, Eigen::Vector2d(178, 100));
  c.push({"green", "large"}, Eigen::Vector2d(60, 880));
  c.push({"green", "small"}, Eigen::Vector2d(62, 120));
  ContextualGaussianPredictor p;
  const Prediction pred = p.predict(c, {"small", "red"});
  std::vector<features::SceneObject> scene{{"large red", Eigen::Vector2d(2, 910), std::nullopt},
                                 {"small green", Eigen::Vector2d(61, 110), std::nullopt},
                                 {"small red", Eigen::Vector2d(179, 105), std::nullopt}};
  EXPECT_EQ(recognize(pred, c.schema(), scene).matches[0].index, 2u);
}

namespace {

// A token set in the spirit of the Token Test (thesis 7.5): 2 sizes × 5 colours × 2 shapes, features
// area ratio, rectangularity, hue (periodic), saturation, value, with measurement noise. Each token is
// taught once with its three words, except the small black circle.
struct Token {
  std::string size, color, shape;
  Eigen::VectorXd features;
};

std::vector<Token> make_tokens(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const std::map<std::string, Eigen::Vector3d> colors{{"red", {0, 255, 230}},   {"yellow", {30, 255, 240}},
                                                       {"green", {60, 255, 200}}, {"white", {0, 5, 250}},
                                                       {"black", {0, 5, 20}}};
  std::vector<Token> tokens;
  for (const char* size : {"large", "small"}) {
    for (const auto& [color, hsv] : colors) {
      for (const char* shape : {"circle", "square"}) {
        Eigen::VectorXd f(5);
        f << (std::string(size) == "large" ? 1.0 : 0.3) * (1 + 0.05 * g(rng)),
            (std::string(shape) == "circle" ? 0.785 : 0.98) + 0.01 * g(rng), std::fmod(hsv[0] + 3 * g(rng) + 180, 180),
            std::clamp(hsv[1] + 5 * g(rng), 0.0, 255.0), std::clamp(hsv[2] + 5 * g(rng), 0.0, 255.0);
        tokens.push_back({size, color, shape, f});
      }
    }
  }
  return tokens;
}

}  // namespace

TEST(Recognition, ContextualFindsTokensFromOneSampleEachIncludingOneNeverShown) {
  const FeatureSchema schema({{"area_ratio", "", 0, 1.2, false},
                              {"rectangularity", "", 0.5, 1.0, false},
                              {"hue", "deg", 0, 180, true},
                              {"saturation", "", 0, 255, false},
                              {"value", "", 0, 255, false}});
  const std::vector<std::vector<std::string>> queries{
      {"circle"}, {"square"}, {"yellow"}, {"red"}, {"green"}, {"black"}, {"white"},
      {"large", "yellow", "square"}, {"small", "white", "circle"}, {"large", "green", "square"},
      {"small", "black", "circle"}};
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    std::mt19937_64 rng(seed);
    grounding::SemanticPointCloud cloud(schema);
    for (const Token& t : make_tokens(rng)) {
      if (!(t.size == "small" && t.color == "black" && t.shape == "circle")) cloud.push({t.size, t.color, t.shape}, t.features);
    }
    // The scene: a fresh measurement of all 20 tokens.
    const std::vector<Token> tokens = make_tokens(rng);
    std::vector<features::SceneObject> scene;
    for (const Token& t : tokens) scene.push_back({t.size + " " + t.color + " " + t.shape, t.features, std::nullopt});
    ContextualGaussianPredictor p;
    for (const auto& q : queries) {
      const Ranking r = recognize(p.predict(cloud, q), schema, scene);
      const Token& first = tokens[r.matches.front().index];
      for (const std::string& w : q) {
        EXPECT_TRUE(w == first.size || w == first.color || w == first.shape)
            << "seed " << seed << ": '" << w << "' of the query picked " << scene[r.matches.front().index].label;
      }
    }
  }
}
