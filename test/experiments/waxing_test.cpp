#include "ris/experiments/waxing.h"

#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::experiments {
namespace {

using test::MujocoTest;

// The waxing figure with a smaller budget (the README's run uses 3000 rollouts per search): ris' execution
// reproduces the generalized action within 2 cm RMS on every axis; recognition of four actions is ≥ 95 %.
TEST_F(MujocoTest, WaxingIsExecutedWithinTwoCentimetresAndActionsAreRecognized) {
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
  EXPECT_EQ(r.recognition.total, 40);
  EXPECT_EQ(r.library.names(), (std::vector<std::string>{"wax", "push", "lift", "paint"}));
  const test::TempDir dir;
  const auto files = write_waxing_report(r, dir.path());
  EXPECT_EQ(files.size(), 6u);
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 100u) << f;
  EXPECT_EQ(r.to_json()["recognition"]["total"], 40);
}

}  // namespace
}  // namespace ris::experiments
