#include "ris/inference/predictor_factory.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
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
