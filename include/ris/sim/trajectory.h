// Joint-space trajectories of the simulated arm within its joint limits and speeds.
//
// A trajectory is a list of knots (time [s], joint angles [rad]) interpolated linearly; the planners sample
// their profiles densely (every `dt`), so the knots are the motion. Point-to-point motions use the quintic
// time scaling s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (zero velocity and acceleration at both ends), timed by the slowest
// joint under its velocity and acceleration limits. Paths through many waypoints (Cartesian lines solved by IK
// point by point) move each segment at the speed its slowest joint allows.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ris/core/config.h"

namespace ris::sim {

class Arm;

struct JointLimits {
  Eigen::VectorXd lower, upper;       ///< Position limits [rad].
  Eigen::VectorXd max_velocity;       ///< [rad/s], positive.
  Eigen::VectorXd max_acceleration;   ///< [rad/s²], positive.
  /// The arm's position limits with the same speed limits on every joint.
  static JointLimits of(const Arm& arm, double max_velocity_rad_s = 1.5, double max_acceleration_rad_s2 = 4.0);
  std::size_t dof() const { return static_cast<std::size_t>(lower.size()); }
  /// Throws InputError naming the first inconsistent size or non-positive limit.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("lower", lower)("upper", upper)("max_velocity", max_velocity)("max_acceleration", max_acceleration);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static JointLimits from_json(const nlohmann::json& j, const std::string& path = "joint_limits") {
    return config::from_json<JointLimits>(j, path);
  }
};

class JointTrajectory {
 public:
  /// Appends a knot; times must increase strictly and every knot have the same size. Throws InputError.
  void append(double time_s, const Eigen::VectorXd& q);
  /// Joint angles at `time_s`, interpolated linearly between knots and held before the first and after the last.
  Eigen::VectorXd at(double time_s) const;
  /// The same into `out` (resized once), for control loops that should not allocate.
  void at(double time_s, Eigen::VectorXd& out) const;
  double duration() const { return times_.empty() ? 0.0 : times_.back() - times_.front(); }
  bool empty() const { return times_.empty(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<Eigen::VectorXd>& points() const { return points_; }
  /// The first violation of `limits` (a knot outside the position limits, a segment faster than the velocity
  /// limit, with `slack` relative tolerance), described with joint, time and value; empty when there is none.
  std::string violation(const JointLimits& limits, double slack = 1e-6) const;

 private:
  std::vector<double> times_;
  std::vector<Eigen::VectorXd> points_;
};

/// A rest-to-rest motion from q0 to q1, sampled every dt [s]. Throws InputError when q0 or q1 lies outside the
/// position limits (naming the joint) or sizes disagree.
JointTrajectory plan_point_to_point(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, const JointLimits& limits,
                                    double dt = 0.01);

/// Through `waypoints` in order (the first is the start), each segment taking the longer of `min_segment_s[i]`
/// (e.g. a Cartesian length over a speed; may be empty) and the time its fastest-moving joint needs at its
/// velocity limit. Throws InputError as plan_point_to_point.
JointTrajectory plan_through(const std::vector<Eigen::VectorXd>& waypoints, const JointLimits& limits,
                             const std::vector<double>& min_segment_s = {});

}  // namespace ris::sim
