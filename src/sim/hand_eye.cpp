#include "ris/sim/hand_eye.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <chrono>
#include <fstream>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "ris/core/config.h"
#include "ris/core/error.h"
#include "ris/sim/arm.h"
#include "ris/sim/world.h"
#include "ris/vision/image_segmentation.h"

namespace ris::sim {

namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kParams = 13;                    // rotation (3), translation (3), fx, fy, cx, cy, offsets of j2, j3, j4
constexpr std::array<int, 3> kOffsetJoints = {1, 2, 3};  // j2, j3, j4 (0-based)

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& r) {
  const double a = r.norm();
  return a < 1e-15 ? Eigen::Matrix3d::Identity() : Eigen::AngleAxisd(a, r / a).toRotationMatrix();
}

// A calibration from the parameters, about the nominal one.
CameraCalibration unpack(const Eigen::Matrix<double, kParams, 1>& p, const CameraCalibration& nominal, int joints) {
  CameraCalibration c;
  c.robot_from_camera = Eigen::Isometry3d::Identity();
  c.robot_from_camera.linear() = nominal.robot_from_camera.linear() * exp_so3(p.segment<3>(0));
  c.robot_from_camera.translation() = nominal.robot_from_camera.translation() + p.segment<3>(3);
  c.intrinsics = {p[6], p[7], p[8], p[9]};
  c.encoder_offsets = Eigen::VectorXd::Zero(joints);
  for (std::size_t k = 0; k < kOffsetJoints.size(); ++k)
    if (kOffsetJoints[k] < joints) c.encoder_offsets[kOffsetJoints[k]] = p[10 + Eigen::Index(k)];
  return c;
}

// Reprojection residuals [px] of every view, then the offsets' prior (1 σ = 1 px).
Eigen::VectorXd residuals(const Eigen::Matrix<double, kParams, 1>& p, const std::vector<MarkerView>& views,
                          const CameraCalibration& nominal, const Model& model, const Arm& arm, double prior_rad) {
  const CameraCalibration c = unpack(p, nominal, int(arm.dof()));
  const Eigen::Isometry3d camera_from_robot = c.robot_from_camera.inverse();
  Eigen::VectorXd r(Eigen::Index(2 * views.size() + kOffsetJoints.size()));
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Eigen::Vector3d x = camera_from_robot * arm.tip(model, views[i].joints - c.encoder_offsets);
    // The image of a ball is an ellipse centred at f·(x, y)·z/(z² − r²) + c, a little outward of the centre's
    // projection f·(x, y)/z + c.
    const double z2 = x.z() * x.z(), r2 = TabletopScene::kCalibrationMarkerRadius_m * TabletopScene::kCalibrationMarkerRadius_m;
    const double s = x.z() > 1e-3 ? x.z() / (z2 - r2) : 0.0;
    const Eigen::Vector2d px = x.z() > 1e-3 ? Eigen::Vector2d(c.intrinsics.fx * x.x() * s + c.intrinsics.cx,
                                                              c.intrinsics.fy * x.y() * s + c.intrinsics.cy)
                                            : Eigen::Vector2d(1e6, 1e6);
    r.segment<2>(Eigen::Index(2 * i)) = px - views[i].pixel;
  }
  for (std::size_t k = 0; k < kOffsetJoints.size(); ++k)
    r[Eigen::Index(2 * views.size() + k)] = p[10 + Eigen::Index(k)] / prior_rad;
  return r;
}

double reprojection_rms(const Eigen::VectorXd& r, std::size_t views) {
  return std::sqrt(r.head(Eigen::Index(2 * views)).squaredNorm() / double(views));
}
}  // namespace

void HandEyeParams::validate() const {
  if (!(min_height_m >= 0.02 && max_height_m >= min_height_m && max_height_m <= 0.6))
    throw InputError(fmt::format("hand-eye: heights {} .. {} m must satisfy 0.02 <= min <= max <= 0.6", min_height_m, max_height_m));
  if (heights < 1 || heights > 10) throw InputError(fmt::format("hand-eye: heights = {} must be in 1..10", heights));
  if (columns < 2 || columns > 20 || rows < 2 || rows > 20)
    throw InputError(fmt::format("hand-eye: a grid of {} x {} must have 2..20 columns and rows", columns, rows));
  if (!(tilt_deg >= 0.0 && tilt_deg <= 45.0)) throw InputError(fmt::format("hand-eye: tilt_deg = {} must be in [0, 45]", tilt_deg));
  if (!(settle_s >= 0.0 && settle_s <= 5.0)) throw InputError(fmt::format("hand-eye: settle_s = {} must be in [0, 5]", settle_s));
  if (!(offset_prior_deg > 0.0 && offset_prior_deg <= 10.0))
    throw InputError(fmt::format("hand-eye: offset_prior_deg = {} must be in (0, 10]", offset_prior_deg));
  if (max_iterations < 1 || max_iterations > 1000)
    throw InputError(fmt::format("hand-eye: max_iterations = {} must be in 1..1000", max_iterations));
}

std::pair<double, double> pose_difference(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double dt = (a.translation() - b.translation()).norm();
  const double angle = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  return {dt, angle / kDeg};
}

nlohmann::json HandEyeResult::to_json() const {
  return {{"calibration", calibration.to_json()},
          {"views", views.size()},
          {"postures_tried", postures_tried},
          {"partly_hidden", partly_hidden},
          {"rejected", rejected},
          {"rms_px", rms_px},
          {"nominal_rms_px", nominal_rms_px},
          {"iterations", iterations},
          {"translation_error_m", translation_error_m},
          {"rotation_error_deg", rotation_error_deg},
          {"nominal_translation_error_m", nominal_translation_error_m},
          {"nominal_rotation_error_deg", nominal_rotation_error_deg},
          {"focal_error_px", focal_error_px},
          {"principal_point_error_px", principal_point_error_px},
          {"encoder_error_deg", encoder_error_deg},
          {"seconds", seconds}};
}

namespace {
using Params = Eigen::Matrix<double, kParams, 1>;

// The parameters of calibration `c` about `nominal` (the inverse of unpack).
Params pack(const CameraCalibration& c, const CameraCalibration& nominal) {
  Params p = Params::Zero();
  const Eigen::AngleAxisd turn(nominal.robot_from_camera.linear().transpose() * c.robot_from_camera.linear());
  p.segment<3>(0) = turn.angle() * turn.axis();
  p.segment<3>(3) = c.robot_from_camera.translation() - nominal.robot_from_camera.translation();
  p[6] = c.intrinsics.fx, p[7] = c.intrinsics.fy, p[8] = c.intrinsics.cx, p[9] = c.intrinsics.cy;
  for (std::size_t k = 0; k < kOffsetJoints.size(); ++k)
    if (kOffsetJoints[k] < c.encoder_offsets.size()) p[10 + Eigen::Index(k)] = c.encoder_offsets[kOffsetJoints[k]];
  return p;
}

// Levenberg-Marquardt from the nominal calibration, central-difference Jacobians.
HandEyeResult fit_views(const std::vector<MarkerView>& views, const CameraCalibration& nominal, const Model& model,
                        const Arm& arm, const HandEyeParams& params) {
  const double prior = params.offset_prior_deg * kDeg;
  const auto f = [&](const Params& x) { return residuals(x, views, nominal, model, arm, prior); };
  // Steps: rotation [rad], translation [m], intrinsics [px], offsets [rad].
  Params h;
  h << 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-3, 1e-3, 1e-3, 1e-3, 1e-7, 1e-7, 1e-7;
  Params p = pack(nominal, nominal);
  Eigen::VectorXd r = f(p);
  double cost = r.squaredNorm(), lambda = 1e-3;
  HandEyeResult out;
  Eigen::MatrixXd J(r.size(), kParams);
  for (int it = 0; it < params.max_iterations; ++it) {
    out.iterations = it + 1;
    for (int k = 0; k < kParams; ++k) {
      Params a = p, b = p;
      a[k] += h[k];
      b[k] -= h[k];
      J.col(k) = (f(a) - f(b)) / (2 * h[k]);
    }
    const Eigen::Matrix<double, kParams, kParams> A = J.transpose() * J;
    const Params g = J.transpose() * r;
    bool improved = false, converged = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix<double, kParams, kParams> damped = A;
      damped.diagonal() += lambda * A.diagonal().cwiseMax(1e-12);
      const Params q = p + damped.ldlt().solve(-g);
      const Eigen::VectorXd rq = f(q);
      if (rq.allFinite() && rq.squaredNorm() < cost) {
        converged = cost - rq.squaredNorm() < 1e-10 * (1 + cost);
        p = q, r = rq, cost = rq.squaredNorm();
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
      } else {
        lambda *= 4;
      }
    }
    if (!improved || converged) break;
  }
  out.calibration = unpack(p, nominal, int(arm.dof()));
  out.views = views;
  out.rms_px = reprojection_rms(r, views.size());
  return out;
}
}  // namespace

HandEyeResult fit_hand_eye(const std::vector<MarkerView>& views, const CameraCalibration& nominal, const Model& arm_model,
                           const HandEyeParams& params) {
  params.validate();
  constexpr std::size_t kMinViews = 8;
  if (views.size() < kMinViews)
    throw InputError(fmt::format("hand-eye: {} views of the marker; the fit needs at least {}", views.size(), kMinViews));
  const Arm arm(arm_model, {"j1", "j2", "j3", "j4", "j5"}, "calibration_marker");
  for (const MarkerView& v : views)
    if (v.joints.size() != Eigen::Index(arm.dof()) || !v.joints.allFinite() || !v.pixel.allFinite())
      throw InputError(fmt::format("hand-eye: a view has {} joint readings for an arm of {} (all finite, with a finite pixel)",
                                   v.joints.size(), arm.dof()));
  const double prior = params.offset_prior_deg * kDeg;
  // Fits, then drops the views the fit explains worst (more than max(1 px, 3 × the median) off: a marker partly
  // hidden that the shape test let through) and fits again, up to three times.
  std::vector<MarkerView> used = views;
  HandEyeResult out = fit_views(used, nominal, arm_model, arm, params);
  const double nominal_rms = reprojection_rms(residuals(pack(nominal, nominal), views, nominal, arm_model, arm, prior), views.size());
  for (int round = 0; round < 3; ++round) {
    const Eigen::VectorXd r = residuals(pack(out.calibration, nominal), used, nominal, arm_model, arm, prior);
    std::vector<double> norms(used.size());
    for (std::size_t i = 0; i < used.size(); ++i) norms[i] = r.segment<2>(Eigen::Index(2 * i)).norm();
    std::vector<double> sorted = norms;
    std::nth_element(sorted.begin(), sorted.begin() + std::ptrdiff_t(sorted.size() / 2), sorted.end());
    const double limit = std::max(1.0, 3.0 * sorted[sorted.size() / 2]);
    std::vector<MarkerView> kept;
    for (std::size_t i = 0; i < used.size(); ++i)
      if (norms[i] <= limit) kept.push_back(used[i]);
    if (kept.size() == used.size() || kept.size() < kMinViews) break;
    used = std::move(kept);
    out = fit_views(used, nominal, arm_model, arm, params);
  }
  out.nominal_rms_px = nominal_rms;
  out.rejected = int(views.size() - used.size());
  return out;
}

HandEyeResult calibrate_hand_eye(const TabletopScene& scene, const HandEyeParams& params) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  TabletopScene s = scene;
  s.tokens.clear();
  s.boxes.clear();
  s.markers.clear();
  s.held.reset();
  s.calibration_marker = true;
  s.contacts = true;
  SimWorld world(s);
  const CameraCalibration& nominal = world.nominal_calibration();
  const Arm marker(world.model(), {"j1", "j2", "j3", "j4", "j5"}, "calibration_marker");

  vision::SegmentationParams seg;
  seg.method = vision::SegmentationMethod::hsv_hue;
  seg.hsv = {280.0, 320.0, vision::Band::pass, 90.0, 50.0};  // magenta
  seg.kernel_percent = 0;
  seg.min_area_px = 12;
  seg.max_objects = 1;
  vision::ImageSegmenter segmenter(seg);

  // A grid over the nominal camera's view of the table, at each height, visited row by row in a serpentine.
  std::vector<MarkerView> views;
  int tried = 0, partly_hidden = 0;
  const Eigen::Vector3d eye = nominal.robot_from_camera.translation();
  for (int level = 0; level < params.heights; ++level) {
    const double height = params.heights == 1 ? params.min_height_m
                                              : params.min_height_m + (params.max_height_m - params.min_height_m) * level /
                                                                          double(params.heights - 1);
    for (int row = 0; row < params.rows; ++row)
      for (int c = 0; c < params.columns; ++c) {
        const int col = row % 2 == 0 ? c : params.columns - 1 - c;
        // The grid's pixel, 70 % of the way from the image's centre to its edges (row 0 at the bottom), seen on
        // the horizontal plane at this height.
        const vision::PinholeIntrinsics& k = nominal.intrinsics;
        const double u = k.cx + (-0.7 + 1.4 * col / (params.columns - 1)) * k.cx;
        const double v = k.cy - (-0.7 + 1.4 * row / (params.rows - 1)) * k.cy;
        const Eigen::Vector3d ray = nominal.robot_from_camera.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        if (!(ray.z() < -1e-6)) continue;  // a pixel above the horizon
        const Eigen::Vector3d at = eye + ray * ((s.table_height + height - eye.z()) / ray.z());
        // The finger points down, tilted in the arm's plane (the only tilt a 5-DOF arm has) toward or away from
        // the base, a different way at each posture, and turns the marker away from the arm.
        const Eigen::Vector2d base(0.0, s.arm_base_y);
        const Eigen::Vector2d radial = (at.head<2>() - base).normalized();
        const double tilt = ((tried % 3) - 1) * params.tilt_deg * kDeg;
        const Eigen::Vector3d axis(std::sin(tilt) * radial.x(), std::sin(tilt) * radial.y(), -std::cos(tilt));
        ++tried;
        auto q = world.inverse_kinematics({at, axis});
        if (!q) continue;
        double best = -1.0, roll = (*q)[4];
        for (int step = 0; step < 12; ++step) {
          Eigen::VectorXd r = *q;
          r[4] = world.limits().lower[4] + (world.limits().upper[4] - world.limits().lower[4]) * step / 11.0;
          const double away = (marker.tip(world.model(), r).head<2>() - base).norm();
          if (away > best) best = away, roll = r[4];
        }
        (*q)[4] = roll;
        world.move_to(*q);
        world.wait(params.settle_s);
        const vision::ImageSegmentation found = segmenter.segment(world.render());
        if (found.objects.empty() || found.objects[0].touches_border) continue;
        // Whole, or partly hidden by the arm: the image of a ball is a near-circular ellipse.
        const vision::ImageObject& o = found.objects[0];
        cv::Point2f centre;
        float radius = 0;
        cv::minEnclosingCircle(o.contour, centre, radius);
        const double area = cv::contourArea(o.contour);
        if (!(area > 0.8 * std::numbers::pi * radius * radius)) {
          ++partly_hidden;
          continue;
        }
        views.push_back({world.joints(), o.pixel});
      }
  }
  if (views.size() < 8)
    throw InputError(fmt::format("hand-eye: the camera saw the marker at {} of {} postures; the fit needs 8", views.size(), tried));
  HandEyeResult r = fit_hand_eye(views, nominal, world.model(), params);
  r.postures_tried = tried;
  r.partly_hidden = partly_hidden;
  const CameraCalibration& truth = world.true_calibration();
  std::tie(r.translation_error_m, r.rotation_error_deg) = pose_difference(r.calibration.robot_from_camera, truth.robot_from_camera);
  std::tie(r.nominal_translation_error_m, r.nominal_rotation_error_deg) =
      pose_difference(nominal.robot_from_camera, truth.robot_from_camera);
  r.focal_error_px = std::max(std::abs(r.calibration.intrinsics.fx - truth.intrinsics.fx),
                              std::abs(r.calibration.intrinsics.fy - truth.intrinsics.fy));
  r.principal_point_error_px = std::max(std::abs(r.calibration.intrinsics.cx - truth.intrinsics.cx),
                                        std::abs(r.calibration.intrinsics.cy - truth.intrinsics.cy));
  r.encoder_error_deg = (r.calibration.encoder_offsets - truth.encoder_offsets).cwiseAbs().maxCoeff() / kDeg;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

void write_calibration(const std::filesystem::path& path, const CameraCalibration& c) {
  std::ofstream f(path);
  if (!(f << c.to_json().dump(2) << "\n")) throw InputError(fmt::format("calibration: cannot write '{}'", path.string()));
}

CameraCalibration read_calibration(const std::filesystem::path& path) {
  const nlohmann::json j = config::read_json_file(path);
  return CameraCalibration::from_json(j.contains("calibration") && j.is_object() ? j.at("calibration") : j,
                                      fmt::format("calibration '{}'", path.string()));
}

void WorldSetup::validate() const {
  if (!world.empty()) (void)parse_world_kind(world);
  hand_eye.validate();
}

TabletopScene setup_scene(const std::string& spec, const WorldSetup& setup) {
  setup.validate();
  TabletopScene scene = scene_from_spec(spec);
  if (!setup.world.empty()) put_in_world(scene, parse_world_kind(setup.world));
  return scene;
}

std::string calibrate_world(SimWorld& world, const WorldSetup& setup) {
  setup.validate();
  if (!setup.calibration.empty()) {
    world.set_calibration(read_calibration(setup.calibration));
    return fmt::format("camera and encoders: the calibration in '{}'", setup.calibration.string());
  }
  const std::optional<HandEyeResult> calibrated = calibrate_if_realistic(world.scene(), setup.hand_eye);
  if (!calibrated) return "";
  const HandEyeResult& r = *calibrated;
  world.set_calibration(r.calibration);
  return fmt::format("camera and encoders: calibrated from {} views of the marker, reprojection error {:.2f} px "
                     "(nominal values: {:.2f} px), in {:.1f} s",
                     r.views.size(), r.rms_px, r.nominal_rms_px, r.seconds);
}

std::optional<HandEyeResult> calibrate_if_realistic(const TabletopScene& scene, const HandEyeParams& params) {
  if (scene.world == WorldKind::ideal) return std::nullopt;
  return calibrate_hand_eye(scene, params);
}

double calibrate_before_looking(SimWorld& world, const HandEyeParams& params) {
  const std::optional<HandEyeResult> r = calibrate_if_realistic(world.scene(), params);
  if (!r) return 0.0;
  world.set_calibration(r->calibration);
  return r->translation_error_m;
}

CameraCalibration carry_calibration(const CameraCalibration& calibrated, const CameraCalibration& nominal_then,
                                    const CameraCalibration& nominal_now) {
  const vision::PinholeIntrinsics &a = nominal_then.intrinsics, &b = nominal_now.intrinsics;
  if (std::abs(a.fx - b.fx) > 1e-9 || std::abs(a.fy - b.fy) > 1e-9 || std::abs(a.cx - b.cx) > 1e-9 ||
      std::abs(a.cy - b.cy) > 1e-9)
    throw InputError(fmt::format("carry calibration: the nominal intrinsics differ (fx {} against {}, cx {} against {}): "
                                 "not the same camera",
                                 a.fx, b.fx, a.cx, b.cx));
  CameraCalibration out = calibrated;
  out.robot_from_camera =
      nominal_now.robot_from_camera * (nominal_then.robot_from_camera.inverse() * calibrated.robot_from_camera);
  return out;
}

double carry_calibration_to(SimWorld& world, const SimWorld& from) {
  if (world.scene().world == WorldKind::ideal) return 0.0;
  if (from.scene().world != world.scene().world ||
      config::to_json(from.scene().imperfections) != config::to_json(world.scene().imperfections))
    throw InputError("carry calibration: the two worlds' cameras differ (their imperfections are not the same)");
  world.set_calibration(carry_calibration(from.calibration(), from.nominal_calibration(), world.nominal_calibration()));
  return (world.calibration().robot_from_camera.translation() - world.true_calibration().robot_from_camera.translation())
      .norm();
}

}  // namespace ris::sim
