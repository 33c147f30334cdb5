#include "ris/sim/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "ris/core/error.h"
#include "ris/core/seed.h"

namespace ris::sim {

WorldKind parse_world_kind(const std::string& name) { return kWorldKinds.parse(name, "world"); }

namespace {
void in_range(const char* what, const char* name, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi))
    throw InputError(fmt::format("{}: {} = {} must be in [{}, {}]", what, name, value, lo, hi));
}
void probability(const char* what, const char* name, double value) { in_range(what, name, value, 0.0, 1.0); }
}  // namespace

void DepthNoiseParams::validate() const {
  constexpr const char* w = "imperfections.depth";
  in_range(w, "axial_sigma_m", axial_sigma_m, 0.0, 0.1);
  in_range(w, "axial_quadratic_m_per_m2", axial_quadratic_m_per_m2, 0.0, 0.1);
  in_range(w, "axial_reference_m", axial_reference_m, 0.0, 10.0);
  in_range(w, "lateral_sigma_px", lateral_sigma_px, 0.0, 10.0);
  in_range(w, "disparity_focal_px", disparity_focal_px, 10.0, 10000.0);
  in_range(w, "baseline_m", baseline_m, 0.0, 1.0);
  in_range(w, "disparity_step_px", disparity_step_px, 0.0, 4.0);
  in_range(w, "edge_threshold_m", edge_threshold_m, 1e-4, 1.0);
  probability(w, "edge_dropout", edge_dropout);
  probability(w, "flying_pixel", flying_pixel);
  if (edge_dropout + flying_pixel > 1.0)
    throw InputError(fmt::format("{}: edge_dropout + flying_pixel = {} + {} must be at most 1", w, edge_dropout, flying_pixel));
  probability(w, "dark_luminance", dark_luminance);
  probability(w, "dark_dropout", dark_dropout);
  in_range(w, "specular_cone_deg", specular_cone_deg, 0.0, 45.0);
  probability(w, "specular_dropout", specular_dropout);
  in_range(w, "min_range_m", min_range_m, 0.0, 100.0);
  if (!(max_range_m > min_range_m && max_range_m <= 100.0))
    throw InputError(fmt::format("{}: max_range_m = {} must be in ({}, 100] (above min_range_m)", w, max_range_m, min_range_m));
}

void ColorNoiseParams::validate() const {
  constexpr const char* w = "imperfections.colour";
  in_range(w, "blur_sigma_px", blur_sigma_px, 0.0, 10.0);
  in_range(w, "vignetting", vignetting, 0.0, 0.95);
  in_range(w, "exposure_sigma", exposure_sigma, 0.0, 0.5);
  in_range(w, "white_balance_sigma", white_balance_sigma, 0.0, 0.5);
  in_range(w, "drift_correlation", drift_correlation, 0.0, 0.999);
  in_range(w, "shot_noise_dn", shot_noise_dn, 0.0, 10.0);
  in_range(w, "read_noise_dn", read_noise_dn, 0.0, 50.0);
}

void CalibrationErrorParams::validate() const {
  constexpr const char* w = "imperfections.calibration";
  in_range(w, "camera_translation_m", camera_translation_m, 0.0, 0.2);
  in_range(w, "camera_rotation_deg", camera_rotation_deg, 0.0, 10.0);
  in_range(w, "intrinsics_fraction", intrinsics_fraction, 0.0, 0.1);
  in_range(w, "encoder_offset_deg", encoder_offset_deg, 0.0, 5.0);
}

void Imperfections::validate() const {
  depth.validate();
  color.validate();
  calibration.validate();
}

// ---- calibration ------------------------------------------------------------------------------------------------

nlohmann::json CameraCalibration::to_json() const {
  return {{"intrinsics", intrinsics.to_json()},
          {"robot_from_camera", vision::transform_to_json(robot_from_camera)},
          {"encoder_offsets_rad", std::vector<double>(encoder_offsets.data(), encoder_offsets.data() + encoder_offsets.size())}};
}

CameraCalibration CameraCalibration::from_json(const nlohmann::json& j, const std::string& path) {
  if (!j.is_object()) config::fail(path, "an object", config::describe(&j));
  CameraCalibration c;
  for (const auto& [key, value] : j.items())
    if (key != "intrinsics" && key != "robot_from_camera" && key != "encoder_offsets_rad")
      config::fail(path + "." + key, "intrinsics, robot_from_camera or encoder_offsets_rad", "an unknown field");
  if (!j.contains("intrinsics")) config::fail(path + ".intrinsics", "a value (the field is required)", "missing");
  if (!j.contains("robot_from_camera")) config::fail(path + ".robot_from_camera", "a value (the field is required)", "missing");
  c.intrinsics = vision::PinholeIntrinsics::from_json(j.at("intrinsics"), path + ".intrinsics");
  c.intrinsics.validate();
  c.robot_from_camera = vision::transform_from_json(j.at("robot_from_camera"));
  if (j.contains("encoder_offsets_rad")) {
    std::vector<double> offsets;
    config::read_value(j.at("encoder_offsets_rad"), path + ".encoder_offsets_rad", offsets);
    for (const double o : offsets)
      if (!(std::abs(o) < 0.5))
        throw InputError(fmt::format("{}.encoder_offsets_rad: {} rad is not a small offset (|offset| < 0.5)", path, o));
    c.encoder_offsets = Eigen::Map<const Eigen::VectorXd>(offsets.data(), Eigen::Index(offsets.size()));
  }
  return c;
}

vision::PinholeIntrinsics CalibrationErrors::true_intrinsics(const vision::PinholeIntrinsics& nominal) const {
  vision::PinholeIntrinsics t = nominal;
  t.fx *= fx_scale;
  t.fy *= fy_scale;
  t.cx += cx_shift_px;
  t.cy += cy_shift_px;
  return t;
}

CameraCalibration CameraCalibration::at_scale(double factor) const {
  if (!(factor > 0.0 && factor <= 4.0)) throw InputError(fmt::format("calibration: scale {} must be in (0, 4]", factor));
  CameraCalibration c = *this;
  c.intrinsics.fx *= factor;
  c.intrinsics.fy *= factor;
  c.intrinsics.cx = (intrinsics.cx + 0.5) * factor - 0.5;
  c.intrinsics.cy = (intrinsics.cy + 0.5) * factor - 0.5;
  return c;
}

CalibrationErrors draw_calibration_errors(const Imperfections& imp, int width, int height, int joints) {
  imp.validate();
  const CalibrationErrorParams& p = imp.calibration;
  std::mt19937_64 rng(derive_seed(imp.seed, "calibration errors"));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto direction = [&] {
    Eigen::Vector3d d;
    do d = {normal(rng), normal(rng), normal(rng)};
    while (d.norm() < 1e-9);
    return d.normalized();
  };
  const auto magnitude = [&](double max) { return max * (0.5 + 0.5 * unit(rng)); };
  const auto signed_magnitude = [&](double max) { return (unit(rng) < 0.5 ? -1.0 : 1.0) * magnitude(max); };
  CalibrationErrors e;
  e.camera_pose_error.translation() = direction() * magnitude(p.camera_translation_m);
  e.camera_pose_error.linear() =
      Eigen::AngleAxisd(magnitude(p.camera_rotation_deg) * std::numbers::pi / 180.0, direction()).toRotationMatrix();
  e.fx_scale = 1.0 + signed_magnitude(p.intrinsics_fraction);
  e.fy_scale = e.fx_scale * (1.0 + 0.1 * signed_magnitude(p.intrinsics_fraction));  // nearly square pixels
  e.cx_shift_px = signed_magnitude(p.intrinsics_fraction) * width;
  e.cy_shift_px = signed_magnitude(p.intrinsics_fraction) * height;
  e.encoder_offsets.resize(joints);
  for (int j = 0; j < joints; ++j) {
    const double offset = (2.0 * unit(rng) - 1.0) * p.encoder_offset_deg * std::numbers::pi / 180.0;
    e.encoder_offsets[j] = j >= 1 && j <= 3 ? offset : 0.0;  // the pitch joints j2, j3, j4
  }
  return e;
}

// ---- the sensor -------------------------------------------------------------------------------------------------

SensorModel::SensorModel(DepthNoiseParams depth, ColorNoiseParams color, std::uint64_t seed)
    : depth_(depth), color_(color), seed_(seed) {
  depth_.validate();
  color_.validate();
}

void SensorModel::apply(const vision::Frame& ideal, const vision::PinholeIntrinsics& rendered,
                        const vision::PinholeIntrinsics& truth, vision::Frame& out,
                        const std::optional<Eigen::Vector4d>& shiny) {
  const int w = ideal.bgr.cols, h = ideal.bgr.rows;
  if (ideal.bgr.type() != CV_8UC3 || ideal.depth.type() != CV_32FC1 || ideal.depth.size() != ideal.bgr.size())
    throw InputError("sensor model: the ideal frame needs BGR and metric depth images of one size");
  const double scale = w / 640.0;  // parameters in pixels are given for 640 px wide images
  cv::RNG rng(derive_seed(seed_, frame_));

  // Exposure and white balance: AR(1) drifts, started from their stationary spread at frame 0.
  {
    const double rho = frame_ == 0 ? 0.0 : color_.drift_correlation, innovation = std::sqrt(1.0 - rho * rho);
    exposure_ = rho * exposure_ + innovation * color_.exposure_sigma * rng.gaussian(1.0);
    for (double& g : white_balance_) g = rho * g + innovation * color_.white_balance_sigma * rng.gaussian(1.0);
  }

  // The true camera's pixel (u, v) sees the rendered pixel (map_x, map_y).
  const std::array<double, 8> intrinsics = {truth.fx, truth.fy, truth.cx, truth.cy,
                                             rendered.fx, rendered.fy, rendered.cx, rendered.cy};
  if (map_x_.size() != ideal.bgr.size() || map_for_ != intrinsics) {
    map_x_.create(h, w, CV_32FC1);
    map_y_.create(h, w, CV_32FC1);
    for (int v = 0; v < h; ++v) {
      auto* mx = map_x_.ptr<float>(v);
      auto* my = map_y_.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        mx[u] = float(rendered.fx / truth.fx * (u - truth.cx) + rendered.cx);
        my[u] = float(rendered.fy / truth.fy * (v - truth.cy) + rendered.cy);
      }
    }
    vignette_.create(h, w, CV_32FC1);
    const double corner2 = truth.cx * truth.cx + truth.cy * truth.cy + 0.25 * (w * w + h * h);
    for (int v = 0; v < h; ++v) {
      auto* g = vignette_.ptr<float>(v);
      for (int u = 0; u < w; ++u) {
        const double r2 = ((u - truth.cx) * (u - truth.cx) + (v - truth.cy) * (v - truth.cy)) / (0.5 * corner2);
        g[u] = float(1.0 - color_.vignetting * std::min(1.0, r2));
      }
    }
    map_for_ = intrinsics;
  }
  cv::remap(ideal.bgr, bgr_, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  // Lateral noise: depth read at a displaced pixel.
  depth_x_.create(h, w, CV_32FC1);
  depth_y_.create(h, w, CV_32FC1);
  const double lateral = depth_.lateral_sigma_px * scale;
  rng.fill(depth_x_, cv::RNG::NORMAL, 0.0, lateral);
  rng.fill(depth_y_, cv::RNG::NORMAL, 0.0, lateral);
  cv::add(depth_x_, map_x_, depth_x_);
  cv::add(depth_y_, map_y_, depth_y_);
  cv::remap(ideal.depth, z_, depth_x_, depth_y_, cv::INTER_NEAREST, cv::BORDER_CONSTANT, cv::Scalar(0));

  // Depth.
  noise_.create(h, w, CV_32FC1);
  rng.fill(noise_, cv::RNG::NORMAL, 0.0, 1.0);
  uniform_.create(h, w, CV_32FC2);
  rng.fill(uniform_, cv::RNG::UNIFORM, 0.0, 1.0);
  out.depth.create(h, w, CV_32FC1);
  const double fb = depth_.disparity_focal_px * depth_.baseline_m;  // disparity × depth [px·m]
  const double shadow_fb = truth.fx * depth_.baseline_m;           // the same in this image's pixels
  const Eigen::Vector3d projector(depth_.baseline_m, 0.0, 0.0);
  const double cos_cone = std::cos(depth_.specular_cone_deg * std::numbers::pi / 180.0);
  shadow_row_.resize(std::size_t(w));
  for (int v = 0; v < h; ++v) {
    const float* z = z_.ptr<float>(v);
    const float* up = z_.ptr<float>(std::max(v - 1, 0));
    const float* down = z_.ptr<float>(std::min(v + 1, h - 1));
    const float* n = noise_.ptr<float>(v);
    const auto* r = uniform_.ptr<cv::Vec2f>(v);
    const auto* c = bgr_.ptr<cv::Vec3b>(v);
    float* o = out.depth.ptr<float>(v);
    // The projector's shadow: scanning from +x, a pixel whose projector column lies right of one already passed
    // is hidden from the projector.
    if (depth_.projector_shadow && depth_.baseline_m > 0) {
      double min_column = INFINITY;
      for (int u = w - 1; u >= 0; --u) {
        if (!(z[u] > 0)) {
          shadow_row_[std::size_t(u)] = 0;
          continue;
        }
        const double column = u - shadow_fb / z[u];
        shadow_row_[std::size_t(u)] = column > min_column + 0.25 ? 1.0f : 0.0f;
        min_column = std::min(min_column, column);
      }
    }
    for (int u = 0; u < w; ++u) {
      double zu = z[u];
      o[u] = 0.0f;
      if (!(zu > 0)) continue;
      if (depth_.projector_shadow && shadow_row_[std::size_t(u)] > 0) continue;
      // A depth edge: a 4-neighbour much nearer or farther, or without a reading.
      double lo = zu, hi = zu;
      bool hole = false;
      for (const float q : {u > 0 ? z[u - 1] : z[u], u + 1 < w ? z[u + 1] : z[u], up[u], down[u]}) {
        if (q > 0) {
          lo = std::min(lo, double(q));
          hi = std::max(hi, double(q));
        } else {
          hole = true;
        }
      }
      const bool step = hi - lo > depth_.edge_threshold_m;
      if (step || hole) {
        const double p = r[u][0];
        if (p < depth_.edge_dropout) continue;
        if (step && p < depth_.edge_dropout + depth_.flying_pixel)  // between the two surfaces
          zu = lo + (hi - lo) * (p - depth_.edge_dropout) / depth_.flying_pixel;
      }
      const double luminance = (0.114 * c[u][0] + 0.587 * c[u][1] + 0.299 * c[u][2]) / 255.0;
      if (luminance < depth_.dark_luminance && r[u][1] < depth_.dark_dropout) continue;
      if (shiny && r[u][1] < depth_.specular_dropout) {
        // On the shiny plane, facing the bisector of the projector and the camera: flooded.
        const Eigen::Vector3d p = truth.deproject(u, v, zu);
        if (std::abs(shiny->head<3>().dot(p) + (*shiny)[3]) < 0.003) {
          const Eigen::Vector3d to_camera = -p.normalized(), to_projector = (projector - p).normalized();
          const Eigen::Vector3d half = (to_camera + to_projector).normalized();
          if (std::abs(shiny->head<3>().dot(half)) > cos_cone) continue;
        }
      }
      zu += depth_.axial_sigma(zu) * n[u];
      if (depth_.disparity_step_px > 0 && zu > 0) {
        const double d = std::round(fb / zu / depth_.disparity_step_px) * depth_.disparity_step_px;
        zu = d > 0 ? fb / d : 0.0;
      }
      if (zu < depth_.min_range_m || zu > depth_.max_range_m) continue;
      o[u] = float(zu);
    }
  }

  // Colour.
  if (color_.blur_sigma_px > 0) cv::GaussianBlur(bgr_, bgr_, cv::Size(0, 0), color_.blur_sigma_px * scale);
  colour_noise_.create(h, w, CV_32FC3);
  rng.fill(colour_noise_, cv::RNG::NORMAL, 0.0, 1.0);
  out.bgr.create(h, w, CV_8UC3);
  const double gain = 1.0 + exposure_;
  const std::array<double, 3> channel = {gain * (1.0 + white_balance_[0]), gain * (1.0 + white_balance_[1]),
                                         gain * (1.0 + white_balance_[2])};
  const double read2 = color_.read_noise_dn * color_.read_noise_dn;
  for (int v = 0; v < h; ++v) {
    const auto* c = bgr_.ptr<cv::Vec3b>(v);
    const float* g = vignette_.ptr<float>(v);
    const auto* n = colour_noise_.ptr<cv::Vec3f>(v);
    auto* o = out.bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < w; ++u)
      for (int k = 0; k < 3; ++k) {
        const double signal = c[u][k] * g[u] * channel[std::size_t(k)];
        const double value = signal + std::sqrt(color_.shot_noise_dn * std::max(signal, 0.0) + read2) * n[u][k];
        o[u][k] = cv::saturate_cast<unsigned char>(value);
      }
  }
  ++frame_;
}

}  // namespace ris::sim
