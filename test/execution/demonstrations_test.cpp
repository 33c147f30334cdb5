#include "ris/execution/demonstrations.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::execution {
namespace {

TEST(DemoParams, JsonRoundTripsAndNamesBadFields) {
  DemoParams p;
  p.mean_duration_s = 5.0;
  p.tempo_spread = 0.1;
  p.path_spread = 0.05;
  p.noise_m = 0.001;
  p.sample_hz = 20.0;
  p.centre = Eigen::Vector2d(0.05, -0.02);
  p.size_m = 0.04;
  p.sensor = Sensor::camera;
  p.color_feature = true;
  p.seed = 5;
  const DemoParams q = DemoParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.mean_duration_s, 5.0);
  EXPECT_EQ(q.centre, p.centre);
  EXPECT_EQ(q.sensor, Sensor::camera);
  EXPECT_TRUE(q.color_feature);
  EXPECT_EQ(q.seed, 5u);
  EXPECT_EQ(p.to_json()["sensor"], "camera");
  RIS_EXPECT_THROW_MSG(DemoParams::from_json(nlohmann::json::parse(R"({"centre": [0.1]})")), InputError,
                       "demonstrations.centre: expected an array of 2 numbers, got [0.1]");
  RIS_EXPECT_THROW_MSG(DemoParams::from_json({{"noise", 0.01}}), InputError, "demonstrations.noise",
                       "unknown field 'noise'");
  RIS_EXPECT_THROW_MSG(DemoParams::from_json({{"sample_hz", 1.0}}), InputError, "sample_hz = 1");
}

}  // namespace
}  // namespace ris::execution
