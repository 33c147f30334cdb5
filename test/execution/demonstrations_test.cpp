#include "ris/execution/demonstrations.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::execution {
namespace {

TEST(DemoParams, JsonRoundTripsAndNamesBadFields) {
  const auto q = test::expect_json_round_trip<DemoParams>(
      {{"mean_duration_s", 5.0}, {"tempo_spread", 0.1}, {"path_spread", 0.05}, {"noise_m", 0.001}, {"sample_hz", 20.0},
       {"centre", {0.05, -0.02}}, {"size_m", 0.04}, {"sensor", "camera"}, {"colour_feature", true}, {"seed", 5}});
  EXPECT_EQ(q.centre, Eigen::Vector2d(0.05, -0.02));
  EXPECT_EQ(q.sensor, Sensor::camera);
  EXPECT_TRUE(q.color_feature);
  RIS_EXPECT_THROW_MSG(DemoParams::from_json(nlohmann::json::parse(R"({"centre": [0.1]})")), InputError,
                       "demonstrations.centre: expected an array of 2 numbers, got [0.1]");
  RIS_EXPECT_THROW_MSG(DemoParams::from_json({{"noise", 0.01}}), InputError, "demonstrations.noise",
                       "unknown field 'noise'");
  RIS_EXPECT_THROW_MSG(DemoParams::from_json({{"sample_hz", 1.0}}), InputError, "sample_hz = 1");
}

}  // namespace
}  // namespace ris::execution
