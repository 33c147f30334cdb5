#include "ris/sim/arm.h"

#include <Eigen/Cholesky>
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
// Scratch data for kinematics, one per thread and model size.
mjData* scratch(const mjModel* m) {
  thread_local std::unique_ptr<mjData, void (*)(mjData*)> d(nullptr, mj_deleteData);
  thread_local const mjModel* for_model = nullptr;
  if (!d || for_model != m) {
    d.reset(mj_makeData(m));
    for_model = m;
  }
  return d.get();
}
}  // namespace

Eigen::Vector3d Arm::tip(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const mjModel* m = model.get();
  mjData* d = scratch(m);
  for (std::size_t i = 0; i < qpos_.size(); ++i) d->qpos[qpos_[i]] = q[static_cast<Eigen::Index>(i)];
  mj_kinematics(m, d);
  return {d->site_xpos[3 * site_], d->site_xpos[3 * site_ + 1], d->site_xpos[3 * site_ + 2]};
}

IkResult Arm::solve(const Model& model, const Eigen::Vector3d& target, const Eigen::Ref<const Eigen::VectorXd>& q0,
                    const IkParams& params) const {
  params.validate();
  if (!target.allFinite()) throw InputError("IK: the target position is not finite");
  if (static_cast<std::size_t>(q0.size()) != dof())
    throw InputError(fmt::format("IK: {} start angles for an arm of {} joints", q0.size(), dof()));
  const mjModel* m = model.get();
  mjData* d = scratch(m);
  const Eigen::Index n = static_cast<Eigen::Index>(dof());
  std::vector<double> jacp(3 * static_cast<std::size_t>(m->nv));
  IkResult best;
  best.residual_m = INFINITY;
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
      const Eigen::Vector3d e = target - Eigen::Vector3d(d->site_xpos[3 * site_], d->site_xpos[3 * site_ + 1],
                                                         d->site_xpos[3 * site_ + 2]);
      if (e.norm() < best.residual_m) {
        best.residual_m = e.norm();
        best.q = q;
      }
      if (e.norm() < params.tolerance_m) {
        best.status = IkStatus::converged;
        return best;
      }
      mj_jacSite(m, d, jacp.data(), nullptr, site_);
      Eigen::MatrixXd j(3, n);
      for (int r = 0; r < 3; ++r)
        for (Eigen::Index c = 0; c < n; ++c) j(r, c) = jacp[static_cast<std::size_t>(r * m->nv + dof_[static_cast<std::size_t>(c)])];
      // Damped least squares: dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e.
      const Eigen::Matrix3d a = j * j.transpose() + params.damping_m * params.damping_m * Eigen::Matrix3d::Identity();
      Eigen::VectorXd dq = j.transpose() * a.ldlt().solve(e);
      if (dq.norm() > params.max_step_rad) dq *= params.max_step_rad / dq.norm();
      q = (q + dq).cwiseMax(lower_).cwiseMin(upper_);
    }
  }
  best.status = IkStatus::unreachable;
  return best;
}

}  // namespace ris::sim
