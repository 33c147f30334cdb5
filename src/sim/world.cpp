#include "ris/sim/world.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <Eigen/Geometry>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/sim/offscreen_camera.h"

namespace ris::sim {

std::string to_string(MotionStatus s) {
  switch (s) {
    case MotionStatus::completed: return "completed";
    case MotionStatus::contact: return "contact";
    case MotionStatus::not_settled: return "not_settled";
  }
  return "?";
}

std::string to_string(ActionStatus s) {
  switch (s) {
    case ActionStatus::done: return "done";
    case ActionStatus::unreachable: return "unreachable";
    case ActionStatus::no_contact: return "no_contact";
    case ActionStatus::blocked: return "blocked";
  }
  return "?";
}

void ControlParams::validate() const {
  if (!(max_velocity_rad_s >= 0.01 && max_velocity_rad_s < 20.0))
    throw InputError(fmt::format("control: max_velocity_rad_s = {} must be in [0.01, 20)", max_velocity_rad_s));
  if (!(max_acceleration_rad_s2 >= 0.01 && max_acceleration_rad_s2 < 100.0))
    throw InputError(fmt::format("control: max_acceleration_rad_s2 = {} must be in [0.01, 100)", max_acceleration_rad_s2));
  if (!(settle_tolerance_rad > 0.0 && settle_tolerance_rad < 0.5))
    throw InputError(fmt::format("control: settle_tolerance_rad = {} must be in (0, 0.5)", settle_tolerance_rad));
  if (!(settle_timeout_s >= 0.0 && settle_timeout_s <= 60.0))
    throw InputError(fmt::format("control: settle_timeout_s = {} must be in [0, 60]", settle_timeout_s));
  ik.validate();
}

namespace {
// Cartesian motion parameters: speeds and steps within bounds that keep plans finite and small.
void check_motion(const char* what, double speed_m_s, double step_m) {
  if (!(speed_m_s >= 1e-3 && speed_m_s <= 2.0))
    throw InputError(fmt::format("{}: speed {} m/s must be in [0.001, 2]", what, speed_m_s));
  if (!(step_m >= 1e-4 && step_m <= 0.05)) throw InputError(fmt::format("{}: step {} m must be in [0.0001, 0.05]", what, step_m));
}
}  // namespace

void DrawingSheet::validate() const {
  if (!(width_m > 0.0 && height_m > 0.0 && std::isfinite(width_m) && std::isfinite(height_m) && std::isfinite(centre_x) &&
        std::isfinite(centre_y)))
    throw InputError(fmt::format("drawing sheet: {} x {} m at ({}, {}) must have a positive size and a finite centre",
                                 width_m, height_m, centre_x, centre_y));
}

cv::Mat capture_ink(const Ink& ink, const DrawingSheet& sheet, int width_px, int height_px, double pen_width_m,
                    const cv::Scalar& bgr, const cv::Scalar& background) {
  sheet.validate();
  if (width_px < 1 || height_px < 1) throw InputError(fmt::format("capture: {}x{} px must be positive", width_px, height_px));
  cv::Mat image(height_px, width_px, CV_8UC3, background);
  const double sx = width_px / sheet.width_m, sy = height_px / sheet.height_m;
  constexpr int kShift = 4;  // sub-pixel coordinates
  auto px = [&](const Eigen::Vector3d& w) {
    const Eigen::Vector2d s = sheet.to_sheet(w.head<2>());
    return cv::Point(int(std::lround((s.x() * sx - 0.5) * (1 << kShift))),
                     int(std::lround(((sheet.height_m - s.y()) * sy - 0.5) * (1 << kShift))));
  };
  const int thickness = std::max(1, int(std::lround(pen_width_m * 0.5 * (sx + sy))));
  for (const auto& line : ink) {
    if (line.size() == 1) cv::circle(image, px(line[0]), (thickness << kShift) / 2, bgr, cv::FILLED, cv::LINE_AA, kShift);
    for (std::size_t k = 1; k < line.size(); ++k)
      cv::line(image, px(line[k - 1]), px(line[k]), bgr, thickness, cv::LINE_AA, kShift);
  }
  return image;
}

vision::SegmentationParams tabletop_segmentation(WorldKind world) {
  vision::SegmentationParams p;
  p.method = vision::SegmentationMethod::depth;
  p.kernel_percent = 0.5;
  p.min_area_px = 60;
  if (world == WorldKind::realistic) {
    p.depth.smoothing_px = 3;
    p.depth.inlier_m = 0.004;
    p.depth.min_height_m = 0.0025;
    p.depth.colour_outline_px = 4;
  }
  return p;
}

// ---- the world -----------------------------------------------------------------------------------------------

SimWorld::SimWorld(TabletopScene scene, ControlParams control)
    : scene_(std::move(scene)),
      control_(control),
      model_([&] {
        if (!scene_.arm) throw InputError("sim world: the scene has no arm (set \"arm\": true)");
        return Model::from_xml(scene_.mjcf());
      }()),
      data_(model_),
      arm_(model_) {
  control_.validate();
  bias_ = Eigen::VectorXd::Zero(Eigen::Index(arm_.dof()));
  // The camera as the robot is told it is: camera_height above the table at (0, camera_y), looking down turned
  // by camera_tilt_deg toward −y. The optical frame (x right, y down, z forward) is MuJoCo's camera frame (x
  // right, y up, looking along −z) with y and z flipped.
  nominal_.intrinsics = vision::PinholeIntrinsics::from_fovy(scene_.image_width, scene_.image_height, scene_.camera_fovy_deg);
  nominal_.robot_from_camera = Eigen::Isometry3d::Identity();
  nominal_.robot_from_camera.linear() =
      Eigen::AngleAxisd(-scene_.camera_tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  nominal_.robot_from_camera.translation() =
      Eigen::Vector3d(0.0, scene_.camera_y, scene_.table_height + scene_.camera_height);
  nominal_.encoder_offsets = Eigen::VectorXd::Zero(Eigen::Index(arm_.dof()));
  truth_ = nominal_;
  if (scene_.world == WorldKind::realistic) {
    // The camera as it is: elsewhere by the drawn errors, rendered a little wider than the true camera sees so
    // that the true intrinsics resample a frame without borders.
    const CalibrationErrors e =
        draw_calibration_errors(scene_.imperfections, scene_.image_width, scene_.image_height, int(arm_.dof()));
    truth_.intrinsics = e.true_intrinsics(nominal_.intrinsics);
    truth_.robot_from_camera = nominal_.robot_from_camera * e.camera_pose_error;
    truth_.encoder_offsets = e.encoder_offsets;
    mjModel* mm = model_.get();
    const int cam = model_.id(mjOBJ_CAMERA, "rgbd");
    const Eigen::Matrix3d mujoco_axes = truth_.robot_from_camera.linear() * Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    const Eigen::Quaterniond q(mujoco_axes);
    const Eigen::Vector3d p = truth_.robot_from_camera.translation();
    for (int k = 0; k < 3; ++k) mm->cam_pos[3 * cam + k] = p[k];
    mm->cam_quat[4 * cam] = q.w(), mm->cam_quat[4 * cam + 1] = q.x(), mm->cam_quat[4 * cam + 2] = q.y(),
                      mm->cam_quat[4 * cam + 3] = q.z();
    constexpr double kWider = 0.92;  // covers ±2 % focal length and ±2 % principal point with a margin
    const double f = std::min(truth_.intrinsics.fx, truth_.intrinsics.fy) * kWider;
    mm->cam_fovy[cam] = 2.0 * std::atan(0.5 * scene_.image_height / f) * 180.0 / M_PI;
    sensor_ = std::make_unique<SensorModel>(scene_.imperfections.depth, scene_.imperfections.color,
                                            derive_seed(scene_.imperfections.seed, "sensor"));
    bias_ = truth_.encoder_offsets;
    // The table top, varnished (its mirror spot loses depth readings): its plane in the true camera's frame.
    const Eigen::Isometry3d camera_from_robot = truth_.robot_from_camera.inverse();
    const Eigen::Vector3d n = camera_from_robot.linear() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d on = camera_from_robot * Eigen::Vector3d(0.0, 0.0, scene_.table_height);
    table_in_camera_ = Eigen::Vector4d(n.x(), n.y(), n.z(), -n.dot(on));
  }
  belief_ = nominal_;
  limits_ = JointLimits::of(arm_, control_.max_velocity_rad_s, control_.max_acceleration_rad_s2);
  const mjModel* m = model_.get();
  for (const char* j : {"j1", "j2", "j3", "j4", "j5"}) actuators_.push_back(model_.id(mjOBJ_ACTUATOR, j));
  const int base = model_.id(mjOBJ_BODY, "arm_base");
  arm_geom_.assign(std::size_t(m->ngeom), false);
  for (int g = 0; g < m->ngeom; ++g)
    for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b])
      if (b == base) arm_geom_[std::size_t(g)] = true;
  finger_geom_ = model_.id(mjOBJ_GEOM, "finger");
  finger_body_ = model_.id(mjOBJ_BODY, "link5");
  table_geom_ = model_.id(mjOBJ_GEOM, "table_top");
  // The arm's geometry, measured upright (q = 0): shoulder (j2), elbow (j3), wrist (j4) and the tip.
  {
    mjData* d = data_.get();
    mj_kinematics(m, d);
    auto body = [&](const char* name) {
      const mjtNum* x = d->xpos + 3 * model_.id(mjOBJ_BODY, name);
      return Eigen::Vector3d(x[0], x[1], x[2]);
    };
    shoulder_ = body("link2");
    const mjtNum* t = d->site_xpos + 3 * arm_.tip_site();
    upper_m_ = (body("link3") - shoulder_).norm();
    fore_m_ = (body("link4") - body("link3")).norm();
    hand_m_ = (Eigen::Vector3d(t[0], t[1], t[2]) - body("link4")).norm();
  }
  // Home: upright, commanded there, settled.
  const Eigen::VectorXd q = home();
  mjData* d = data_.get();
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    d->qpos[arm_.qpos_addresses()[i]] = q[Eigen::Index(i)] - bias_[Eigen::Index(i)];
    d->ctrl[actuators_[i]] = q[Eigen::Index(i)] - bias_[Eigen::Index(i)];
  }
  mj_forward(m, d);
  tip_site_ = arm_.tip_site();
  last_tip_ = tip();
  wait(0.2);
}

SimWorld::~SimWorld() = default;

void CarryParams::validate() const {
  if (!(clearance_m >= 0.005 && clearance_m <= 0.3))
    throw InputError(fmt::format("carry: clearance {} m must be in [0.005, 0.3]", clearance_m));
  check_motion("carry", speed_m_s, step_m);
  check_motion("carry (descent)", descent_speed_m_s, step_m);
  if (!(release_height_m >= 0.0 && release_height_m <= 0.02))
    throw InputError(fmt::format("carry: release height {} m must be in [0, 0.02]", release_height_m));
  if (!(settle_s >= 0.0 && settle_s <= 5.0)) throw InputError(fmt::format("carry: settle {} s must be in [0, 5]", settle_s));
  if (!(speed_scale > 0.0 && speed_scale <= 1.0))
    throw InputError(fmt::format("carry: speed scale {} must be in (0, 1]", speed_scale));
}

double SimWorld::mean_speed_since(double travel0_m, double t0_s) const {
  return time_s() > t0_s ? (tip_travel_m_ - travel0_m) / (time_s() - t0_s) : 0.0;
}

bool SimWorld::on_arm(int geom) const {
  return arm_geom_[std::size_t(geom)] || (held_body_ >= 0 && model_.get()->geom_bodyid[geom] == held_body_);
}

double SimWorld::time_s() const { return data_.get()->time; }

Eigen::VectorXd SimWorld::joints() const {
  Eigen::VectorXd q(Eigen::Index(arm_.dof()));
  for (std::size_t i = 0; i < arm_.dof(); ++i)
    q[Eigen::Index(i)] = data_.get()->qpos[arm_.qpos_addresses()[i]] + bias_[Eigen::Index(i)];
  return q;
}

Eigen::VectorXd SimWorld::posture() const { return joints().cwiseMax(limits_.lower).cwiseMin(limits_.upper); }

Eigen::Vector3d SimWorld::tip() const {
  const mjtNum* x = data_.get()->site_xpos + 3 * arm_.tip_site();
  return {x[0], x[1], x[2]};
}

Eigen::VectorXd SimWorld::home() const { return Eigen::VectorXd::Zero(Eigen::Index(arm_.dof())); }

SceneLines SimWorld::ink_lines() const {
  SceneLines lines;
  lines.polylines = &ink_;
  lines.rgba = {float(ink_bgr_[2] / 255.0), float(ink_bgr_[1] / 255.0), float(ink_bgr_[0] / 255.0), 1.0f};
  return lines;
}

const vision::Frame& SimWorld::render() {
  if (!camera_) camera_ = std::make_unique<OffscreenCamera>(model_, "rgbd", scene_.image_width, scene_.image_height);
  if (!sensor_) {
    camera_->render(model_, data_, frame_, ink_lines());
  } else {
    camera_->render(model_, data_, ideal_frame_, ink_lines());
    sensor_->apply(ideal_frame_, camera_->intrinsics(), truth_.intrinsics, frame_, table_in_camera_);
    frame_.source = ideal_frame_.source;
    frame_.timestamp_s = ideal_frame_.timestamp_s;
  }
  frame_.intrinsics = belief_.intrinsics;
  frame_.robot_from_camera = belief_.robot_from_camera;
  return frame_;
}

void SimWorld::set_calibration(const CameraCalibration& c) {
  c.intrinsics.validate();
  if (c.encoder_offsets.size() != 0 && c.encoder_offsets.size() != Eigen::Index(arm_.dof()))
    throw InputError(fmt::format("calibration: {} encoder offsets for an arm of {} joints", c.encoder_offsets.size(), arm_.dof()));
  belief_ = c;
  if (belief_.encoder_offsets.size() == 0) belief_.encoder_offsets = Eigen::VectorXd::Zero(Eigen::Index(arm_.dof()));
  bias_ = truth_.encoder_offsets - belief_.encoder_offsets;  // the arm stays put; its angles read corrected
}

int SimWorld::watch(std::function<void(SimWorld&)> callback, double hz) {
  if (!callback) throw InputError("watch: no callback");
  if (!(hz > 0.0 && hz <= 1.0 / model_.get()->opt.timestep))
    throw InputError(fmt::format("watch/record: rate {} Hz must be in (0, {}] (once per physics step at most)", hz,
                                 1.0 / model_.get()->opt.timestep));
  watchers_.push_back({next_watch_id_, std::move(callback), 1.0 / hz, time_s()});
  return next_watch_id_++;
}

void SimWorld::unwatch(int id) {
  std::erase_if(watchers_, [id](const Watcher& w) { return w.id == id; });
}

int SimWorld::record(std::function<void(const vision::Frame&)> sink, double fps) {
  if (!sink) throw InputError("record: no frame sink");
  return watch([sink = std::move(sink)](SimWorld& w) { sink(w.render()); }, fps);  // watch() checks the rate
}

void SimWorld::run_watchers() {
  // A callback may watch or unwatch (even itself): call a copy, and re-read the list after each call.
  for (std::size_t i = 0; i < watchers_.size(); ++i) {
    if (time_s() + 1e-9 < watchers_[i].next_s) continue;
    watchers_[i].next_s += watchers_[i].period_s;
    const auto callback = watchers_[i].callback;
    callback(*this);
  }
}

void SimWorld::set_marker(const std::string& name, const Eigen::Vector3d& position) {
  if (!position.allFinite()) throw InputError(fmt::format("marker '{}': the position is not finite", name));
  const mjModel* m = model_.get();
  const int body = model_.id(mjOBJ_BODY, name);
  const int mocap = m->body_mocapid[body];
  if (mocap < 0) throw InputError(fmt::format("'{}' is not a marker (a mocap body)", name));
  for (int k = 0; k < 3; ++k) data_.get()->mocap_pos[3 * mocap + k] = position[k];
  mj_forward(m, data_.get());
}

void SimWorld::set_color(const std::string& geom, const Eigen::Vector4d& rgba) {
  if (!((rgba.array() >= 0.0).all() && (rgba.array() <= 1.0).all()))
    throw InputError(fmt::format("colour of '{}': RGBA components must be in [0, 1]", geom));
  const int g = model_.id(mjOBJ_GEOM, geom);
  for (int k = 0; k < 4; ++k) model_.get()->geom_rgba[4 * g + k] = float(rgba[k]);
}

void SimWorld::place(const std::string& name, const Eigen::Vector3d& position, const Eigen::Vector4d& orientation) {
  if (!position.allFinite() || !orientation.allFinite() || orientation.norm() < 1e-9)
    throw InputError(fmt::format("place '{}': the pose is not finite (or the orientation is zero)", name));
  const mjModel* m = model_.get();
  const int body = model_.id(mjOBJ_BODY, name);
  const int joint = m->body_jntadr[body];
  if (joint < 0 || m->jnt_type[joint] != mjJNT_FREE)
    throw InputError(fmt::format("place: '{}' is not a free body (a movable box, or a free token)", name));
  mjData* d = data_.get();
  const Eigen::Vector4d q = orientation.normalized();
  for (int k = 0; k < 3; ++k) d->qpos[m->jnt_qposadr[joint] + k] = position[k];
  for (int k = 0; k < 4; ++k) d->qpos[m->jnt_qposadr[joint] + 3 + k] = q[k];
  for (int k = 0; k < 6; ++k) d->qvel[m->jnt_dofadr[joint] + k] = 0.0;
  mj_forward(m, d);
}

Eigen::Vector3d SimWorld::fingertip() const { return site_position("tip"); }

Eigen::Vector3d SimWorld::finger_axis() const {
  const mjtNum* r = data_.get()->xmat + 9 * finger_body_;  // row-major: the body's z axis is the third column
  return Eigen::Vector3d(r[2], r[5], r[8]).normalized();
}

bool SimWorld::hold_at_fingertip(const std::string& object, double half_height_m, std::string* why) {
  if (!(half_height_m > 0.0 && half_height_m < 0.1))
    throw InputError(fmt::format("hold '{}': half height {} m must be in (0, 0.1)", object, half_height_m));
  // The top face 0.5 mm into the finger's pad, so that the cup touches it.
  const Eigen::Vector3d centre = fingertip() + finger_axis() * (half_height_m - 0.0005);
  const mjtNum* fq = data_.get()->xquat + 4 * finger_body_;
  place(object, centre, Eigen::Vector4d(fq[0], fq[1], fq[2], fq[3]));
  return grip(object, why);
}

Eigen::Vector3d SimWorld::body_position(const std::string& name) const {
  const mjtNum* x = data_.get()->xpos + 3 * model_.id(mjOBJ_BODY, name);
  return {x[0], x[1], x[2]};
}

Eigen::Vector3d SimWorld::site_position(const std::string& name) const {
  const mjtNum* x = data_.get()->site_xpos + 3 * model_.id(mjOBJ_SITE, name);
  return {x[0], x[1], x[2]};
}

bool SimWorld::grip(const std::string& object, std::string* why) {
  const mjModel* m = model_.get();
  const int eq = mj_name2id(m, mjOBJ_EQUALITY, ("suction_" + object).c_str());
  const auto fail = [&](std::string message) {
    if (why) *why = std::move(message);
    return false;
  };
  if (eq < 0) return fail(fmt::format("'{}' is not an object the suction cup can hold (a movable box, or a free token)", object));
  const int body = m->eq_obj2id[eq];
  bool touching = false;
  for (int c = 0; c < data_.get()->ncon && !touching; ++c) {
    const mjContact& con = data_.get()->contact[c];
    const int b1 = m->geom_bodyid[con.geom1], b2 = m->geom_bodyid[con.geom2];
    touching = (con.geom1 == finger_geom_ && b2 == body) || (con.geom2 == finger_geom_ && b1 == body);
  }
  if (!touching) return fail(fmt::format("the finger does not touch '{}'", object));
  release();
  // The weld holds body2 at the pose it has now in body1's frame: anchor 0, relpose = (R1ᵀ(x2 − x1), q1⁻¹q2).
  const mjData* d = data_.get();
  mjtNum* e = model_.get()->eq_data + mjNEQDATA * eq;
  mjtNum dx[3], q1inv[4], rel[4];
  for (int k = 0; k < 3; ++k) e[k] = 0.0, dx[k] = d->xpos[3 * body + k] - d->xpos[3 * finger_body_ + k];
  mju_rotVecMatT(e + 3, dx, d->xmat + 9 * finger_body_);
  mju_negQuat(q1inv, d->xquat + 4 * finger_body_);
  mju_mulQuat(rel, q1inv, d->xquat + 4 * body);
  for (int k = 0; k < 4; ++k) e[6 + k] = rel[k];
  e[10] = 1.0;  // torque scale
  model_.get()->eq_active[eq] = 1;
  suction_eq_ = eq;
  held_body_ = body;
  holding_ = object;
  dropped_.clear();
  return true;
}

void SimWorld::release() {
  if (suction_eq_ >= 0) model_.get()->eq_active[suction_eq_] = 0;
  suction_eq_ = -1;
  held_body_ = -1;
  holding_.clear();
}

double SimWorld::suction_force() const {
  const mjData* d = data_.get();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int row = 0;
  for (int i = 0; i < d->nefc && row < 3; ++i)
    if (d->efc_type[i] == mjCNSTR_EQUALITY && d->efc_id[i] == suction_eq_) f[row++] = d->efc_force[i];
  return f.norm();
}

void SimWorld::reset(const Eigen::VectorXd& q) {
  if (q.size() != Eigen::Index(arm_.dof()) || !q.allFinite())
    throw InputError(fmt::format("reset: {} joint angles for an arm of {} joints (all finite)", q.size(), arm_.dof()));
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  release();
  dropped_.clear();
  mj_resetData(m, d);
  const Eigen::VectorXd c = q.cwiseMax(limits_.lower).cwiseMin(limits_.upper) - bias_;
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    d->qpos[arm_.qpos_addresses()[i]] = c[Eigen::Index(i)];
    d->ctrl[actuators_[i]] = c[Eigen::Index(i)];
  }
  mj_forward(m, d);
  for (auto& w : watchers_) w.next_s = 0.0;
  if (sensor_) sensor_->restart();
  contact_log_.clear();
  touching_.clear();
  last_tip_ = tip();
  odometer_.clear();
  odometer_head_ = 0;
}

void SimWorld::step(const Eigen::VectorXd& command, const Eigen::VectorXd& command_velocity) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  const double before = d->time;
  mj_step1(m, d);
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    const int dof = arm_.dof_addresses()[i];
    d->ctrl[actuators_[i]] = command[Eigen::Index(i)] - bias_[Eigen::Index(i)];
    // Feed-forward: gravity and Coriolis (MuJoCo's bias force) and the joint damping at the commanded speed.
    d->qfrc_applied[dof] = d->qfrc_bias[dof] + m->dof_damping[dof] * command_velocity[Eigen::Index(i)];
  }
  mj_step2(m, d);
  if (d->time <= before)
    throw SimulationError(fmt::format("the simulation became unstable at t = {:.3f} s and MuJoCo reset it", before));
  // The fingertip's odometer, and the contacts the arm (or what it holds) began this step.
  const mjtNum* tip_at = d->site_xpos + 3 * tip_site_;
  const Eigen::Vector3d tip_now(tip_at[0], tip_at[1], tip_at[2]);
  tip_travel_m_ += (tip_now - last_tip_).norm();
  last_tip_ = tip_now;
  if (odometer_.empty()) odometer_.assign(std::size_t(std::ceil(0.5 / m->opt.timestep)) + 1, {d->time, tip_travel_m_});
  odometer_[odometer_head_] = {d->time, tip_travel_m_};  // overwrites the oldest
  odometer_head_ = (odometer_head_ + 1) % odometer_.size();
  if (d->ncon > 0 || !touching_.empty()) {
    touching_before_.swap(touching_);  // both buffers keep their capacity: no allocation in the loop
    touching_.clear();
    for (int c = 0; c < d->ncon; ++c) {
      const mjContact& con = d->contact[c];
      const bool a1 = on_arm(con.geom1), a2 = on_arm(con.geom2);
      if (a1 == a2) continue;
      const std::pair<int, int> pair{a1 ? con.geom1 : con.geom2, a1 ? con.geom2 : con.geom1};
      if (std::find(touching_.begin(), touching_.end(), pair) != touching_.end()) continue;
      touching_.push_back(pair);
      if (std::find(touching_before_.begin(), touching_before_.end(), pair) != touching_before_.end()) continue;
      const char* an = mj_id2name(m, mjOBJ_GEOM, pair.first);
      const char* on = mj_id2name(m, mjOBJ_GEOM, pair.second);
      // A long run (rollouts without a reset) keeps the latest contacts.
      if (contact_log_.size() >= 20000) contact_log_.erase(contact_log_.begin(), contact_log_.begin() + 10000);
      const auto& [t_then, travel_then] = odometer_[odometer_head_];  // the oldest sample
      const double speed = d->time > t_then ? (tip_travel_m_ - travel_then) / (d->time - t_then) : 0.0;
      contact_log_.push_back(Contact{an ? an : fmt::format("geom {}", pair.first), on ? on : fmt::format("geom {}", pair.second),
                                     Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]), d->time, speed});
    }
  }
  // The suction cup lets go of a load it cannot hold.
  if (suction_eq_ >= 0 && suction_force() > scene_.gripper.max_force_n) {
    const std::string slipped = holding_;
    release();
    dropped_ = slipped;
  }
  if (drawing_) {
    // The pen's trace: where the fingertip touches the table (a contact), or all but touches it (within
    // kInkGap, a felt tip's give), so a bouncing pen still draws a line.
    constexpr double kInkGap = 0.0005;  // [m]
    std::optional<Eigen::Vector3d> at;
    for (int c = 0; c < d->ncon && !at; ++c) {
      const mjContact& con = d->contact[c];
      if ((con.geom1 == finger_geom_ && con.geom2 == table_geom_) || (con.geom2 == finger_geom_ && con.geom1 == table_geom_))
        at = Eigen::Vector3d(con.pos[0], con.pos[1], scene_.table_height);
    }
    const Eigen::Vector3d t = tip();
    if (!at && t.z() <= scene_.table_height + kInkGap) at = Eigen::Vector3d(t.x(), t.y(), scene_.table_height);
    if (at) {
      at->z() += 0.0005;  // the ink lies on the paper
      if (!pen_down_) ink_.emplace_back();
      if (ink_.back().empty() || (ink_.back().back() - *at).norm() > 2e-4) ink_.back().push_back(*at);
    }
    pen_down_ = at.has_value();
  }
  run_watchers();
}

void SimWorld::wait(double seconds) {
  const Eigen::VectorXd hold = [&] {
    Eigen::VectorXd q(Eigen::Index(actuators_.size()));
    for (std::size_t i = 0; i < actuators_.size(); ++i) q[Eigen::Index(i)] = data_.get()->ctrl[actuators_[i]] + bias_[Eigen::Index(i)];
    return q;
  }();
  if (!(seconds >= 0.0 && seconds <= 3600.0)) throw InputError(fmt::format("wait: {} s must be in [0, 3600]", seconds));
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(hold.size());
  const double end = time_s() + seconds;
  while (time_s() < end) step(hold, zero);
}

std::vector<std::pair<int, int>> SimWorld::arm_contact_pairs() const {
  std::vector<std::pair<int, int>> pairs;
  const mjData* d = data_.get();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const bool a1 = on_arm(con.geom1), a2 = on_arm(con.geom2);
    if (a1 != a2) pairs.emplace_back(a1 ? con.geom1 : con.geom2, a1 ? con.geom2 : con.geom1);
  }
  return pairs;
}

std::vector<std::pair<std::string, std::string>> SimWorld::arm_contacts() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& [a, o] : arm_contact_pairs()) {
    const char* an = mj_id2name(model_.get(), mjOBJ_GEOM, a);
    const char* on = mj_id2name(model_.get(), mjOBJ_GEOM, o);
    out.emplace_back(an ? an : "?", on ? on : "?");
  }
  return out;
}

std::optional<Contact> SimWorld::arm_contact(const std::vector<std::pair<int, int>>& ignore) const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    const bool a1 = on_arm(con.geom1), a2 = on_arm(con.geom2);
    if (a1 == a2) continue;  // arm-arm (or neither); what the cup holds counts as the arm
    const int arm_g = a1 ? con.geom1 : con.geom2, other = a1 ? con.geom2 : con.geom1;
    if (std::find(ignore.begin(), ignore.end(), std::pair{arm_g, other}) != ignore.end()) continue;
    Contact out;
    const char* an = mj_id2name(m, mjOBJ_GEOM, arm_g);
    const char* on = mj_id2name(m, mjOBJ_GEOM, other);
    out.arm_geom = an ? an : fmt::format("geom {}", arm_g);
    out.geom = on ? on : fmt::format("geom {}", other);
    out.position = Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]);
    out.time_s = d->time;
    return out;
  }
  return std::nullopt;
}

MotionResult SimWorld::execute(const JointTrajectory& trajectory, bool stop_on_contact) {
  return execute(trajectory, stop_on_contact, {});
}

MotionResult SimWorld::execute(const JointTrajectory& trajectory, bool stop_on_contact,
                               std::vector<std::pair<int, int>> ignore) {
  if (trajectory.empty()) throw InputError("execute: the trajectory is empty");
  if (const std::string v = trajectory.violation(limits_); !v.empty())
    throw InputError("execute: the trajectory leaves the arm's limits: " + v);
  if (const double gap = (trajectory.points().front() - posture()).cwiseAbs().maxCoeff(); gap > 0.05)
    throw InputError(fmt::format("execute: the trajectory starts {:.3f} rad away from the arm's posture (at most 0.05)", gap));
  // Contacts the arm already has when it starts (e.g. resting where a touch stopped it) do not stop it.
  for (const auto& p : arm_contact_pairs()) ignore.push_back(p);
  MotionResult r;
  const double start = time_s(), t0 = trajectory.times().front();
  const double dt = model_.get()->opt.timestep;
  Eigen::VectorXd q, q_next, v;  // reused every step: the control loop does not allocate
  const std::vector<int>& qpos = arm_.qpos_addresses();
  while (true) {
    const double t = time_s() - start;
    const bool moving = t <= trajectory.duration();
    trajectory.at(t0 + t, q);
    if (moving) {
      trajectory.at(t0 + t + dt, q_next);
      v = (q_next - q) / dt;
    } else {
      v.setZero(q.size());
    }
    step(q, v);
    double err = 0.0;
    for (std::size_t i = 0; i < qpos.size(); ++i) err = std::max(err, std::abs(data_.get()->qpos[qpos[i]] + bias_[Eigen::Index(i)] - q[Eigen::Index(i)]));
    if (moving) r.max_tracking_error_rad = std::max(r.max_tracking_error_rad, err);
    if (stop_on_contact) {
      if (auto c = arm_contact(ignore)) {
        r.status = MotionStatus::contact;
        r.first_contact = c;
        // Hold where the arm is now.
        const Eigen::VectorXd here = joints();
        for (std::size_t i = 0; i < actuators_.size(); ++i)
          data_.get()->ctrl[actuators_[i]] = here[Eigen::Index(i)] - bias_[Eigen::Index(i)];
        break;
      }
    }
    if (!moving) {
      if (err < control_.settle_tolerance_rad) break;
      if (t > trajectory.duration() + control_.settle_timeout_s) {
        r.status = MotionStatus::not_settled;
        break;
      }
    }
  }
  r.duration_s = time_s() - start;
  return r;
}

MotionResult SimWorld::move_to(const Eigen::VectorXd& q, bool stop_on_contact) { return move_to(q, stop_on_contact, 1.0); }

MotionResult SimWorld::move_to(const Eigen::VectorXd& q, bool stop_on_contact, double speed_scale) {
  // The measured posture may sit a hair past a limit the arm is resting against (MuJoCo's limits are soft).
  const Eigen::VectorXd from = posture();
  if (speed_scale >= 1.0) return execute(plan_point_to_point(from, q, limits_), stop_on_contact);
  JointLimits slow = limits_;
  slow.max_velocity *= speed_scale;
  slow.max_acceleration *= speed_scale * speed_scale;
  return execute(plan_point_to_point(from, q, slow), stop_on_contact);
}

std::optional<Eigen::VectorXd> SimWorld::solve(const IkTarget& target, const Eigen::VectorXd& from, std::string* why) const {
  // From the current posture first (the nearest solution), then from the arm's closed-form solution (elbow up,
  // then down), which gradient steps from the upright home's singularity often cannot reach.
  IkResult r = arm_.solve(model_, target, from, control_.ik);
  if (r.status == IkStatus::converged) return r.q;
  for (const bool elbow_up : {true, false}) {
    const auto seed = closed_form(target, elbow_up);
    if (!seed) continue;
    const IkResult again = arm_.solve(model_, target, *seed, control_.ik);
    if (again.status == IkStatus::converged) return again.q;
    if (again.residual_m < r.residual_m) r = again;
  }
  if (why)
    *why = fmt::format("no posture puts the fingertip at ({:.3f}, {:.3f}, {:.3f}) m{}: the closest is {:.1f} mm away{}",
                       target.position.x(), target.position.y(), target.position.z(),
                       target.axis ? " with the finger along the asked axis" : "", 1000.0 * r.residual_m,
                       target.axis ? fmt::format(", {:.1f}° off the axis", r.axis_error_deg) : std::string());
  return std::nullopt;
}

std::optional<Eigen::VectorXd> SimWorld::closed_form(const IkTarget& target, bool elbow_up) const {
  // j1 turns the arm's plane (the y-z plane at j1 = 0) toward the target; j2..j4 pitch within it: a link at
  // cumulative pitch θ points (forward, up) = (−sin θ, cos θ). The hand (wrist to tip) follows the target axis
  // (projected on the plane), or points down without one.
  const Eigen::Vector3d rel = target.position - shoulder_;
  const double j1 = std::atan2(-rel.x(), rel.y());
  const Eigen::Vector2d forward_dir(-std::sin(j1), std::cos(j1));
  Eigen::Vector3d axis = target.axis ? target.axis->normalized() : Eigen::Vector3d(0, 0, -1);
  const double a_f = axis.head<2>().dot(forward_dir), a_u = axis.z();
  if (std::hypot(a_f, a_u) < 1e-6) return std::nullopt;
  const double pitch_hand = -std::atan2(a_f, a_u);
  const double f = rel.head<2>().dot(forward_dir) - hand_m_ * (-std::sin(pitch_hand));
  const double u = rel.z() - hand_m_ * std::cos(pitch_hand);
  const double d = std::hypot(f, u);
  if (d > upper_m_ + fore_m_ || d < std::abs(upper_m_ - fore_m_) || d < 1e-9) return std::nullopt;
  const double pitch_wrist = -std::atan2(f, u);
  const double alpha = std::acos(std::clamp((upper_m_ * upper_m_ + d * d - fore_m_ * fore_m_) / (2 * upper_m_ * d), -1.0, 1.0));
  // Elbow up: the upper arm turned back toward the vertical (a pitch nearer 0 than the wrist's direction).
  const double j2 = pitch_wrist + ((pitch_wrist < 0) == elbow_up ? alpha : -alpha);
  const Eigen::Vector2d elbow(-upper_m_ * std::sin(j2), upper_m_ * std::cos(j2));
  const double pitch_fore = -std::atan2(f - elbow.x(), u - elbow.y());
  Eigen::VectorXd q(5);
  q << j1, j2, pitch_fore - j2, pitch_hand - pitch_fore, 0.0;
  for (Eigen::Index i = 0; i < 5; ++i) q[i] = std::remainder(q[i], 2 * M_PI);
  q = q.cwiseMax(arm_.lower()).cwiseMin(arm_.upper());
  return q;
}

std::optional<std::vector<Eigen::VectorXd>> SimWorld::line(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                                           const Eigen::Vector3d& axis, double step_m, Eigen::VectorXd q,
                                                           std::string* why) const {
  const int steps = std::max(1, int(std::ceil((to - from).norm() / step_m)));
  std::vector<Eigen::VectorXd> path{q};
  for (int k = 1; k <= steps; ++k) {
    const auto next = solve({from + (to - from) * (double(k) / steps), axis}, q, why);
    if (!next) return std::nullopt;
    q = *next;
    path.push_back(q);
  }
  return path;
}

MotionResult SimWorld::follow(const std::vector<Eigen::VectorXd>& path, double speed_m_s, double step_m,
                              bool stop_on_contact, const std::vector<std::pair<int, int>>& ignore) {
  const std::vector<double> seg(path.size() - 1, step_m / speed_m_s);
  return execute(plan_through(path, limits_, seg), stop_on_contact, ignore);
}

TouchResult SimWorld::touch(const Eigen::Vector3d& position, const TouchParams& p) {
  if (!position.allFinite()) throw InputError("touch: the target position is not finite");
  if (!(p.approach_height_m > 0.005 && p.approach_height_m <= 0.5 && p.overshoot_m >= 0 && p.overshoot_m <= 0.1))
    throw InputError(fmt::format("touch: approach {} m must be in (0.005, 0.5] and overshoot {} m in [0, 0.1]",
                                 p.approach_height_m, p.overshoot_m));
  check_motion("touch", p.descent_speed_m_s, p.step_m);
  if (!(p.approach_speed_scale > 0.0 && p.approach_speed_scale <= 1.0))
    throw InputError(fmt::format("touch: approach speed scale {} must be in (0, 1]", p.approach_speed_scale));
  const double travel0 = tip_travel_m_, t0 = time_s();
  auto speed = [&] { return mean_speed_since(travel0, t0); };
  TouchResult r;
  r.target = position;
  const Eigen::Vector3d down(0, 0, -1), above = position + Eigen::Vector3d(0, 0, p.approach_height_m),
                        below = position - Eigen::Vector3d(0, 0, p.overshoot_m);
  // Plan everything before moving, so an unreachable target leaves the arm where it was.
  const auto q_above = solve({above, down}, posture(), &r.message);
  if (!q_above) return r;
  const auto descent = line(above, below, down, p.step_m, *q_above, &r.message);
  if (!descent) return r;
  MotionResult approach = move_to(*q_above, true, p.approach_speed_scale);
  if (approach.status == MotionStatus::contact) {
    r.status = ActionStatus::blocked;
    r.contact = approach.first_contact;
    r.message = fmt::format("the {} hit '{}' on the way above the target", r.contact->arm_geom, r.contact->geom);
    r.mean_speed_m_s = speed();
    return r;
  }
  const MotionResult down_r = follow(*descent, p.descent_speed_m_s, p.step_m, true);
  r.mean_speed_m_s = speed();
  if (down_r.status == MotionStatus::contact) {
    r.contact = down_r.first_contact;
    r.status = r.contact->arm_geom == "finger" ? ActionStatus::done : ActionStatus::blocked;
    r.miss_m = (r.contact->position - position).head<2>().norm();
    if (r.status == ActionStatus::blocked)
      r.message = fmt::format("the {} hit '{}' before the fingertip reached the target", r.contact->arm_geom, r.contact->geom);
  } else {
    r.status = ActionStatus::no_contact;
    r.message = fmt::format("the fingertip went {:.0f} mm below the target and touched nothing", 1000.0 * p.overshoot_m);
  }
  if (p.retract) {
    wait(0.1);
    if (const auto up = line(tip(), above, down, p.step_m, posture(), nullptr)) follow(*up, 2 * p.descent_speed_m_s, p.step_m, false);
  }
  return r;
}

struct SimWorld::Route {
  std::vector<Eigen::VectorXd> up, across, down;
};

struct SimWorld::Pickup {
  Route way;                                            // from the grip to the fingertip's goal
  Eigen::Vector3d picked_at = Eigen::Vector3d::Zero();  // where the fingertip gripped [m]
  double carry_z = 0.0;                                 // the fingertip's height on the way [m]
};

std::optional<SimWorld::Route> SimWorld::route(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double carry_z,
                                               double step_m, std::string* why) const {
  const Eigen::Vector3d down(0, 0, -1), lifted(from.x(), from.y(), carry_z), over(to.x(), to.y(), carry_z);
  auto up = line(from, lifted, down, step_m, posture(), why);
  auto across = up ? line(lifted, over, down, step_m, up->back(), why) : std::nullopt;
  auto onto = across ? line(over, to, down, step_m, across->back(), why) : std::nullopt;
  if (!onto) return std::nullopt;
  return Route{std::move(*up), std::move(*across), std::move(*onto)};
}

void SimWorld::follow(const Route& r, double speed_m_s, double down_speed_m_s, double step_m) {
  follow(r.up, speed_m_s, step_m, false);
  follow(r.across, speed_m_s, step_m, false);
  follow(r.down, down_speed_m_s, step_m, false);
}

void SimWorld::rise(double height_m, double speed_m_s, double step_m) {
  if (const auto up = line(tip(), tip() + Eigen::Vector3d(0, 0, height_m), Eigen::Vector3d(0, 0, -1), step_m, posture(), nullptr))
    follow(*up, speed_m_s, step_m, false);
}

std::optional<SimWorld::Pickup> SimWorld::pick(const Eigen::Vector3d& top, const Eigen::Vector3d& to, const CarryParams& p,
                                               double below_m, std::string& message, std::string& object,
                                               ActionStatus& status) {
  const Eigen::Vector3d down(0, 0, -1);
  status = ActionStatus::unreachable;
  // The goal must be reachable before anything is taken.
  if (!solve({to, down}, posture(), &message)) return std::nullopt;
  TouchParams tp;
  tp.retract = false;
  tp.descent_speed_m_s = std::max(1e-3, p.descent_speed_m_s * p.speed_scale);
  tp.approach_speed_scale = p.speed_scale;
  const TouchResult t = touch(top, tp);
  const bool table = t.status == ActionStatus::done && t.contact->geom == "table_top";
  if (t.status != ActionStatus::done || table) {
    status = t.status == ActionStatus::done ? ActionStatus::no_contact : t.status;
    message = t.status == ActionStatus::no_contact || table ? "the finger found nothing to pick up there" : t.message;
    if (table) rise(p.clearance_m, p.speed_m_s * p.speed_scale, p.step_m);
    return std::nullopt;
  }
  const int geom = mj_name2id(model_.get(), mjOBJ_GEOM, t.contact->geom.c_str());
  const int body = geom >= 0 ? model_.get()->geom_bodyid[geom] : -1;
  const char* name = body >= 0 ? mj_id2name(model_.get(), mjOBJ_BODY, body) : nullptr;
  std::string why;
  if (!name || !grip(name, &why)) {
    status = ActionStatus::blocked;
    message = fmt::format("the suction cup could not take '{}': {}", t.contact->geom, name ? why : "it is no body");
    rise(p.clearance_m, p.speed_m_s * p.speed_scale, p.step_m);
    return std::nullopt;
  }
  object = name;
  Pickup k;
  k.picked_at = tip();
  k.carry_z = std::max(k.picked_at.z(), to.z()) + p.clearance_m;
  auto way = route(k.picked_at, to - Eigen::Vector3d(0, 0, below_m), k.carry_z, p.step_m, &message);
  if (!way) {
    release();
    status = ActionStatus::unreachable;
    return std::nullopt;
  }
  k.way = std::move(*way);
  return k;
}

CarryResult SimWorld::carry(const Eigen::Vector3d& top, const Eigen::Vector3d& goal_top, const CarryParams& p) {
  p.validate();
  if (!top.allFinite() || !goal_top.allFinite()) throw InputError("carry: a position is not finite");
  const double travel0 = tip_travel_m_, t0 = time_s();
  CarryResult r;
  const Eigen::Vector3d to = goal_top + Eigen::Vector3d(0, 0, p.release_height_m);
  auto k = pick(top, to, p, 0.0, r.message, r.object, r.status);
  if (k) {
    const double v = p.speed_m_s * p.speed_scale, down_v = std::max(1e-3, p.descent_speed_m_s * p.speed_scale);
    follow(k->way, v, down_v, p.step_m);
    release();
    wait(p.settle_s);
    rise(k->carry_z - tip().z(), v, p.step_m);
    r.status = ActionStatus::done;
  } else {
    r.object.clear();
  }
  r.duration_s = time_s() - t0;
  r.mean_speed_m_s = mean_speed_since(travel0, t0);
  return r;
}

TouchResult SimWorld::touch_with(const Eigen::Vector3d& held_top, const Eigen::Vector3d& target_top, const CarryParams& p) {
  p.validate();
  if (!held_top.allFinite() || !target_top.allFinite()) throw InputError("touch with: a position is not finite");
  const double travel0 = tip_travel_m_, t0 = time_s();
  TouchResult r;
  r.target = target_top;
  std::string object;
  // Down onto the target until what the cup holds meets something: at most 2 cm below its top.
  auto k = pick(held_top, target_top, p, 0.02, r.message, object, r.status);
  if (!k) return r;
  const double v = p.speed_m_s * p.speed_scale, down_v = std::max(1e-3, p.descent_speed_m_s * p.speed_scale);
  follow(k->way.up, v, p.step_m, false);
  follow(k->way.across, v, p.step_m, false);
  const MotionResult m = follow(k->way.down, down_v, p.step_m, true);
  r.mean_speed_m_s = mean_speed_since(travel0, t0);
  if (m.status == MotionStatus::contact) {
    r.contact = m.first_contact;
    r.status = r.contact->arm_geom == object ? ActionStatus::done : ActionStatus::blocked;
    r.miss_m = (r.contact->position - target_top).head<2>().norm();
    if (r.status == ActionStatus::blocked)
      r.message = fmt::format("the {} hit '{}' before '{}' met the target", r.contact->arm_geom, r.contact->geom, object);
  } else {
    r.status = ActionStatus::no_contact;
    r.message = fmt::format("'{}' went 2 cm below the target and touched nothing", object);
  }
  // And back where it was.
  if (const auto back = route(tip(), k->picked_at + Eigen::Vector3d(0, 0, p.release_height_m), k->carry_z, p.step_m, nullptr))
    follow(*back, v, down_v, p.step_m);
  release();
  wait(p.settle_s);
  rise(p.clearance_m, v, p.step_m);
  return r;
}

PointResult SimWorld::point(const Eigen::Vector3d& position, const PointParams& p) {
  if (!position.allFinite()) throw InputError("point: the target position is not finite");
  if (!(p.standoff_m > 0.0 && p.standoff_m <= 1.0))
    throw InputError(fmt::format("point: standoff_m = {} must be in (0, 1]", p.standoff_m));
  PointResult r;
  r.target = position;
  const mjtNum* s = data_.get()->xpos + 3 * model_.id(mjOBJ_BODY, "link2");
  const Eigen::Vector3d shoulder(s[0], s[1], s[2]);
  Eigen::Vector3d u = position - shoulder;
  if (u.norm() <= p.standoff_m + 0.05) {
    r.message = fmt::format("the target is {:.0f} mm from the shoulder, too close to point at", 1000.0 * u.norm());
    return r;
  }
  u.normalize();
  // Aim along the line from the shoulder when the arm can; a target near the shoulder would fold the arm on
  // itself, so then tilt the aim within the arm's plane (the plane of the base axis and the target), nearest
  // first, until a posture exists.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ().cross(u);
  normal = normal.norm() > 1e-6 ? normal.normalized() : Eigen::Vector3d::UnitX();  // straight above or below
  std::optional<Eigen::VectorXd> q;
  for (int k = 0; k <= 12 && !q; ++k) {
    const double angle = (k % 2 ? 1.0 : -1.0) * ((k + 1) / 2) * 7.5 * M_PI / 180.0;  // 0, +7.5°, −7.5°, ...
    const Eigen::Vector3d aim = Eigen::AngleAxisd(angle, normal) * u;
    q = solve({position - p.standoff_m * aim, aim}, posture(), k == 0 ? &r.message : nullptr);
  }
  if (!q) return r;
  r.message.clear();
  const MotionResult m = move_to(*q, true);
  r.tip = tip();
  const mjtNum* x = data_.get()->site_xmat + 9 * arm_.tip_site();
  r.axis = Eigen::Vector3d(x[2], x[5], x[8]);
  r.pointed = r.tip + p.standoff_m * r.axis;
  const Eigen::Vector3d w = position - r.tip;
  r.miss_m = (w - w.dot(r.axis) * r.axis).norm();
  if (m.status == MotionStatus::contact) {
    r.status = ActionStatus::blocked;
    r.message = fmt::format("the {} hit '{}' on the way", m.first_contact->arm_geom, m.first_contact->geom);
  } else {
    r.status = ActionStatus::done;
  }
  return r;
}

DrawResult SimWorld::draw(const std::vector<std::vector<Eigen::Vector2d>>& strokes, const DrawingSheet& sheet,
                          const DrawParams& p) {
  sheet.validate();
  if (!(p.pen_up_m > 0.002 && p.pen_up_m <= 0.3 && p.press_m >= 0 && p.press_m <= 0.01))
    throw InputError(fmt::format("draw: pen_up {} m must be in (0.002, 0.3] and press {} m in [0, 0.01]", p.pen_up_m,
                                 p.press_m));
  check_motion("draw", p.speed_m_s, p.step_m);
  DrawResult r;
  const Eigen::Vector3d down(0, 0, -1);
  const double z_paper = scene_.table_height, z_pen = z_paper - p.press_m, z_up = z_paper + p.pen_up_m;
  auto world = [&](const Eigen::Vector2d& s, double z) {
    const Eigen::Vector2d w = sheet.to_world(s);
    return Eigen::Vector3d(w.x(), w.y(), z);
  };
  for (const auto& stroke : strokes)
    for (const auto& pt : stroke)
      if (!pt.allFinite() || pt.x() < -1e-9 || pt.y() < -1e-9 || pt.x() > sheet.width_m + 1e-9 || pt.y() > sheet.height_m + 1e-9)
        throw InputError(fmt::format("draw: stroke point ({}, {}) m lies off the {} x {} m sheet", pt.x(), pt.y(),
                                     sheet.width_m, sheet.height_m));
  // Plan every stroke first (pen up above its start, down, along, up), so an unreachable drawing does not start.
  struct Planned {
    Eigen::VectorXd above;
    std::vector<Eigen::VectorXd> down, along, up;
  };
  std::vector<Planned> plans;
  Eigen::VectorXd q = posture();
  for (const auto& stroke : strokes) {
    if (stroke.empty()) continue;
    Planned pl;
    const auto above = solve({world(stroke.front(), z_up), down}, q, &r.message);
    if (!above) return r;
    pl.above = *above;
    auto d = line(world(stroke.front(), z_up), world(stroke.front(), z_pen), down, p.step_m, *above, &r.message);
    if (!d) return r;
    pl.down = *d;
    std::vector<Eigen::VectorXd> along{pl.down.back()};
    for (std::size_t k = 1; k < stroke.size(); ++k) {
      auto seg = line(world(stroke[k - 1], z_pen), world(stroke[k], z_pen), down, p.step_m, along.back(), &r.message);
      if (!seg) return r;
      along.insert(along.end(), seg->begin() + 1, seg->end());
    }
    pl.along = along;
    auto u = line(world(stroke.back(), z_pen), world(stroke.back(), z_up), down, p.step_m, along.back(), &r.message);
    if (!u) return r;
    pl.up = *u;
    q = pl.up.back();
    plans.push_back(std::move(pl));
  }
  const double start = time_s();
  // The trace goes straight into ink_ (so cameras and viewers show it as it is drawn); the guard ends the
  // drawing whatever happens, keeping the ink drawn so far.
  const std::size_t first_line = ink_.size();
  struct Guard {
    SimWorld& w;
    ~Guard() {
      w.drawing_ = false;
      w.pen_down_ = false;
    }
  } guard{*this};
  drawing_ = true;
  pen_down_ = false;
  // While the pen is down only the fingertip on the table is expected; anything else blocks the drawing.
  const std::vector<std::pair<int, int>> paper{{finger_geom_, table_geom_}};
  auto blocked = [&](const MotionResult& m, const char* where) {
    if (m.status != MotionStatus::contact) return false;
    r.status = ActionStatus::blocked;
    r.message = fmt::format("the {} hit '{}' {}", m.first_contact->arm_geom, m.first_contact->geom, where);
    return true;
  };
  r.status = ActionStatus::done;
  for (const Planned& pl : plans) {
    if (blocked(move_to(pl.above, true), "on the way to the sheet")) break;
    if (blocked(follow(pl.down, p.speed_m_s, p.step_m, true, paper), "while the pen went down")) break;
    if (blocked(follow(pl.along, p.speed_m_s, p.step_m, true, paper), "while drawing")) break;
    if (blocked(follow(pl.up, p.speed_m_s, p.step_m, true, paper), "while the pen went up")) break;
  }
  r.ink.assign(ink_.begin() + std::ptrdiff_t(first_line), ink_.end());
  r.duration_s = time_s() - start;
  return r;
}

}  // namespace ris::sim
