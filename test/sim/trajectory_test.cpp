// Joint limits from and to JSON.
#include "ris/sim/trajectory.h"

#include <gtest/gtest.h>

#include "ris/core/error.h"
#include "support/test_util.h"

namespace ris::sim {
namespace {

TEST(JointLimits, JsonRoundTripsAndPlansAlike) {
  JointLimits l;
  l.lower = Eigen::Vector3d(-1.0, -2.0, -0.5);
  l.upper = Eigen::Vector3d(1.0, 2.0, 0.5);
  l.max_velocity = Eigen::Vector3d(1.5, 1.0, 2.0);
  l.max_acceleration = Eigen::Vector3d(4.0, 3.0, 5.0);
  const JointLimits r = JointLimits::from_json(l.to_json());
  EXPECT_EQ(r.to_json(), l.to_json());
  EXPECT_EQ(r.dof(), 3u);
  EXPECT_EQ(r.upper, l.upper);
  EXPECT_EQ(r.max_acceleration, l.max_acceleration);
  const Eigen::VectorXd q0 = Eigen::Vector3d(0.0, 0.0, 0.0), q1 = Eigen::Vector3d(0.5, -1.0, 0.25);
  EXPECT_EQ(plan_point_to_point(q0, q1, r).points(), plan_point_to_point(q0, q1, l).points());
  // A wrong type and an unknown key name their path; validate() runs on what was read.
  RIS_EXPECT_THROW_MSG(JointLimits::from_json({{"lower", {0.0, "a"}}}), InputError, "joint_limits.lower[1]", "a number",
                       "'a'");
  RIS_EXPECT_THROW_MSG(JointLimits::from_json({{"lower", 1.0}}), InputError, "joint_limits.lower", "an array");
  RIS_EXPECT_THROW_MSG(JointLimits::from_json({{"max_jerk", {1.0}}}), InputError, "joint_limits.max_jerk",
                       "unknown field 'max_jerk'");
  RIS_EXPECT_THROW_MSG(JointLimits::from_json({{"lower", {0.0}}}), InputError, "joint limits: sizes");
}

}  // namespace
}  // namespace ris::sim
