#include "ris/experiments/waxing.h"

#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class Waxing : public test::MujocoTest {};

// The waxing figure with a smaller budget (the README's run uses 3000 rollouts per search): ris' execution
// reproduces the generalized action within 2 cm RMS on every axis; recognition of four actions is ≥ 95 %.
TEST_F(Waxing, WaxingIsExecutedWithinTwoCentimetresAndActionsAreRecognized) {
  WaxingParams p;
  p.ours.max_evaluations = p.thesis.max_evaluations = 900;
  const WaxingResult r = run_waxing(p);
  std::cout << "ris RMS " << 1000 * r.ours.rms_m.transpose() << " mm; thesis GA " << 1000 * r.thesis.rms_m.transpose()
            << " mm; recognition " << r.recognition.right << "/" << r.recognition.total << "\n";
  ASSERT_EQ(r.action.centres().size(), 10u) << "10 s demonstrations: ten one-second intervals";
  for (int d = 0; d < 3; ++d) EXPECT_LT(r.ours.rms_m[d], 0.02) << "axis " << d;
  EXPECT_LT(std::min(r.ours.discrepancy, r.ga_same_start.discrepancy), 0.95 * r.ours.ik_seed_discrepancy)
      << "the evolution improves on the IK seed";
  EXPECT_GT(r.thesis.rms_m.maxCoeff(), r.ours.rms_m.maxCoeff()) << "the thesis' random start does worse";
  EXPECT_LE(r.race.cmaes_evaluations, 900u);
  EXPECT_LE(r.race.ga_evaluations, 900u);
  EXPECT_GE(r.recognition.right, 0.95 * r.recognition.total);
  EXPECT_EQ(r.recognition.total, 80);
  EXPECT_EQ(r.library.names(), execution::demonstrable_actions());
  const test::TempDir dir;
  const auto files = write_waxing_report(r, dir.path());
  EXPECT_EQ(files.size(), 6u);
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  EXPECT_EQ(r.to_json()["recognition"]["total"], 80);
}

TEST(WaxingParams, TheSearchesAreTheNamedOnes) {
  const WaxingParams p;
  EXPECT_EQ(p.ours.to_json(), execution::ExecuteParams::ik_seeded(evolution::Optimizer::cmaes).to_json());
  EXPECT_EQ(p.thesis.to_json(), execution::ExecuteParams::from_random(evolution::Optimizer::thesis_ga).to_json());
  // The values the experiment's numbers were measured with.
  EXPECT_EQ(p.ours.optimizer, evolution::Optimizer::cmaes);
  EXPECT_EQ(p.ours.cmaes_sigma0, 0.01);
  EXPECT_TRUE(p.ours.seed_with_ik);
  EXPECT_EQ(p.ours.search_radius_rad, 0.5);
  EXPECT_EQ(p.thesis.optimizer, evolution::Optimizer::thesis_ga);
  EXPECT_FALSE(p.thesis.seed_with_ik);
  EXPECT_EQ(p.thesis.search_radius_rad, 0.0);
  EXPECT_EQ(p.thesis.cmaes_sigma0, 0.3);
}

TEST(WaxingParams, JsonRoundTripsAndNamesBadFields) {
  WaxingParams p;
  p.seed = 6;
  p.demonstrations = 5;
  p.demo.sensor = execution::Sensor::camera;
  p.demo.noise_m = 0.001;
  p.ours.max_evaluations = 900;
  p.ours.rollout.sensor = execution::Sensor::camera;
  p.thesis.ga.crossover = evolution::Crossover::uniform;
  p.thesis.dtw.mode = execution::DtwMode::joint;
  p.compare = false;
  p.recognition = false;
  const WaxingParams q = WaxingParams::from_json(p.to_json());
  EXPECT_EQ(q.to_json(), p.to_json());
  EXPECT_EQ(q.demonstrations, 5);
  EXPECT_EQ(q.demo.sensor, execution::Sensor::camera);
  EXPECT_EQ(q.ours.max_evaluations, 900);
  EXPECT_EQ(q.ours.cmaes_sigma0, 0.01);
  EXPECT_EQ(q.thesis.ga.crossover, evolution::Crossover::uniform);
  EXPECT_EQ(q.thesis.dtw.mode, execution::DtwMode::joint);
  EXPECT_FALSE(q.compare);
  // A file that leaves the searches out keeps the named presets.
  const WaxingParams r = WaxingParams::from_json({{"seed", 2}});
  EXPECT_EQ(r.ours.to_json(), WaxingParams{}.ours.to_json());
  EXPECT_EQ(r.thesis.to_json(), WaxingParams{}.thesis.to_json());
  RIS_EXPECT_THROW_MSG(WaxingParams::from_json({{"demonstrations", "ten"}}), InputError,
                       "waxing.demonstrations: expected an integer in [", "got 'ten'");
  RIS_EXPECT_THROW_MSG(WaxingParams::from_json({{"ours", {{"optimizer", "adam"}}}}), InputError,
                       "waxing.ours.optimizer: expected ga or cmaes, got 'adam'");
  RIS_EXPECT_THROW_MSG(WaxingParams::from_json({{"theses", nlohmann::json::object()}}), InputError, "waxing.theses",
                       "unknown field 'theses'");
}

}  // namespace
}  // namespace ris::experiments
