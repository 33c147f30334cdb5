// The imperfect world: what a real RGB-D camera and a real robot's calibration add to the simulated one.
//
// The ideal world renders exact depth and colour and tells the robot the camera's true pose and intrinsics and
// the joints' true angles. The realistic world (the default) adds, each with a documented, seeded parameter so
// that a user can match their own sensor:
//  - depth like a structured-light RGB-D sensor (a Kinect v1): axial noise growing with the square of the
//    distance, lateral noise, disparity quantization, missing pixels at depth edges, in the projector's shadow
//    and on dark or shiny surfaces, flying pixels between surfaces, a working range;
//  - colour: blur, vignetting, per-frame exposure and white-balance drift, shot and read noise;
//  - calibration errors: the camera's true pose differs from the nominal one and so do its intrinsics, and the
//    joint encoders have offsets. The robot knows only the nominal values until it calibrates (hand_eye.h).
//
// Every random draw comes from Imperfections::seed: the calibration errors once per world, the sensor noise per
// frame from the frame's number since the world's last reset, so a rollout replays the same noise sequence.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "ris/core/config.h"
#include "ris/vision/camera.h"

namespace ris::sim {

enum class WorldKind {
  ideal,      ///< Exact depth and colour; the robot knows the camera and its joints exactly.
  realistic,  ///< Sensor noise and calibration errors (Imperfections).
};
inline constexpr auto kWorldKinds =
    config::enum_table<WorldKind>({{"ideal", WorldKind::ideal}, {"realistic", WorldKind::realistic}});
/// "ideal" or "realistic"; throws InputError otherwise.
WorldKind parse_world_kind(const std::string& name);

/// Depth like a structured-light sensor (Kinect v1).
///
/// Axial noise: σ_z(z) = axial_sigma_m + axial_quadratic_m_per_m2 · (z − axial_reference_m)², the form of
/// Nguyen, Izadi and Lovell (2012), "Modeling Kinect sensor noise for improved 3D reconstruction and tracking"
/// (3DIMPVT), for surfaces facing the camera. Their own fit (1.2 mm, 1.9 mm/m², 0.4 m) is one quiet unit; the
/// defaults are fitted to 1.5 mm at 0.5 m and 5 mm at 1.2 m, the range usually quoted for Kinect-class sensors.
/// Lateral noise: each pixel reads the depth of a neighbour displaced by N(0, lateral_sigma_px) (Nguyen et al.:
/// 0.8 px). Quantization: the sensor measures disparity d = f·b/z in steps of disparity_step_px (Kinect v1:
/// f = 580 px, b = 7.5 cm, 1/8 px, so Δz = z²·step/(f·b) = 2.3 mm at 0.8 m), independent of the image size.
/// The projector sits baseline_m to the camera's +x: background just to the −x side of a nearer object gets no
/// pattern and no reading.
struct DepthNoiseParams {
  double axial_sigma_m = 0.00144;             ///< σ_z at the reference distance [m].
  double axial_quadratic_m_per_m2 = 0.00556;  ///< Growth of σ_z with (z − reference)² [m/m²].
  double axial_reference_m = 0.4;             ///< [m]
  double lateral_sigma_px = 0.8;              ///< [px] at 640 px wide; scaled with the image width.
  double disparity_focal_px = 580.0;          ///< The depth sensor's own focal length [px].
  double baseline_m = 0.075;                  ///< Projector to camera [m].
  double disparity_step_px = 0.125;           ///< Disparity resolution [px]; 0 = no quantization.
  bool projector_shadow = true;               ///< No reading where the projector's pattern is blocked.
  double edge_threshold_m = 0.01;             ///< A pixel is at a depth edge when a 4-neighbour differs this much [m].
  double edge_dropout = 0.35;                 ///< Probability that an edge pixel has no reading [0, 1].
  double flying_pixel = 0.25;                 ///< Probability that an edge pixel reads a depth between the two surfaces [0, 1].
  double dark_luminance = 0.08;               ///< Surfaces darker than this (the ideal colour, [0, 1]) return little light...
  double dark_dropout = 0.3;                  ///< ... and have no reading with this probability [0, 1].
  /// A shiny surface (the varnished table top) mirrors the projector's pattern away except where its normal lies
  /// within this angle of the bisector of the directions to the projector and to the camera: there the mirrored
  /// pattern floods the camera [deg] ...
  double specular_cone_deg = 3.0;
  double specular_dropout = 0.9;              ///< ... and pixels have no reading with this probability [0, 1].
  double min_range_m = 0.4, max_range_m = 4.0;  ///< Outside this range: no reading [m].
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("axial_sigma_m", axial_sigma_m)("axial_quadratic_m_per_m2", axial_quadratic_m_per_m2)("axial_reference_m",
                                                                                             axial_reference_m)(
        "lateral_sigma_px", lateral_sigma_px)("disparity_focal_px", disparity_focal_px)("baseline_m", baseline_m)(
        "disparity_step_px", disparity_step_px)("projector_shadow", projector_shadow)("edge_threshold_m",
                                                                                       edge_threshold_m)(
        "edge_dropout", edge_dropout)("flying_pixel", flying_pixel)("dark_luminance", dark_luminance)(
        "dark_dropout", dark_dropout)("specular_cone_deg", specular_cone_deg)("specular_dropout", specular_dropout)(
        "min_range_m", min_range_m)("max_range_m", max_range_m);
  }
  /// σ_z at distance z [m].
  double axial_sigma(double z) const {
    return axial_sigma_m + axial_quadratic_m_per_m2 * (z - axial_reference_m) * (z - axial_reference_m);
  }
};

/// Colour like a consumer RGB camera, applied in this order: blur, vignetting, exposure and white balance,
/// noise, rounding to 8 bits. Intensities are in digital numbers (DN, 0..255).
struct ColorNoiseParams {
  double blur_sigma_px = 0.6;          ///< Gaussian blur (optics, demosaicing) [px] at 640 px wide.
  double vignetting = 0.2;             ///< Relative fall-off in the image corners (cos⁴-like, ∝ r²) [0, 1).
  double exposure_sigma = 0.05;        ///< Spread of the per-frame exposure gain around 1 [×].
  double white_balance_sigma = 0.02;   ///< Spread of each channel's per-frame gain around the exposure's [×].
  double drift_correlation = 0.9;      ///< Frame-to-frame correlation of exposure and white balance (AR(1)) [0, 1).
  double shot_noise_dn = 0.08;         ///< Variance per DN of signal (photon noise) [DN].
  double read_noise_dn = 1.5;          ///< Read noise σ [DN].
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("blur_sigma_px", blur_sigma_px)("vignetting", vignetting)("exposure_sigma", exposure_sigma)(
        "white_balance_sigma", white_balance_sigma)("drift_correlation", drift_correlation)("shot_noise_dn",
                                                                                             shot_noise_dn)(
        "read_noise_dn", read_noise_dn);
  }
};

/// How far the truth is from what the robot is told. Each error is drawn once per world: a direction uniform on
/// the sphere and a magnitude uniform in [max/2, max] (so every seed has a real error to calibrate away).
struct CalibrationErrorParams {
  double camera_translation_m = 0.01;  ///< Largest error of the camera's position [m].
  double camera_rotation_deg = 1.0;    ///< Largest error of its orientation [deg].
  double intrinsics_fraction = 0.02;   ///< Largest relative error of fx, fy, and of cx, cy as a fraction of the image size.
  /// Largest offset of the pitch joints' encoders (j2, j3, j4) [deg], uniform in ± this. The base's (j1) would
  /// turn the robot's whole frame, table and camera with it, and defines that frame; the wrist roll's (j5) turns
  /// the finger about its own axis and moves nothing: neither has one.
  double encoder_offset_deg = 0.3;
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("camera_translation_m", camera_translation_m)("camera_rotation_deg", camera_rotation_deg)(
        "intrinsics_fraction", intrinsics_fraction)("encoder_offset_deg", encoder_offset_deg);
  }
};

/// The realistic world's parameters (scene JSON "imperfections"; the ideal world ignores them).
struct Imperfections {
  std::uint64_t seed = 1;  ///< Every draw of the imperfect world.
  DepthNoiseParams depth;
  ColorNoiseParams color;
  CalibrationErrorParams calibration;
  void validate() const;
  template <class V>
  void fields(V& v) {
    v("seed", seed)("depth", depth)("colour", color)("calibration", calibration);
  }
};

/// What the robot believes about its camera and joints, or what a calibration found.
struct CameraCalibration {
  vision::PinholeIntrinsics intrinsics;
  Eigen::Isometry3d robot_from_camera = Eigen::Isometry3d::Identity();  ///< Optical frame → robot base [m].
  Eigen::VectorXd encoder_offsets;  ///< Per arm joint: encoder reading − true angle [rad] (empty: none known).
  /// The same camera read out at `factor` × its image size (a lower resolution mode): focal lengths scaled, the
  /// principal point scaled about the pixel centres. Throws InputError for a factor outside (0, 4].
  CameraCalibration at_scale(double factor) const;
  nlohmann::json to_json() const;
  /// Reads what to_json() writes; throws InputError naming a missing or bad field.
  static CameraCalibration from_json(const nlohmann::json& j, const std::string& path = "calibration");
};

/// The errors of one realistic world, drawn from Imperfections::seed.
struct CalibrationErrors {
  Eigen::Isometry3d camera_pose_error = Eigen::Isometry3d::Identity();  ///< true = nominal · error (optical frame).
  double fx_scale = 1.0, fy_scale = 1.0;  ///< true f = nominal f × scale.
  double cx_shift_px = 0.0, cy_shift_px = 0.0;  ///< true c = nominal c + shift [px].
  Eigen::VectorXd encoder_offsets;        ///< encoder reading − true angle [rad], per joint.
  /// The true intrinsics of a camera whose nominal ones are `nominal`.
  vision::PinholeIntrinsics true_intrinsics(const vision::PinholeIntrinsics& nominal) const;
};
CalibrationErrors draw_calibration_errors(const Imperfections& imperfections, int width, int height, int joints);

}  // namespace ris::sim
