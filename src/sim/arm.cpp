#include "ris/sim/arm.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"

namespace ris::sim {

void IkParams::validate() const {
  if (!(damping_m >= 0.0 && std::isfinite(damping_m))) throw InputError(fmt::format("IK: damping_m = {} must be >= 0", damping_m));
  if (!(tolerance_m > 0.0)) throw InputError(fmt::format("IK: tolerance_m = {} must be positive", tolerance_m));
  if (max_iterations < 1) throw InputError(fmt::format("IK: max_iterations = {} must be at least 1", max_iterations));
  if (!(max_step_rad > 0.0)) throw InputError(fmt::format("IK: max_step_rad = {} must be positive", max_step_rad));
  if (restarts < 0) throw InputError(fmt::format("IK: restarts = {} must be >= 0", restarts));
  if (!(axis_tolerance_deg > 0.0)) throw InputError(fmt::format("IK: axis_tolerance_deg = {} must be positive", axis_tolerance_deg));
  if (!(axis_weight_m > 0.0)) throw InputError(fmt::format("IK: axis_weight_m = {} must be positive", axis_weight_m));
}

std::string to_string(IkStatus s) { return s == IkStatus::converged ? "converged" : "unreachable"; }

Arm::Arm(const Model& model, std::vector<std::string> joints, const std::string& tip) {
  const mjModel* m = model.get();
  lower_.resize(static_cast<Eigen::Index>(joints.size()));
  upper_.resize(lower_.size());
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const int j = model.id(mjOBJ_JOINT, joints[i]);
    if (m->jnt_type[j] != mjJNT_HINGE) throw InputError(fmt::format("arm: joint '{}' is not a hinge", joints[i]));
    qpos_.push_back(m->jnt_qposadr[j]);
    dof_.push_back(m->jnt_dofadr[j]);
    const bool limited = m->jnt_limited[j];
    lower_[static_cast<Eigen::Index>(i)] = limited ? m->jnt_range[2 * j] : -M_PI;
    upper_[static_cast<Eigen::Index>(i)] = limited ? m->jnt_range[2 * j + 1] : M_PI;
  }
  site_ = model.id(mjOBJ_SITE, tip);
}

namespace {
// Scratch data for kinematics, one per thread, remade for each other model (by serial: a new model may be
// compiled at a freed one's address).
mjData* scratch(const Model& model) {
  thread_local std::unique_ptr<mjData, void (*)(mjData*)> d(nullptr, mj_deleteData);
  thread_local std::uint64_t for_model = 0;
  if (!d || for_model != model.serial()) {
    d.reset(mj_makeData(model.get()));
    if (!d) throw std::runtime_error("MuJoCo could not allocate kinematics data");
    for_model = model.serial();
  }
  return d.get();
}
}  // namespace

void Arm::hold(const Model& model, const std::vector<std::pair<std::string, double>>& joint_angles) {
  held_.clear();
  for (const auto& [name, angle] : joint_angles) {
    const int j = model.id(mjOBJ_JOINT, name);
    if (model.get()->jnt_type[j] != mjJNT_HINGE) throw InputError(fmt::format("arm: joint '{}' is not a hinge", name));
    if (!std::isfinite(angle)) throw InputError(fmt::format("arm: held angle of '{}' is not finite", name));
    held_.emplace_back(model.get()->jnt_qposadr[j], angle);
  }
}

Eigen::Vector3d Arm::tip(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const mjModel* m = model.get();
  mjData* d = scratch(model);
  for (const auto& [adr, angle] : held_) d->qpos[adr] = angle;
  for (std::size_t i = 0; i < qpos_.size(); ++i) d->qpos[qpos_[i]] = q[static_cast<Eigen::Index>(i)];
  mj_kinematics(m, d);
  return {d->site_xpos[3 * site_], d->site_xpos[3 * site_ + 1], d->site_xpos[3 * site_ + 2]};
}

IkResult Arm::solve(const Model& model, const IkTarget& target, const Eigen::Ref<const Eigen::VectorXd>& q0,
                    const IkParams& params) const {
  params.validate();
  if (!target.position.allFinite()) throw InputError("IK: the target position is not finite");
  const bool has_axis = target.axis.has_value();
  Eigen::Vector3d axis = target.axis.value_or(Eigen::Vector3d::UnitZ());
  if (has_axis) {
    if (!axis.allFinite() || axis.norm() < 1e-9) throw InputError("IK: the target axis is zero or not finite");
    axis.normalize();
  }
  if (static_cast<std::size_t>(q0.size()) != dof())
    throw InputError(fmt::format("IK: {} start angles for an arm of {} joints", q0.size(), dof()));
  if (!q0.allFinite()) throw InputError("IK: the start angles are not finite");
  const mjModel* m = model.get();
  mjData* d = scratch(model);
  for (const auto& [adr, angle] : held_) d->qpos[adr] = angle;
  const Eigen::Index n = static_cast<Eigen::Index>(dof());
  const int rows = has_axis ? 6 : 3;
  std::vector<double> jacp(3 * static_cast<std::size_t>(m->nv)), jacr(jacp.size());
  const double axis_tol = params.axis_tolerance_deg * M_PI / 180.0, w = params.axis_weight_m;
  IkResult best;
  double best_cost = INFINITY;
  Eigen::MatrixXd j(rows, n);
  Eigen::VectorXd e(rows);
  for (int start = 0; start <= params.restarts; ++start) {
    // Start 0: the given posture; then postures spread over the joint ranges (deterministic).
    Eigen::VectorXd q = q0;
    if (start > 0)
      for (Eigen::Index i = 0; i < n; ++i)
        q[i] = lower_[i] + (upper_[i] - lower_[i]) * std::fmod(0.5 + 0.618034 * start * (i + 1), 1.0);
    q = q.cwiseMax(lower_).cwiseMin(upper_);
    for (int it = 0; it < params.max_iterations; ++it, ++best.iterations) {
      for (Eigen::Index i = 0; i < n; ++i) d->qpos[qpos_[static_cast<std::size_t>(i)]] = q[i];
      mj_kinematics(m, d);
      mj_comPos(m, d);
      const mjtNum* x = d->site_xpos + 3 * site_;
      e.head<3>() = target.position - Eigen::Vector3d(x[0], x[1], x[2]);
      double angle = 0.0;
      if (has_axis) {
        const mjtNum* r = d->site_xmat + 9 * site_;
        const Eigen::Vector3d a(r[2], r[5], r[8]);
        e.tail<3>() = w * a.cross(axis);
        angle = std::atan2(a.cross(axis).norm(), a.dot(axis));
      }
      const double pos_err = e.head<3>().norm();
      const double cost = pos_err + w * angle;
      if (cost < best_cost) {
        best_cost = cost;
        best.residual_m = pos_err;
        best.axis_error_deg = angle * 180.0 / M_PI;
        best.q = q;
      }
      if (pos_err < params.tolerance_m && angle < axis_tol) {
        best.status = IkStatus::converged;
        return best;
      }
      mj_jacSite(m, d, jacp.data(), has_axis ? jacr.data() : nullptr, site_);
      for (int r = 0; r < 3; ++r)
        for (Eigen::Index c = 0; c < n; ++c) {
          const auto col = static_cast<std::size_t>(r * m->nv + dof_[static_cast<std::size_t>(c)]);
          j(r, c) = jacp[col];
          if (has_axis) j(3 + r, c) = w * jacr[col];
        }
      // Damped least squares: dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e.
      const Eigen::MatrixXd a = j * j.transpose() + params.damping_m * params.damping_m * Eigen::MatrixXd::Identity(rows, rows);
      Eigen::VectorXd dq = j.transpose() * a.ldlt().solve(e);
      if (dq.norm() > params.max_step_rad) dq *= params.max_step_rad / dq.norm();
      q = (q + dq).cwiseMax(lower_).cwiseMin(upper_);
    }
  }
  best.status = IkStatus::unreachable;
  return best;
}

}  // namespace ris::sim
