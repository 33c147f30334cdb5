#include "ris/inference/predictor_factory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "ris/core/text.h"
#include "support/test_util.h"

using namespace ris;
using namespace ris::inference;

TEST(PredictorFactory, EveryNameMakesThatPredictor) {
  for (const std::string& name : predictor_names()) EXPECT_EQ(make_predictor(name)->name(), name);
  RIS_EXPECT_THROW_MSG(make_predictor("oracle"), InputError, "unknown predictor 'oracle'");
}

TEST(PredictorFactory, ConfigRoundTripsThroughJson) {
  PredictorConfig c;
  c.enhanced.omega_max = 0.3;
  c.enhanced.theta_min = 0.02;
  c.enhanced.linkage = Linkage::centroid;
  c.contextual.min_support = 4;
  c.contextual.prior_weight = 2.5;
  c.contextual.prior_scale = 0.5;
  c.contextual.covariance = CovarianceModel::shrunk;
  const PredictorConfig d = PredictorConfig::from_json(c.to_json());
  EXPECT_EQ(d.enhanced.omega_max, 0.3);
  EXPECT_EQ(d.enhanced.theta_min, 0.02);
  EXPECT_EQ(d.enhanced.linkage, Linkage::centroid);
  EXPECT_EQ(d.contextual.min_support, 4u);
  EXPECT_EQ(d.contextual.prior_weight, 2.5);
  EXPECT_EQ(d.contextual.prior_scale, 0.5);
  EXPECT_EQ(d.contextual.covariance, CovarianceModel::shrunk);
  EXPECT_EQ(d.to_json(), c.to_json());
}

TEST(PredictorConfig, JsonRoundTripsFromABase) {
  PredictorConfig c;
  c.basic.cache_models = false;
  c.enhanced.linkage = Linkage::centroid;
  c.enhanced.omega_max = 0.4;
  c.contextual.covariance = CovarianceModel::full;
  c.contextual.min_support = 2;
  const PredictorConfig d = PredictorConfig::from_json(c.to_json());
  EXPECT_EQ(d.to_json(), c.to_json());
  EXPECT_FALSE(d.basic.cache_models);
  EXPECT_EQ(d.enhanced.linkage, Linkage::centroid);
  EXPECT_EQ(d.contextual.covariance, CovarianceModel::full);
  // Fields left out keep the base's values; the ones given replace them.
  const PredictorConfig e = PredictorConfig::from_json({{"enhanced", {{"theta_min", 0.05}}}}, c);
  EXPECT_EQ(e.enhanced.theta_min, 0.05);
  EXPECT_EQ(e.enhanced.omega_max, 0.4);
  EXPECT_EQ(e.enhanced.linkage, Linkage::centroid);
  EXPECT_EQ(e.contextual.min_support, 2u);
  EXPECT_FALSE(e.basic.cache_models);
}

TEST(PredictorFactory, BadConfigNamesTheField) {
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"enhanced", {{"omega", 1}}}}), InputError, "'omega'",
                       "predictor.enhanced.omega: expected one of the fields");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"basic", {{"cache_models", 1}}}}), InputError,
                       "predictor.basic.cache_models: expected true or false, got 1");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"extended", nlohmann::json::object()}}), InputError,
                       "predictor.extended", "unknown field 'extended'");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"enhanced", {{"omega_max", "far"}}}}), InputError,
                        "enhanced.omega_max");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"enhanced", {{"omega_max", -2}}}}), InputError, "omega_max");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"contextual", {{"prior_weight", 0}}}}), InputError, "prior_weight");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"contextual", {{"covariance", "banded"}}}}), InputError, "'banded'");
}

namespace {

// What a store's cloud_of() gives: the pushes holding any query word, with the whole cloud's totals.
grounding::SemanticPointCloud part_for(const grounding::SemanticPointCloud& whole, const std::vector<std::string>& words) {
  grounding::SemanticPointCloud part;
  for (const grounding::Push& p : whole.pushes()) {
    if (std::any_of(p.words.begin(), p.words.end(),
                    [&](const std::string& w) { return std::find(words.begin(), words.end(), w) != words.end(); }))
      part.restore(p, {.allow_growth = true});
  }
  part.set_schema(whole.schema());
  part.become_part_of(whole.totals());
  return part;
}

}  // namespace

TEST(PredictorFactory, EveryPredictorGivesOnThePartOfItsWordsWhatItGivesOnTheWholeCloud) {
  // Grown pushes too, so that imputation falls back to cloud means.
  grounding::SemanticPointCloud whole = test::random_cloud(7, 12, 150, 3);
  whole.push({"w0", "late"}, Eigen::Vector4d(0.2, 0.3, 0.4, 0.9), {}, {.allow_growth = true});
  whole.push({"late", "w5"}, Eigen::Vector4d(0.6, 0.1, 0.5, 0.7));
  const std::vector<std::vector<std::string>> queries = {
      {"w1"}, {"w2", "w3"}, {"w4", "w5", "w6"}, {"late"}, {"late", "w0"}, {"w7", "w7", "w8"}};
  for (const std::string& name : predictor_names()) {
    for (const auto& words : queries) {
      SCOPED_TRACE(name + ": " + join_words(words));
      const grounding::SemanticPointCloud part = part_for(whole, words);
      ASSERT_LT(part.pushes().size(), whole.pushes().size());
      const Prediction a = make_predictor(name)->predict(whole, words);
      const Prediction b = make_predictor(name)->predict(part, words);
      EXPECT_EQ(a.point, b.point);
      EXPECT_EQ(a.normalized, b.normalized);
      EXPECT_EQ(a.warnings, b.warnings);
      EXPECT_EQ(a.low_confidence, b.low_confidence);
      ASSERT_EQ(a.words.size(), b.words.size());
      for (std::size_t i = 0; i < a.words.size(); ++i) {
        EXPECT_EQ(a.words[i].points_used, b.words[i].points_used);
        EXPECT_EQ(a.words[i].cluster, b.words[i].cluster);
      }
    }
  }
}
