#include "ris/sim/arm.h"

#include <gtest/gtest.h>

#include <random>

#include "ris/core/error.h"
#include "ris/sim/tabletop_scene.h"
#include "sim/sim_fixture.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

// Runs MuJoCo: no warning may be left behind (sim_fixture.h).
class ArmKinematics : public test::MujocoTest {};

TEST_F(ArmKinematics, IkReachesPointsOverTheTableWithinLimits) {
  const TabletopScene scene;
  const Model model = Model::from_xml(scene.mjcf());
  const Arm arm(model);
  ASSERT_EQ(arm.dof(), 5u);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(-0.35, 0.35), uy(-0.28, 0.28), uz(0.01, 0.20);
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(5);
  for (int i = 0; i < 30; ++i) {
    const Eigen::Vector3d target(ux(rng), uy(rng), scene.table_height + uz(rng));
    const IkResult r = arm.solve(model, target, rest);
    ASSERT_EQ(r.status, IkStatus::converged) << target.transpose() << " residual " << r.residual_m;
    EXPECT_LT((arm.tip(model, r.q) - target).norm(), 1e-4);
    for (Eigen::Index k = 0; k < 5; ++k) {
      EXPECT_GE(r.q[k], arm.lower()[k] - 1e-12);
      EXPECT_LE(r.q[k], arm.upper()[k] + 1e-12);
    }
  }
}

TEST_F(ArmKinematics, UnreachableTargetsAreAStatusNotACrash) {
  const Model model = Model::from_xml(TabletopScene{}.mjcf());
  const Arm arm(model);
  const IkResult far = arm.solve(model, Eigen::Vector3d(2.0, 1.5, 0.4), Eigen::VectorXd::Zero(5));
  EXPECT_EQ(far.status, IkStatus::unreachable);
  EXPECT_GT(far.residual_m, 1.0);
  EXPECT_TRUE(far.q.allFinite());
  RIS_EXPECT_THROW_MSG(arm.solve(model, Eigen::Vector3d(NAN, 0, 0), Eigen::VectorXd::Zero(5)), InputError, "not finite");
  RIS_EXPECT_THROW_MSG(arm.solve(model, Eigen::Vector3d(0, 0, 0.5), Eigen::VectorXd::Zero(3)), InputError, "3 start angles");
  RIS_EXPECT_THROW_MSG(Arm(model, {"j1", "elbow"}), InputError, "joint", "'elbow'");
  IkParams p;
  p.damping_m = -1;
  RIS_EXPECT_THROW_MSG(p.validate(), InputError, "damping_m = -1");
}

TEST_F(ArmKinematics, IkParamsRoundTripThroughJsonAndSolveAlike) {
  const auto p = test::expect_json_round_trip<IkParams>(
      {{"damping_m", 0.03}, {"tolerance_m", 2e-4}, {"max_iterations", 150}, {"max_step_rad", 0.1}, {"restarts", 2},
       {"axis_tolerance_deg", 1.0}, {"axis_weight_m", 0.2}});
  const IkParams q = IkParams::from_json(p.to_json());
  const Model model = Model::from_xml(TabletopScene{}.mjcf());
  const Arm arm(model);
  const Eigen::Vector3d target(0.1, 0.05, TabletopScene{}.table_height + 0.1);
  EXPECT_EQ(arm.solve(model, target, Eigen::VectorXd::Zero(5), q).q, arm.solve(model, target, Eigen::VectorXd::Zero(5), p).q);
  RIS_EXPECT_THROW_MSG(IkParams::from_json({{"restarts", 1.5}}), InputError, "ik.restarts", "an integer in", "1.5");
  RIS_EXPECT_THROW_MSG(IkParams::from_json({{"lambda", 0.1}}), InputError, "ik.lambda", "unknown field 'lambda'");
  RIS_EXPECT_THROW_MSG(IkParams::from_json({{"tolerance_m", 0}}), InputError, "tolerance_m = 0");
}

}  // namespace
}  // namespace ris::sim
