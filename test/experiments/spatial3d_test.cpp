#include "ris/experiments/spatial3d.h"

#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "ris/experiments/spatial.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class Spatial3dWorld : public test::MujocoTest {};

int cells(const std::vector<bool>& region) { return int(std::count(region.begin(), region.end(), true)); }

TEST(Spatial3d, RegionsFollowTheSpeakersView) {
  // The person's right is world −x (low x); the robot faces the person, so its right is +x.
  EXPECT_EQ(describe_cell({0, 0, 2}, "my"), (std::vector<std::string>{"my", "top", "right", "back"}));
  EXPECT_EQ(describe_cell({0, 0, 2}, "your"), (std::vector<std::string>{"your", "top", "left", "front"}));
  const auto your_front_right = named_region({"your", "front", "right"});
  EXPECT_EQ(cells(your_front_right), 3);  // any height
  for (int z = 0; z < 3; ++z) EXPECT_TRUE(your_front_right[std::size_t(2 + 0 * 3 + 9 * z)]);
  const auto my_front_right = named_region({"my", "front", "right"});
  for (int z = 0; z < 3; ++z) EXPECT_TRUE(my_front_right[std::size_t(0 + 2 * 3 + 9 * z)]);
  // "middle" serves every axis: "my top middle" is the top layer's middle row or column.
  EXPECT_EQ(cells(named_region({"my", "top", "middle"})), 5);
  EXPECT_EQ(cells(named_region({"my", "middle", "middle", "middle"})), 1);
  EXPECT_EQ(cells(named_region({"your", "top", "bottom"})), 0);
  const auto queries = spatial3d_queries();
  EXPECT_GT(queries.size(), 80u);
  EXPECT_NE(std::find(queries.begin(), queries.end(), std::vector<std::string>{"your", "front", "right"}), queries.end());
  RIS_EXPECT_THROW_MSG(describe_cell({0, 0, 0}, "our"), InputError, "'our'");
  Spatial3dParams p;
  p.samples = 3;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "samples = 3");
}

// The 3D spatial-language figure on two seeds (the README's sweep runs ten): ris' predictor points into the
// named region for at least 95 % of the queries; the thesis' predictors run on the same data beside it.
TEST_F(Spatial3dWorld, PointsIntoTheNamedRegionForAtLeast95PercentOfQueries) {
  Spatial3dParams params;
  Spatial3dResult first;
  const Spatial3dSweep sweep = run_spatial3d_sweep(params, {1, 2}, {}, &first);
  std::cout << sweep.to_markdown();
  std::cout << "perception RMS " << 1000 * first.perception_rms_m << " mm\n";
  EXPECT_LT(first.perception_rms_m, 0.03);
  ASSERT_EQ(first.test.size(), 90u);
  for (const auto& run : first.runs) std::cout << run.predictor << " test RMS " << 1000 * run.test_rms_m << " mm\n";
  EXPECT_LT(first.runs.back().test_rms_m, 0.08) << "a third of the box is 10 cm";
  ASSERT_EQ(sweep.predictors.back(), "contextual");
  for (int right : sweep.right.back()) EXPECT_GE(right, 0.95 * sweep.of);
  const test::TempDir dir;
  const auto files = write_spatial3d_report(first, &sweep, dir.path());
  EXPECT_EQ(files.size(), 3u + 1u + 1u);
  for (const auto& f : files) EXPECT_TRUE(std::filesystem::exists(f)) << f;
}

TEST(Spatial3dParams, JsonRoundTripsAndNamesBadFields) {
  Spatial3dParams p;
  p.seed = 3;
  p.samples = 60;
  p.world = "ideal";
  p.train_fraction = 0.8;
  p.box_lo = Eigen::Vector3d(-0.2, -0.1, 0.5);
  p.box_hi = Eigen::Vector3d(0.2, 0.1, 0.7);
  p.marker_radius_m = 0.015;
  p.predictors = {"contextual"};
  p.config.contextual.covariance = inference::CovarianceModel::shrunk;
  p.point.standoff_m = 0.08;
  const Spatial3dParams q = Spatial3dParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.box_lo, p.box_lo);
  EXPECT_EQ(q.box_hi, p.box_hi);
  EXPECT_EQ(q.predictors, p.predictors);
  EXPECT_EQ(q.config.contextual.covariance, inference::CovarianceModel::shrunk);
  EXPECT_EQ(q.point.standoff_m, 0.08);
  // The thesis predictors' values are the default a file starts from.
  EXPECT_EQ(Spatial3dParams::from_json(nlohmann::json::object()).config.enhanced.omega_max,
            spatial_thesis_config().enhanced.omega_max);
  EXPECT_EQ(q.world, "ideal");
  RIS_EXPECT_THROW_MSG(Spatial3dParams::from_json({{"world", "perfect"}}).validate(), InputError, "perfect");
  RIS_EXPECT_THROW_MSG(Spatial3dParams::from_json({{"box_lo", {0.0, 0.0}}}), InputError,
                       "spatial3d.box_lo: expected an array of 3 numbers, got [0.0,0.0]");
  RIS_EXPECT_THROW_MSG(Spatial3dParams::from_json({{"marker", 0.02}}), InputError, "spatial3d.marker",
                       "unknown field 'marker'");
}

}  // namespace
}  // namespace ris::experiments
