#include "ris/sim/trajectory.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"
#include "ris/sim/arm.h"

namespace ris::sim {

JointLimits JointLimits::of(const Arm& arm, double max_velocity_rad_s, double max_acceleration_rad_s2) {
  JointLimits l;
  l.lower = arm.lower();
  l.upper = arm.upper();
  l.max_velocity = Eigen::VectorXd::Constant(l.lower.size(), max_velocity_rad_s);
  l.max_acceleration = Eigen::VectorXd::Constant(l.lower.size(), max_acceleration_rad_s2);
  l.validate();
  return l;
}

void JointLimits::validate() const {
  const auto n = lower.size();
  if (upper.size() != n || max_velocity.size() != n || max_acceleration.size() != n)
    throw InputError(fmt::format("joint limits: sizes {} / {} / {} / {} differ", n, upper.size(), max_velocity.size(),
                                 max_acceleration.size()));
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(lower[i] <= upper[i]))
      throw InputError(fmt::format("joint limits: joint {} lower {} exceeds upper {}", i, lower[i], upper[i]));
    if (!(max_velocity[i] > 0.0 && std::isfinite(max_velocity[i])))
      throw InputError(fmt::format("joint limits: joint {} max_velocity = {} rad/s must be positive", i, max_velocity[i]));
    if (!(max_acceleration[i] > 0.0 && std::isfinite(max_acceleration[i])))
      throw InputError(fmt::format("joint limits: joint {} max_acceleration = {} rad/s² must be positive", i,
                                   max_acceleration[i]));
  }
}

void JointTrajectory::append(double time_s, const Eigen::VectorXd& q) {
  if (!std::isfinite(time_s) || !q.allFinite()) throw InputError("trajectory: a knot is not finite");
  if (!times_.empty() && !(time_s > times_.back()))
    throw InputError(fmt::format("trajectory: knot time {} s does not follow {} s", time_s, times_.back()));
  if (!points_.empty() && q.size() != points_.front().size())
    throw InputError(fmt::format("trajectory: a knot of {} joints after knots of {}", q.size(), points_.front().size()));
  times_.push_back(time_s);
  points_.push_back(q);
}

Eigen::VectorXd JointTrajectory::at(double t) const {
  Eigen::VectorXd out;
  at(t, out);
  return out;
}

void JointTrajectory::at(double t, Eigen::VectorXd& out) const {
  if (times_.empty()) throw InputError("trajectory: empty");
  if (t <= times_.front()) {
    out = points_.front();
  } else if (t >= times_.back()) {
    out = points_.back();
  } else {
    const auto it = std::upper_bound(times_.begin(), times_.end(), t);
    const std::size_t k = static_cast<std::size_t>(it - times_.begin());
    const double a = (t - times_[k - 1]) / (times_[k] - times_[k - 1]);
    out = (1.0 - a) * points_[k - 1] + a * points_[k];
  }
}

std::string JointTrajectory::violation(const JointLimits& limits, double slack) const {
  for (std::size_t k = 0; k < points_.size(); ++k) {
    const Eigen::VectorXd& q = points_[k];
    if (static_cast<std::size_t>(q.size()) != limits.dof())
      return fmt::format("knot {} has {} joints, the limits {}", k, q.size(), limits.dof());
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (q[i] < limits.lower[i] - slack || q[i] > limits.upper[i] + slack)
        return fmt::format("joint {} at {:.3f} s: {:.4f} rad outside [{:.4f}, {:.4f}]", i, times_[k], q[i], limits.lower[i],
                           limits.upper[i]);
      if (k > 0) {
        const double v = std::abs(q[i] - points_[k - 1][i]) / (times_[k] - times_[k - 1]);
        if (v > limits.max_velocity[i] * (1.0 + slack))
          return fmt::format("joint {} at {:.3f} s: {:.4f} rad/s exceeds {:.4f}", i, times_[k], v, limits.max_velocity[i]);
      }
    }
  }
  return "";
}

namespace {
void check_within(const Eigen::VectorXd& q, const JointLimits& limits, const char* what) {
  if (static_cast<std::size_t>(q.size()) != limits.dof())
    throw InputError(fmt::format("trajectory: {} has {} joints, the arm {}", what, q.size(), limits.dof()));
  for (Eigen::Index i = 0; i < q.size(); ++i)
    if (!(q[i] >= limits.lower[i] - 1e-9 && q[i] <= limits.upper[i] + 1e-9))
      throw InputError(fmt::format("trajectory: {} joint {} = {} rad lies outside [{}, {}]", what, i, q[i], limits.lower[i],
                                   limits.upper[i]));
}
}  // namespace

JointTrajectory plan_point_to_point(const Eigen::VectorXd& q0, const Eigen::VectorXd& q1, const JointLimits& limits,
                                    double dt) {
  limits.validate();
  check_within(q0, limits, "the start");
  check_within(q1, limits, "the goal");
  if (!(dt > 0.0)) throw InputError(fmt::format("trajectory: dt = {} s must be positive", dt));
  // The quintic's peak velocity is 1.875 Δ/T and its peak acceleration 5.7735 Δ/T².
  double duration = dt;
  for (Eigen::Index i = 0; i < q0.size(); ++i) {
    const double delta = std::abs(q1[i] - q0[i]);
    duration = std::max({duration, 1.875 * delta / limits.max_velocity[i],
                         std::sqrt(5.7735 * delta / limits.max_acceleration[i])});
  }
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / dt)));
  duration = steps * dt;
  JointTrajectory t;
  for (int k = 0; k <= steps; ++k) {
    const double tau = double(k) / steps;
    const double s = tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
    t.append(k * dt, q0 + s * (q1 - q0));
  }
  return t;
}

JointTrajectory plan_through(const std::vector<Eigen::VectorXd>& waypoints, const JointLimits& limits,
                             const std::vector<double>& min_segment_s) {
  limits.validate();
  if (waypoints.empty()) throw InputError("trajectory: no waypoints");
  if (!min_segment_s.empty() && min_segment_s.size() + 1 != waypoints.size())
    throw InputError(fmt::format("trajectory: {} segment times for {} waypoints", min_segment_s.size(), waypoints.size()));
  JointTrajectory t;
  double now = 0.0;
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    check_within(waypoints[k], limits, fmt::format("waypoint {}", k).c_str());
    if (k > 0) {
      double seg = min_segment_s.empty() ? 1e-3 : std::max(1e-3, min_segment_s[k - 1]);
      for (Eigen::Index i = 0; i < waypoints[k].size(); ++i)
        seg = std::max(seg, std::abs(waypoints[k][i] - waypoints[k - 1][i]) / limits.max_velocity[i]);
      now += seg;
    }
    t.append(now, waypoints[k]);
  }
  return t;
}

}  // namespace ris::sim
