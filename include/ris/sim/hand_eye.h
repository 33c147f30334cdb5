// Hand-eye calibration the way a real robot does it: the arm shows a marker to the camera at many postures, the
// camera sees it, and the robot solves for the camera's pose and intrinsics and the encoders' offsets that best
// explain what it saw.
//
// The marker is a magenta ball on a stalk beside the finger (TabletopScene::calibration_marker), shown with the
// finger pointing down, tilted a different way at each posture, the wrist turned so the ball faces away from the
// arm and nothing of the arm hides it. At each posture the robot records its joint readings and the ball's image
// centroid. Its model of a view: the marker is where the arm's kinematics put it for the readings less the encoder
// offsets, and the camera projects it with the pinhole model. Levenberg-Marquardt
// minimizes the reprojection error over the camera pose (6), fx, fy, cx, cy and the offsets of the pitch joints
// j2, j3, j4 (a weak prior holds the offsets near 0; j1's offset would turn the whole world about the base and
// j5's moves nothing, so neither has one to find; imperfections.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ris/core/config.h"
#include "ris/sim/imperfections.h"
#include "ris/sim/mujoco.h"
#include "ris/sim/tabletop_scene.h"

namespace ris::sim {
class SimWorld;
}

namespace ris::sim {

struct HandEyeParams {
  double min_height_m = 0.08;      ///< Lowest marker height above the table [m].
  double max_height_m = 0.45;      ///< Highest [m] (the depth range separates the camera's distance from f).
  int heights = 3;                 ///< Levels between them [count].
  int columns = 6, rows = 5;       ///< Grid of marker positions over the camera's view of the table, per level.
  double tilt_deg = 20.0;          ///< The finger's tilt from the line to the camera, alternating around it [deg].
  double settle_s = 0.4;           ///< Wait after each motion before looking [s].
  double offset_prior_deg = 0.5;   ///< σ of the prior on each encoder offset [deg].
  int max_iterations = 50;         ///< Levenberg-Marquardt iterations.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("min_height_m", min_height_m)("max_height_m", max_height_m)("heights", heights)("columns", columns)(
        "rows", rows)("tilt_deg", tilt_deg)("settle_s", settle_s)("offset_prior_deg", offset_prior_deg)(
        "max_iterations", max_iterations);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static HandEyeParams from_json(const nlohmann::json& j, const std::string& path = "hand_eye") {
    return config::from_json<HandEyeParams>(j, path);
  }
};

/// One view of the marker.
struct MarkerView {
  Eigen::VectorXd joints;  ///< The encoders' readings [rad].
  Eigen::Vector2d pixel;   ///< The marker's image centroid [px].
};

struct HandEyeResult {
  CameraCalibration calibration;   ///< What the robot now believes.
  std::vector<MarkerView> views;   ///< What it saw and fitted (the rejected views left out).
  int postures_tried = 0;          ///< Grid postures (some are out of reach or out of view).
  int partly_hidden = 0;           ///< Views whose marker the arm hid in part (not round), not used.
  int rejected = 0;                ///< Views the fit explained worst, dropped (fit_hand_eye).
  double rms_px = 0.0;             ///< Reprojection error after the fit [px].
  double nominal_rms_px = 0.0;     ///< ... with the nominal values [px].
  int iterations = 0;
  /// Against the simulator's truth (what a real robot could not know): camera position [m] and orientation
  /// [deg] errors, intrinsics errors [px], encoder offset errors [deg], before and after.
  double translation_error_m = 0.0, rotation_error_deg = 0.0;
  double nominal_translation_error_m = 0.0, nominal_rotation_error_deg = 0.0;
  double focal_error_px = 0.0, principal_point_error_px = 0.0;
  double encoder_error_deg = 0.0;
  double seconds = 0.0;
  nlohmann::json to_json() const;
};

/// Position and orientation difference of two camera poses: |Δt| [m] and the angle of R_aᵀR_b [deg].
std::pair<double, double> pose_difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

/// Fits a calibration to views (nominal: where the fit starts and what the prior on offsets is about), drops the
/// views it explains worst (over max(1 px, 3 × the median)) and fits again. Throws InputError with fewer than 8.
HandEyeResult fit_hand_eye(const std::vector<MarkerView>& views, const CameraCalibration& nominal, const Model& arm_model,
                           const HandEyeParams& params = {});

/// Calibrates the camera of the world `scene` describes: builds that world with the marker on the finger and
/// without the scene's objects (the same camera and encoders: they come from the scene's imperfections), shows
/// the marker, fits. In the ideal world it finds the truth too. Throws EnvironmentError without EGL and
/// InputError when too few postures show the marker.
HandEyeResult calibrate_hand_eye(const TabletopScene& scene, const HandEyeParams& params = {});

/// Writes a calibration as JSON (CameraCalibration::to_json); throws InputError when the file cannot be written.
void write_calibration(const std::filesystem::path& path, const CameraCalibration& c);
/// Reads one; throws InputError naming the file and the bad field.
CameraCalibration read_calibration(const std::filesystem::path& path);

/// How a command's world starts: which world, and which calibration the robot takes.
struct WorldSetup {
  std::string world;                  ///< "ideal" or "realistic" overrides the scene's "world"; "" keeps it.
  std::filesystem::path calibration;  ///< A saved calibration (`ris sim calibrate -o`) to take; "": calibrate.
  HandEyeParams hand_eye;             ///< The calibration run's parameters.
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("world", world)("calibration", calibration)("hand_eye", hand_eye);
  }
};

/// The scene `spec` names (scene_from_spec) in the world `setup` asks for.
TabletopScene setup_scene(const std::string& spec, const WorldSetup& setup);
/// Gives `world` its calibration the way a robot starting up gets one: the saved one `setup` names, or, in the
/// realistic world, a hand-eye calibration run now on the world's scene (about 3 s; the ideal world needs
/// none). Returns a line saying which ("" for the ideal world without a saved one).
std::string calibrate_world(SimWorld& world, const WorldSetup& setup);

/// A hand-eye calibration of the camera of `scene` when it is in the realistic world; nullopt in the ideal world,
/// which needs none.
std::optional<HandEyeResult> calibrate_if_realistic(const TabletopScene& scene, const HandEyeParams& params = {});

/// Calibrates `world`'s camera the way its robot would before it looks: in the realistic world a hand-eye
/// calibration of the world's scene (about 3 s) that `world` then takes; the ideal world needs none. Returns the
/// camera's position error after it against the simulator's truth [m] (0 in the ideal world), for reports.
double calibrate_before_looking(SimWorld& world, const HandEyeParams& params = {});

/// A calibration carried to the same camera told a new nominal pose (moved by a known amount: raised on its mount,
/// turned by the head's joints). The correction found, nominal⁻¹ · calibrated, is in the camera's own frame, as
/// its mounting error is, so it holds at the new nominal pose; the intrinsics and encoder offsets are the
/// camera's and the arm's. Throws InputError when the nominal intrinsics differ (another image size or lens).
CameraCalibration carry_calibration(const CameraCalibration& calibrated, const CameraCalibration& nominal_then,
                                    const CameraCalibration& nominal_now);
/// Gives `world` the calibration of `from`, the same camera and arm in another view, carried over
/// (carry_calibration) instead of calibrating again. Returns the camera's position error in `world` after it
/// against the simulator's truth [m]; in the ideal world, which needs no calibration, nothing changes and it
/// returns 0. Throws InputError when the two worlds' cameras are not the same camera (their imperfections differ).
double carry_calibration_to(SimWorld& world, const SimWorld& from);

}  // namespace ris::sim
