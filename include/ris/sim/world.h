// The simulated robot in its world: the tabletop scene in MuJoCo, the arm under joint-space control, the RGB-D
// camera, and the actions the robot performs with its finger: touch, point and draw.
//
// Control: each physics step the position servos get the trajectory's joint angles; the controller adds
// gravity compensation (MuJoCo's bias forces on the arm's joints) and the damping of the commanded velocity as
// feed-forward torques, so the arm tracks slow motions without sagging or lagging. Physics is stepped with
// mj_step1 / mj_step2 so the feed-forward uses the current state.
//
// Frames: world = robot base frame, metres, z up (tabletop_scene.h). Contacts are reported by MuJoCo geom name.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/sim/arm.h"
#include "ris/sim/mujoco.h"
#include "ris/sim/imperfections.h"
#include "ris/sim/offscreen_camera.h"
#include "ris/sim/sensor_model.h"
#include "ris/sim/tabletop_scene.h"
#include "ris/sim/trajectory.h"
#include "ris/vision/frame.h"
#include "ris/vision/image_segmentation.h"

namespace ris::sim {


struct ControlParams {
  double max_velocity_rad_s = 1.5;      ///< Joint speed limit of every planned motion [rad/s].
  double max_acceleration_rad_s2 = 4.0; ///< Joint acceleration limit of point-to-point motions [rad/s²].
  double settle_tolerance_rad = 1e-3;   ///< A motion has settled when every joint is this close to its goal.
  double settle_timeout_s = 1.5;        ///< A motion not settled this long after the trajectory's end [s] stops
                                        ///< as not_settled (e.g. pressing on something).
  IkParams ik;
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("max_velocity_rad_s", max_velocity_rad_s)("max_acceleration_rad_s2", max_acceleration_rad_s2)(
        "settle_tolerance_rad", settle_tolerance_rad)("settle_timeout_s", settle_timeout_s)("ik", ik);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ControlParams from_json(const nlohmann::json& j, const std::string& path = "control") {
    return config::from_json<ControlParams>(j, path);
  }
};

/// One contact between the arm and something else.
struct Contact {
  std::string arm_geom;            ///< The arm's geom ("finger" for the fingertip).
  std::string geom;                ///< What it touched: a token's, box's or marker's name, "table_top", ...
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< Contact point, world frame [m].
  double time_s = 0.0;             ///< Simulation time [s].
  /// The fingertip's mean speed over the half second before the contact [m/s] (contact_log() only): how fast
  /// the arm came, measured by the simulation.
  double tip_speed_m_s = 0.0;
};

enum class MotionStatus {
  completed,  ///< The trajectory ran to its end and the arm settled.
  contact,    ///< Stopped at the first contact (when asked to).
  not_settled,  ///< Ran to its end but did not settle within the timeout (blocked, e.g. pressing on something).
};
std::string to_string(MotionStatus s);

struct MotionResult {
  MotionStatus status = MotionStatus::completed;
  std::optional<Contact> first_contact;
  double duration_s = 0.0;          ///< Simulated time the motion took [s].
  double max_tracking_error_rad = 0.0;  ///< Largest |commanded − actual| joint angle while moving [rad].
};

enum class ActionStatus {
  done,         ///< touch: the finger touched something; point: the finger points at the target; draw: drawn.
  unreachable,  ///< No posture reaches the target (IK): the arm did not move.
  no_contact,   ///< touch: the finger went down past the target and met nothing.
  blocked,      ///< Something other than the target stopped the arm on its way.
};
std::string to_string(ActionStatus s);

struct TouchParams {
  double approach_height_m = 0.05;  ///< The finger comes down vertically from this far above the target [m].
  double overshoot_m = 0.01;        ///< ... and goes at most this far below it before giving up [m].
  double descent_speed_m_s = 0.03;  ///< [m/s]
  double step_m = 0.002;            ///< Cartesian path resolution [m].
  bool retract = true;              ///< Go back up after touching.
  /// The move above the target at this fraction of the joints' speed and acceleration limits, (0, 1].
  double approach_speed_scale = 1.0;
  template <class V>
  void fields(V& v) {
    v("approach_height_m", approach_height_m)("overshoot_m", overshoot_m)("descent_speed_m_s", descent_speed_m_s)(
        "step_m", step_m)("retract", retract)("approach_speed_scale", approach_speed_scale);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static TouchParams from_json(const nlohmann::json& j, const std::string& path = "touch") {
    return config::from_json<TouchParams>(j, path);
  }
};

struct TouchResult {
  ActionStatus status = ActionStatus::unreachable;
  /// What the arm met first (status done or blocked): arm_geom "finger", or a held object's name (touch_with).
  std::optional<Contact> contact;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double miss_m = 0.0;              ///< Horizontal distance from the contact point to the target [m] (done).
  /// The fingertip's mean speed from the start of the motion to the contact (or the end) [m/s], measured in the
  /// simulation: the length of its path over the time taken.
  double mean_speed_m_s = 0.0;
  std::string message;              ///< Why, for statuses other than done.
};

/// Carrying with the suction cup: an object picked up at its top face and put down, or held to touch another.
struct CarryParams {
  double clearance_m = 0.05;        ///< The held object's bottom travels this far above the higher of start and goal [m].
  double speed_m_s = 0.10;          ///< Cartesian speed while carrying [m/s].
  double descent_speed_m_s = 0.03;  ///< Coming down to pick, to put down, or onto what is touched [m/s].
  double step_m = 0.004;            ///< Cartesian path resolution [m].
  double release_height_m = 0.0015; ///< The object is let go this far above where it comes to rest [m].
  double settle_s = 0.3;            ///< Waiting after letting go, before the finger rises [s].
  /// The motions at this fraction of their speeds (and of the joints' limits for the moves between), (0, 1]:
  /// the manner ("slowly").
  double speed_scale = 1.0;
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("clearance_m", clearance_m)("speed_m_s", speed_m_s)("descent_speed_m_s", descent_speed_m_s)("step_m", step_m)(
        "release_height_m", release_height_m)("settle_s", settle_s)("speed_scale", speed_scale);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static CarryParams from_json(const nlohmann::json& j, const std::string& path = "carry") {
    return config::from_json<CarryParams>(j, path);
  }
};

struct CarryResult {
  ActionStatus status = ActionStatus::unreachable;
  std::string object;               ///< What the cup took (a body's name), "" when it took nothing.
  double mean_speed_m_s = 0.0;      ///< As TouchResult's, over the whole carry.
  double duration_s = 0.0;          ///< Simulated time [s].
  std::string message;              ///< Why, for statuses other than done.
};

struct PointParams {
  double standoff_m = 0.10;         ///< The fingertip stops this far short of the target, aiming at it [m].
  template <class V>
  void fields(V& v) {
    v("standoff_m", standoff_m);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static PointParams from_json(const nlohmann::json& j, const std::string& path = "point") {
    return config::from_json<PointParams>(j, path);
  }
};

struct PointResult {
  ActionStatus status = ActionStatus::unreachable;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();    ///< Where the fingertip ended [m].
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< The finger's direction [unit].
  /// The position pointed at: the point on the finger's ray at the commanded standoff from the tip [m].
  Eigen::Vector3d pointed = Eigen::Vector3d::Zero();
  double miss_m = 0.0;              ///< Distance from the target to the finger's ray [m].
  std::string message;
};

/// A rectangle of the table top to draw on, axis-aligned with the world: sheet coordinates (x right = world +x,
/// y up = world +y, origin at the bottom-left corner) [m]. The camera sees it as a canvas (right = +x, down = −y).
struct DrawingSheet {
  double centre_x = 0.0, centre_y = 0.0;  ///< World position of the sheet's centre [m].
  double width_m = 0.2, height_m = 0.2;
  Eigen::Vector2d to_world(const Eigen::Vector2d& sheet) const {
    return {centre_x - width_m / 2 + sheet.x(), centre_y - height_m / 2 + sheet.y()};
  }
  Eigen::Vector2d to_sheet(const Eigen::Vector2d& world) const {
    return {world.x() - centre_x + width_m / 2, world.y() - centre_y + height_m / 2};
  }
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("centre_x", centre_x)("centre_y", centre_y)("width_m", width_m)("height_m", height_m);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static DrawingSheet from_json(const nlohmann::json& j, const std::string& path = "sheet") {
    return config::from_json<DrawingSheet>(j, path);
  }
};

struct DrawParams {
  double pen_up_m = 0.02;           ///< Height of the pen between strokes [m].
  double press_m = 0.001;           ///< The pen is commanded this far below the surface while drawing [m].
  double speed_m_s = 0.03;          ///< Drawing speed [m/s].
  double step_m = 0.002;            ///< Cartesian path resolution [m].
  template <class V>
  void fields(V& v) {
    v("pen_up_m", pen_up_m)("press_m", press_m)("speed_m_s", speed_m_s)("step_m", step_m);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static DrawParams from_json(const nlohmann::json& j, const std::string& path = "draw") {
    return config::from_json<DrawParams>(j, path);
  }
};

/// The pen's trace: what the fingertip drew on the table, as polylines of contact points (world frame, m).
using Ink = std::vector<std::vector<Eigen::Vector3d>>;

struct DrawResult {
  ActionStatus status = ActionStatus::unreachable;
  Ink ink;                          ///< The trace of this drawing.
  double duration_s = 0.0;          ///< Simulated time [s].
  std::string message;
};

/// The trace rasterized onto its sheet, as a scan of the paper: `width_px` × `height_px` (the sheet's x to the
/// right, y up), `pen_width_m` wide lines of `bgr` on `background`.
cv::Mat capture_ink(const Ink& ink, const DrawingSheet& sheet, int width_px, int height_px, double pen_width_m,
                    const cv::Scalar& bgr = {255, 255, 255}, const cv::Scalar& background = {0, 0, 0});

/// The segmentation that finds the scene's objects in the simulated camera's frames: the depth method (what stands
/// on the table), closing over 0.5 % of the image, objects of at least 60 px. For the realistic world's sensor the
/// depth is first averaged over 7 x 7 pixels (its noise and quantization are about 2.4 and 1.8 mm at 0.8 m, a
/// token is 4 mm thick), the plane's inliers are within 4 mm and objects stand at least 2.5 mm above it.
vision::SegmentationParams tabletop_segmentation(WorldKind world = WorldKind::ideal);

class SimWorld {
 public:
  /// Builds the scene's model (it must have the arm) and puts the arm at home. Throws InputError on a bad scene.
  explicit SimWorld(TabletopScene scene, ControlParams control = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  const TabletopScene& scene() const { return scene_; }
  const Model& model() const { return model_; }
  Data& data() { return data_; }
  const Arm& arm() const { return arm_; }
  const JointLimits& limits() const { return limits_; }
  double time_s() const;

  /// The arm's current joint angles [rad] and the fingertip's world position [m].
  Eigen::VectorXd joints() const;
  Eigen::Vector3d tip() const;
  /// The home posture: upright, out of the camera's view.
  Eigen::VectorXd home() const;

  /// Renders the RGB-D camera (created on first use; throws EnvironmentError without EGL). The frame shows the
  /// ink drawn so far. In the realistic world it has the sensor's noise, is seen by the camera's true pose and
  /// intrinsics, and reports what the robot believes of them (calibration()).
  const vision::Frame& render();

  /// What the robot believes of its camera and encoders: the nominal values until set_calibration() (in the
  /// ideal world they are the truth).
  const CameraCalibration& calibration() const { return belief_; }
  /// Takes a calibration's result (hand_eye.h): frames report its camera, and joint readings are corrected by its
  /// encoder offsets (an empty vector: none). Throws InputError on a calibration of another arm.
  void set_calibration(const CameraCalibration& c);
  /// The camera and encoders as they are (the simulator's ground truth), and as the robot is first told.
  const CameraCalibration& true_calibration() const { return truth_; }
  const CameraCalibration& nominal_calibration() const { return nominal_; }
  /// Calls `callback` every 1/hz of simulated time while the simulation runs (e.g. a Viewer's show); returns
  /// the id unwatch() takes.
  int watch(std::function<void(SimWorld&)> callback, double hz);
  void unwatch(int id);
  /// A watch that renders the camera into `sink` every 1/fps of simulated time.
  int record(std::function<void(const vision::Frame&)> sink, double fps = 25.0);

  /// Moves a marker or a carried box (a mocap body, by name) to `position` [m].
  void set_marker(const std::string& name, const Eigen::Vector3d& position);
  /// Puts a free body (a movable box, or a free token) at rest with its centre at `position` [m] and the
  /// orientation `orientation` (w, x, y, z; normalized), e.g. an object a rollout starts holding. Throws
  /// InputError naming an object that is not a free body, or a non-finite pose.
  void place(const std::string& name, const Eigen::Vector3d& position, const Eigen::Vector4d& orientation);
  /// The suction cup takes `object` (a graspable box) as a hand would put it there: the box is placed with its
  /// top face on the fingertip, squared to the finger, and gripped. Returns false, with why, as grip() does.
  bool hold_at_fingertip(const std::string& object, double half_height_m, std::string* why = nullptr);
  /// The finger's tip [m] and its axis (unit, from the hand out through the tip), world frame.
  Eigen::Vector3d fingertip() const;
  Eigen::Vector3d finger_axis() const;
  /// Recolours a geom (by name) [0, 1] RGBA, e.g. an object being painted.
  void set_color(const std::string& geom, const Eigen::Vector4d& rgba);
  /// A body's or a site's world position [m] (the simulator's ground truth).
  Eigen::Vector3d body_position(const std::string& name) const;
  Eigen::Vector3d site_position(const std::string& name) const;
  /// Restarts the simulation at time 0 with the arm at rest at `q` (commanded there), the ink kept; the sensor's
  /// noise sequence restarts too, so a rollout from a reset sees the same noise.
  void reset(const Eigen::VectorXd& q);
  /// Advances the simulation `seconds` holding the arm's current command.
  void wait(double seconds);

  /// Runs a joint trajectory from the arm's current posture; with `stop_on_contact`, halts at the first new
  /// contact between the arm and anything else (contacts it already has at the start do not count). Throws
  /// InputError when the trajectory violates the limits or starts more than 0.05 rad from the current posture,
  /// and SimulationError when the simulation becomes unstable (MuJoCo resets it).
  MotionResult execute(const JointTrajectory& trajectory, bool stop_on_contact = false);
  /// A point-to-point motion to `q`.
  MotionResult move_to(const Eigen::VectorXd& q, bool stop_on_contact = false);

  /// Joint angles that put the tip at `target` (with its axis), from the current posture first, then the arm's
  /// closed form; nullopt when none exists (`why` says how close it got).
  std::optional<Eigen::VectorXd> inverse_kinematics(const IkTarget& target, std::string* why = nullptr) const {
    return solve(target, posture(), why);
  }
  /// Reaches down vertically onto `position` (e.g. a token's top centre) and reports what the fingertip met.
  TouchResult touch(const Eigen::Vector3d& position, const TouchParams& params = {});
  /// Points the finger at `position` from `standoff_m` away: along the line from the shoulder, or, where that
  /// would fold the arm, along the nearest direction in the arm's plane (steps of 7.5°, up to 45°) it reaches.
  PointResult point(const Eigen::Vector3d& position, const PointParams& params = {});
  /// Draws `strokes` (polylines in sheet coordinates [m]) with the fingertip as a pen on `sheet`.
  DrawResult draw(const std::vector<std::vector<Eigen::Vector2d>>& strokes, const DrawingSheet& sheet,
                  const DrawParams& params = {});
  /// The suction cup: holds `object` (a movable box or a free token: TabletopScene::graspable) where it is relative to the finger,
  /// when the finger touches it. Returns false, with why, otherwise (nothing changes). Holding one object, it
  /// lets go of it first.
  bool grip(const std::string& object, std::string* why = nullptr);
  /// Lets go of what the cup holds (nothing when it holds nothing).
  void release();
  /// Picks up the object whose top face is at `top` (as seen) with the suction cup and puts it down with its top
  /// face at `goal_top` [m]: down onto it, grip, up by CarryParams::clearance_m, across, down, let go, up. Plans
  /// the way before taking the object: when the goal is out of reach the object stays where it was.
  CarryResult carry(const Eigen::Vector3d& top, const Eigen::Vector3d& goal_top, const CarryParams& params = {});
  /// Picks up the object at `held_top`, comes down with it onto the object at `target_top` until the held object
  /// touches something (TouchResult::contact names the held object as the arm's geom, and what it met), and
  /// puts it back where it was.
  TouchResult touch_with(const Eigen::Vector3d& held_top, const Eigen::Vector3d& target_top, const CarryParams& params = {});
  /// Every contact the arm (the finger, its links, and what the cup holds) began with anything else, in order,
  /// since the world was made or the log cleared: the Token Test's contact log.
  const std::vector<Contact>& contact_log() const { return contact_log_; }
  void clear_contact_log() { contact_log_.clear(); }
  /// How far the fingertip has travelled since the world was made [m], measured every simulation step.
  double tip_travel_m() const { return tip_travel_m_; }
  /// What the cup holds now ("" for nothing). An object whose load passed GripperParams::max_force_n slipped off:
  /// the cup holds nothing and dropped() names it.
  const std::string& holding() const { return holding_; }
  const std::string& dropped() const { return dropped_; }
  /// The contacts the arm has now, by (arm geom, other geom) name.
  std::vector<std::pair<std::string, std::string>> arm_contacts() const;
  /// Everything drawn since the world was made.
  const Ink& ink() const { return ink_; }
  void set_ink_color(const cv::Scalar& bgr) { ink_bgr_ = bgr; }
  /// The ink as lines for a renderer (the camera, a Viewer).
  SceneLines ink_lines() const;

 private:
  void step(const Eigen::VectorXd& command, const Eigen::VectorXd& command_velocity);
  /// The first contact between the arm and something else, skipping the (arm geom, other geom) pairs `ignore`.
  std::optional<Contact> arm_contact(const std::vector<std::pair<int, int>>& ignore = {}) const;
  std::vector<std::pair<int, int>> arm_contact_pairs() const;
  MotionResult execute(const JointTrajectory& trajectory, bool stop_on_contact, std::vector<std::pair<int, int>> ignore);
  /// joints() within the limits (MuJoCo's limits are soft: a resting arm may sit a hair past one).
  Eigen::VectorXd posture() const;
  std::optional<Eigen::VectorXd> closed_form(const IkTarget& target, bool elbow_up) const;
  std::optional<Eigen::VectorXd> solve(const IkTarget& target, const Eigen::VectorXd& from, std::string* why) const;
  std::optional<std::vector<Eigen::VectorXd>> line(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                                   const Eigen::Vector3d& axis, double step_m, Eigen::VectorXd q,
                                                   std::string* why) const;
  MotionResult follow(const std::vector<Eigen::VectorXd>& path, double speed_m_s, double step_m, bool stop_on_contact,
                      const std::vector<std::pair<int, int>>& ignore = {});
  void run_watchers();

  TabletopScene scene_;
  ControlParams control_;
  Model model_;
  Data data_;
  Arm arm_;
  JointLimits limits_;
  Eigen::Vector3d shoulder_ = Eigen::Vector3d::Zero();  ///< j2's position [m]
  double upper_m_ = 0.0, fore_m_ = 0.0, hand_m_ = 0.0;  ///< Link lengths: j2→j3, j3→j4, j4→tip [m]
  std::vector<int> actuators_;
  std::vector<bool> arm_geom_;      ///< Per geom: part of the arm.
  int finger_geom_ = -1, table_geom_ = -1;
  std::unique_ptr<OffscreenCamera> camera_;
  vision::Frame frame_, ideal_frame_;
  std::unique_ptr<SensorModel> sensor_;  ///< The realistic world's sensor.
  Eigen::Vector4d table_in_camera_ = Eigen::Vector4d::Zero();  ///< The table's plane in the true camera frame.
  CameraCalibration nominal_, truth_, belief_;
  /// Per joint: the angle the robot believes − the true angle [rad] (encoder offset − calibrated offset).
  Eigen::VectorXd bias_;
  struct Watcher {
    int id;
    std::function<void(SimWorld&)> callback;
    double period_s, next_s;
  };
  std::vector<Watcher> watchers_;
  int next_watch_id_ = 1;
  /// A geom of the arm, or of what the cup holds.
  bool on_arm(int geom) const;
  /// The fingertip's mean speed since it had travelled `travel0_m` at time `t0_s` [m/s]; 0 when no time passed.
  double mean_speed_since(double travel0_m, double t0_s) const;
  /// The picking part of carry() and touch_with(): down onto `top`, grip, and the planned way up, across and
  /// down to `below_m` under `to` (the fingertip's goal); nullopt with `message` and `status` when it cannot
  /// (the cup then holds nothing).
  struct Route;  ///< Joint paths up, across and down.
  struct Pickup;
  /// The fingertip's way from `from` up to `carry_z`, across, and down to `to`, finger pointing down; nullopt
  /// (with `why`) when some point is out of reach.
  std::optional<Route> route(const Eigen::Vector3d& from, const Eigen::Vector3d& to, double carry_z, double step_m,
                             std::string* why) const;
  void follow(const Route& r, double speed_m_s, double down_speed_m_s, double step_m);
  /// Straight up by `height_m`, as far as it reaches.
  void rise(double height_m, double speed_m_s, double step_m);
  std::optional<Pickup> pick(const Eigen::Vector3d& top, const Eigen::Vector3d& to, const CarryParams& p, double below_m,
                             std::string& message, std::string& object, ActionStatus& status);
  MotionResult move_to(const Eigen::VectorXd& q, bool stop_on_contact, double speed_scale);
  std::string holding_, dropped_;
  int held_body_ = -1;              ///< The body the cup holds, -1 for none.
  std::vector<Contact> contact_log_;
  std::vector<std::pair<int, int>> touching_, touching_before_;  ///< The arm's contact pairs this step and the last.
  double tip_travel_m_ = 0.0;
  Eigen::Vector3d last_tip_ = Eigen::Vector3d::Zero();
  /// (time, odometer) of the last half second of steps, oldest at odometer_head_: for Contact::tip_speed_m_s.
  std::vector<std::pair<double, double>> odometer_;
  std::size_t odometer_head_ = 0;
  int tip_site_ = -1;
  int suction_eq_ = -1;             ///< The active suction weld (an equality id), -1 for none.
  int finger_body_ = -1;
  /// The suction weld's force [N]: the norm of its translational constraint force.
  double suction_force() const;
  Ink ink_;
  bool drawing_ = false;            ///< During draw(): the pen's trace goes into ink_.
  bool pen_down_ = false;
  cv::Scalar ink_bgr_{40, 40, 40};
};

}  // namespace ris::sim
