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

TEST(PredictorFactory, BadConfigNamesTheField) {
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"enhanced", {{"omega", 1}}}}), InputError, "'omega'");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"enhanced", {{"omega_max", "far"}}}}), InputError,
                        "enhanced.omega_max");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"enhanced", {{"omega_max", -2}}}}), InputError, "omega_max");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"contextual", {{"prior_weight", 0}}}}), InputError, "prior_weight");
  RIS_EXPECT_THROW_MSG(PredictorConfig::from_json({{"contextual", {{"covariance", "banded"}}}}), InputError, "'banded'");
}
