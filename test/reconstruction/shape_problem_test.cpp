#include "ris/reconstruction/shape_problem.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::reconstruction {
namespace {

TEST(ShapeTarget, JsonRoundTripsAndNamesBadFields) {
  ShapeTarget t;
  t.names = {"area", "h_mean", "aspect_ratio"};
  t.values = Eigen::Vector3d(1500.0, 60.0, 2.0);
  t.weights = Eigen::Vector3d(1.0, 0.5, 2.0);
  const ShapeTarget u = ShapeTarget::from_json(t.to_json());
  EXPECT_EQ(u.to_json(), t.to_json());
  EXPECT_EQ(u.names, t.names);
  EXPECT_EQ(u.values, t.values);
  EXPECT_EQ(u.weights, t.weights);
  EXPECT_EQ(t.to_json()["names"][1], "h_mean");

  RIS_EXPECT_THROW_MSG(
      ShapeTarget::from_json(nlohmann::json::parse(R"({"names": ["area"], "values": ["big"]})")), InputError,
      "target.values[0]: expected a number, got 'big'");
  RIS_EXPECT_THROW_MSG(
      ShapeTarget::from_json(nlohmann::json::parse(R"({"names": ["area"], "values": [1], "weight": [1]})")), InputError,
      "target.weight", "unknown field 'weight'");
  // What is read is validated.
  RIS_EXPECT_THROW_MSG(ShapeTarget::from_json(nlohmann::json::parse(R"({"names": ["hue"], "values": [1]})")),
                       InputError, "'hue' is not an image feature");
  RIS_EXPECT_THROW_MSG(ShapeTarget::from_json(nlohmann::json::parse(R"({"names": ["area"], "values": [1, 2]})")),
                       InputError, "2 values for 1 feature names");
}

}  // namespace
}  // namespace ris::reconstruction
