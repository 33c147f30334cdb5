// The simulated arm's kinematics: inverse kinematics of the tool tip by damped least squares on MuJoCo's
// Jacobians, within the joint limits. Positions in the world (= robot base) frame [m], angles [rad].
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ris/core/config.h"
#include "ris/sim/mujoco.h"

namespace ris::sim {

struct IkParams {
  double damping_m = 0.02;      ///< λ of damped least squares [m]: larger is steadier near singularities.
  double tolerance_m = 1e-4;    ///< Converged when the tip is this close to the target [m].
  int max_iterations = 300;     ///< Per start [iterations].
  double max_step_rad = 0.2;    ///< Largest joint change per iteration (norm) [rad].
  int restarts = 4;             ///< Further starts from spread-out postures when one gets stuck.
  double axis_tolerance_deg = 0.5;  ///< With an axis target: converged when the tip axis is this close [deg].
  double axis_weight_m = 0.1;   ///< With an axis target: metres of position error one radian of axis error
                                ///< weighs as [m/rad].
  void validate() const;        ///< Throws InputError naming the bad field.
  template <class V>
  void fields(V& v) {
    v("damping_m", damping_m)("tolerance_m", tolerance_m)("max_iterations", max_iterations)("max_step_rad", max_step_rad)(
        "restarts", restarts)("axis_tolerance_deg", axis_tolerance_deg)("axis_weight_m", axis_weight_m);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static IkParams from_json(const nlohmann::json& j, const std::string& path = "ik") {
    return config::from_json<IkParams>(j, path);
  }
};

enum class IkStatus {
  converged,    ///< The tip reaches the target within the tolerance.
  unreachable,  ///< No start got there: the target is out of reach or outside the joint limits' workspace.
};
std::string to_string(IkStatus s);

/// Where the tip should be, and optionally which way the tool points: `axis` is the desired world direction of
/// the tip site's z axis (the finger's or pen's direction, from its base to its tip), any length but not zero.
struct IkTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> axis;
};

struct IkResult {
  IkStatus status = IkStatus::unreachable;
  Eigen::VectorXd q;          ///< Joint angles of the best posture found [rad], the arm's joint order.
  double residual_m = 0.0;    ///< Distance from the tip to the target at `q` [m].
  double axis_error_deg = 0.0;  ///< Angle between the tip axis and the target axis at `q` [deg] (0 without one).
  int iterations = 0;         ///< Over all starts.
};

/// The arm of a model: hinge joints named `joints` and the tool-tip site `tip` (by default the tabletop's arm).
class Arm {
 public:
  explicit Arm(const Model& model, std::vector<std::string> joints = {"j1", "j2", "j3", "j4", "j5"},
               const std::string& tip = "tip");
  std::size_t dof() const { return qpos_.size(); }
  /// Joint limits [rad].
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// The tip's world position at joint angles `q`.
  Eigen::Vector3d tip(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Joint angles that put the tip at `target`, starting from `q0` (the arm's current posture). Never throws for
  /// an unreachable target: that is a status. Throws InputError on a non-finite target or a wrong-size q0.
  IkResult solve(const Model& model, const Eigen::Vector3d& target, const Eigen::Ref<const Eigen::VectorXd>& q0,
                 const IkParams& params = {}) const {
    return solve(model, IkTarget{target, std::nullopt}, q0, params);
  }
  /// The same with a tool axis: damped least squares on the stacked position and axis errors (the axis error is
  /// a × a*, weighted by axis_weight_m), with MuJoCo's translational and rotational site Jacobians.
  IkResult solve(const Model& model, const IkTarget& target, const Eigen::Ref<const Eigen::VectorXd>& q0,
                 const IkParams& params = {}) const;
  /// Holds other joints of the model (not this Arm's) at these angles [rad] in tip() and solve(), e.g. the
  /// wrist while IK moves only the first three joints. Throws InputError for an unknown or non-hinge joint.
  void hold(const Model& model, const std::vector<std::pair<std::string, double>>& joint_angles);
  /// The joints' qpos and dof addresses in the model, the arm's joint order.
  const std::vector<int>& qpos_addresses() const { return qpos_; }
  const std::vector<int>& dof_addresses() const { return dof_; }
  int tip_site() const { return site_; }

 private:
  std::vector<int> qpos_, dof_;
  std::vector<std::pair<int, double>> held_;  ///< (qpos address, angle) of joints held still
  int site_ = -1;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace ris::sim
