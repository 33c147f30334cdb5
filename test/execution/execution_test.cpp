#include "ris/execution/execution.h"

#include <gtest/gtest.h>

#include <iostream>

#include "ris/core/error.h"
#include "ris/execution/action_library.h"
#include "ris/execution/demonstrations.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::execution {
namespace {

using test::MujocoTest;

TEST_F(MujocoTest, DemonstrationsOfFourActionsAreRecognizedLeaveOneOut) {
  DemoParams p;
  p.colour_feature = true;
  std::vector<std::vector<FeatureTrajectory>> demos;
  for (const auto& a : demonstrable_actions()) demos.push_back(demonstrate(a, 10, p));
  int right = 0, total = 0;
  for (std::size_t a = 0; a < demos.size(); ++a)
    for (std::size_t held_out = 0; held_out < demos[a].size(); ++held_out) {
      ActionLibrary lib({"x", "y", "z", "red"});
      for (std::size_t b = 0; b < demos.size(); ++b) {
        std::vector<FeatureTrajectory> reps = demos[b];
        if (b == a) reps.erase(reps.begin() + std::ptrdiff_t(held_out));
        lib.teach(demonstrable_actions()[b], reps);
      }
      right += lib.recognize(demos[a][held_out])[0].name == demonstrable_actions()[a];
      ++total;
    }
  std::cout << "leave-one-out: " << right << "/" << total << "\n";
  EXPECT_GE(right, 0.95 * total);
  RIS_EXPECT_THROW_MSG(demonstrate("juggle", 1, p), InputError, "juggle", "wax");
}

TEST_F(MujocoTest, ARolloutMovesTheHeldBoxAndTheIkSeedIsAlreadyClose) {
  const auto demos = demonstrate("wax", 5, DemoParams{});
  const Generalization g = generalize(demos);
  ExecuteParams params;
  params.max_evaluations = 60;
  params.population = 10;  // 2 × 10 + 1 <= 60
  params.threads = 1;
  const ExecuteResult r = execute_action(g, demonstration_box(), params);
  std::cout << "IK seed d " << r.ik_seed_discrepancy << ", after " << r.evaluations << " rollouts d " << r.discrepancy
            << ", RMS " << r.rms_m.transpose() * 1000 << " mm\n";
  EXPECT_LT(r.rms_m.maxCoeff(), 0.02);
  // Seeded: the same run again gives the same winner.
  const ExecuteResult again = execute_action(g, demonstration_box(), params);
  EXPECT_EQ(again.genome, r.genome);
  EXPECT_EQ(again.discrepancy, r.discrepancy);
  params.population = 4;
  RIS_EXPECT_THROW_MSG(execute_action(g, demonstration_box(), params), InputError, "population = 4");
  ASSERT_EQ(r.waypoints.size(), 10u);
  EXPECT_EQ(r.genome.size(), 30u);
}

}  // namespace
}  // namespace ris::execution
