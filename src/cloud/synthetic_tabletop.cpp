#include "ris/cloud/synthetic_tabletop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "ris/core/error.h"

namespace ris::cloud {

namespace {

[[noreturn]] void bad_field(const std::string& field, double value, const std::string& expected) {
  throw InputError("SyntheticTabletopParams." + field + " = " + nlohmann::json(value).dump() + ": expected " +
                   expected);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// A ray o + t d in the world frame; t is the depth along the optical axis (d is the pixel's ray with d_c.z = 1).
struct Ray {
  Eigen::Vector3d o, d;
};

// The smallest positive root of a t² + b t + c = 0, or +inf.
double nearest_root(double a, double b, double c) {
  const double disc = b * b - 4.0 * a * c;
  if (disc < 0.0 || a <= 0.0) return kInf;
  const double s = std::sqrt(disc);
  const double t0 = (-b - s) / (2.0 * a);
  const double t1 = (-b + s) / (2.0 * a);
  if (t0 > 0.0) return t0;
  if (t1 > 0.0) return t1;
  return kInf;
}

struct Box {
  Eigen::Vector3d centre;
  Eigen::Vector3d half;  // half extents in the box frame
  double yaw;            // about world z
  double hit(const Ray& r) const {
    const Eigen::Matrix3d to_box = Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d o = to_box * (r.o - centre);
    const Eigen::Vector3d d = to_box * r.d;
    double t_near = -kInf, t_far = kInf;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-15) {
        if (std::abs(o[k]) > half[k]) return kInf;
        continue;
      }
      double t0 = (-half[k] - o[k]) / d[k];
      double t1 = (half[k] - o[k]) / d[k];
      if (t0 > t1) std::swap(t0, t1);
      t_near = std::max(t_near, t0);
      t_far = std::min(t_far, t1);
    }
    if (t_near > t_far || t_far <= 0.0) return kInf;
    return t_near > 0.0 ? t_near : kInf;  // the camera is outside the box
  }
};

struct Sphere {
  Eigen::Vector3d centre;
  double radius;
  double hit(const Ray& r) const {
    const Eigen::Vector3d oc = r.o - centre;
    return nearest_root(r.d.squaredNorm(), 2.0 * r.d.dot(oc), oc.squaredNorm() - radius * radius);
  }
};

// Upright on the table: axis along world z from base.z to base.z + height.
struct Cylinder {
  Eigen::Vector3d base;
  double radius, height;
  double hit(const Ray& r) const {
    double best = kInf;
    // Side.
    const Eigen::Vector2d o = (r.o - base).head<2>();
    const Eigen::Vector2d d = r.d.head<2>();
    const double a = d.squaredNorm();
    const double b = 2.0 * d.dot(o);
    const double c = o.squaredNorm() - radius * radius;
    const double disc = b * b - 4.0 * a * c;
    if (a > 0.0 && disc >= 0.0) {
      const double s = std::sqrt(disc);
      for (const double t : {(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)}) {
        const double z = r.o.z() + t * r.d.z() - base.z();
        if (t > 0.0 && z >= 0.0 && z <= height) {
          best = std::min(best, t);
          break;
        }
      }
    }
    // Top cap.
    if (r.d.z() != 0.0) {
      const double t = (base.z() + height - r.o.z()) / r.d.z();
      const Eigen::Vector3d p = r.o + t * r.d;
      if (t > 0.0 && (p - base).head<2>().squaredNorm() <= radius * radius) best = std::min(best, t);
    }
    return best;
  }
};

}  // namespace

void SyntheticTabletopParams::validate() const {
  if (width < 2) bad_field("width", width, ">= 2 px");
  if (height < 2) bad_field("height", height, ">= 2 px");
  intrinsics.validate();
  if (!(std::isfinite(camera_height_m) && camera_height_m > 0.0)) {
    bad_field("camera_height_m", camera_height_m, "a finite height > 0 m");
  }
  if (!(camera_pitch_deg > 0.0 && camera_pitch_deg <= 90.0)) bad_field("camera_pitch_deg", camera_pitch_deg, "(0, 90] deg");
  if (!(std::isfinite(table_width_m) && table_width_m > 0.0)) bad_field("table_width_m", table_width_m, "> 0 m");
  if (!std::isfinite(table_near_m)) bad_field("table_near_m", table_near_m, "a finite distance [m]");
  if (!(std::isfinite(table_far_m) && table_far_m > table_near_m)) {
    bad_field("table_far_m", table_far_m, "a finite distance > table_near_m");
  }
  if (!(object_jitter_m >= 0.0 && object_jitter_m <= 0.04)) bad_field("object_jitter_m", object_jitter_m, "[0, 0.04] m");
  if (!(std::isfinite(depth_noise) && depth_noise >= 0.0)) bad_field("depth_noise", depth_noise, ">= 0 1/m");
  if (!(dropout_fraction >= 0.0 && dropout_fraction < 1.0)) bad_field("dropout_fraction", dropout_fraction, "[0, 1)");
  if (!(std::isfinite(min_range_m) && min_range_m >= 0.0)) bad_field("min_range_m", min_range_m, ">= 0 m");
  if (!(std::isfinite(max_range_m) && max_range_m > min_range_m)) bad_field("max_range_m", max_range_m, "> min_range_m");
  if (!(std::isfinite(color_noise) && color_noise >= 0.0)) bad_field("color_noise", color_noise, ">= 0");
}

SyntheticTabletop make_synthetic_tabletop(const SyntheticTabletopParams& params) {
  params.validate();
  std::mt19937_64 rng(params.seed);
  std::uniform_real_distribution<double> jitter(-params.object_jitter_m, params.object_jitter_m);
  std::uniform_real_distribution<double> yaw(0.0, std::numbers::pi / 2.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);

  SyntheticTabletop out;
  out.intrinsics = params.intrinsics;
  const vision::PinholeIntrinsics& k = params.intrinsics;

  // Camera pose: columns of R are the optical axes in the world frame.
  const double pitch = params.camera_pitch_deg * std::numbers::pi / 180.0;
  const double s = std::sin(pitch), c = std::cos(pitch);
  Eigen::Matrix3d world_R_camera;
  world_R_camera.col(0) = Eigen::Vector3d(1.0, 0.0, 0.0);  // x right
  world_R_camera.col(1) = Eigen::Vector3d(0.0, -s, -c);    // y down (in the image)
  world_R_camera.col(2) = Eigen::Vector3d(0.0, c, -s);     // z forward, pitched down
  const Eigen::Vector3d origin(0.0, 0.0, params.camera_height_m);
  out.world_from_camera.linear() = world_R_camera;
  out.world_from_camera.translation() = origin;
  const Eigen::Isometry3d camera_from_world = out.world_from_camera.inverse();
  // The table top z = 0 in the camera frame: n_c = R^T (0, 0, 1), d = height.
  out.table_plane << world_R_camera.transpose() * Eigen::Vector3d::UnitZ(), params.camera_height_m;

  // The scene, placed by the seed.
  Box box{};
  Sphere sphere{};
  Cylinder cylinder{};
  if (params.objects) {
    const Eigen::Vector3d half(0.06, 0.04, 0.05);
    box = {Eigen::Vector3d(-0.22 + jitter(rng), 0.45 + jitter(rng), half.z()), half, yaw(rng)};
    sphere = {Eigen::Vector3d(0.0 + jitter(rng), 0.52 + jitter(rng), 0.05), 0.05};
    cylinder = {Eigen::Vector3d(0.22 + jitter(rng), 0.45 + jitter(rng), 0.0), 0.04, 0.15};
    const auto truth = [&](const char* name, int label, const Eigen::Vector3d& centre, std::array<std::uint8_t, 3> rgb) {
      SyntheticObjectTruth t;
      t.name = name;
      t.label = label;
      t.shape_centre = camera_from_world * centre;
      t.color = rgb;
      return t;
    };
    out.objects.push_back(truth("box", 1, box.centre, {200, 40, 40}));
    out.objects.push_back(truth("sphere", 2, sphere.centre, {40, 170, 60}));
    out.objects.push_back(truth("cylinder", 3, cylinder.base + Eigen::Vector3d(0.0, 0.0, cylinder.height / 2.0),
                                {40, 70, 200}));
  }
  const std::array<std::uint8_t, 3> table_rgb = {150, 120, 90};

  const auto w = static_cast<std::size_t>(params.width);
  const auto h = static_cast<std::size_t>(params.height);
  out.cloud.resize(static_cast<pcl::uindex_t>(w), static_cast<pcl::uindex_t>(h));
  out.cloud.is_dense = false;
  out.labels.assign(w * h, -1);
  std::vector<Eigen::Vector3d> sums(out.objects.size(), Eigen::Vector3d::Zero());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto noisy_channel = [&](std::uint8_t v) {
    const double x = std::round(static_cast<double>(v) + params.color_noise * gauss(rng));
    return static_cast<std::uint8_t>(std::clamp(x, 0.0, 255.0));
  };

  for (std::size_t v = 0; v < h; ++v) {
    for (std::size_t u = 0; u < w; ++u) {
      const Eigen::Vector3d d_camera((static_cast<double>(u) - k.cx) / k.fx, (static_cast<double>(v) - k.cy) / k.fy, 1.0);
      const Ray ray{origin, world_R_camera * d_camera};
      // Nearest hit: t is the depth z along the optical axis.
      double t = kInf;
      int label = -1;
      if (ray.d.z() < 0.0) {
        const double t_table = -origin.z() / ray.d.z();
        const Eigen::Vector3d p = origin + t_table * ray.d;
        if (std::abs(p.x()) <= params.table_width_m / 2.0 && p.y() >= params.table_near_m && p.y() <= params.table_far_m) {
          t = t_table;
          label = 0;
        }
      }
      if (params.objects) {
        const double hits[3] = {box.hit(ray), sphere.hit(ray), cylinder.hit(ray)};
        for (int o = 0; o < 3; ++o) {
          if (hits[o] < t) {
            t = hits[o];
            label = o + 1;
          }
        }
      }
      pcl::PointXYZRGB& pt = out.cloud[v * w + u];
      pt.x = pt.y = pt.z = nan;
      pt.r = pt.g = pt.b = 0;
      if (label < 0 || t < params.min_range_m || t > params.max_range_m) continue;
      out.labels[v * w + u] = label;
      if (label > 0) {
        sums[static_cast<std::size_t>(label - 1)] += t * d_camera;
        ++out.objects[static_cast<std::size_t>(label - 1)].visible_pixels;
      }
      // Kinect-like depth noise along the ray, then random dropouts.
      const double z = t + params.depth_noise * t * t * gauss(rng);
      const bool dropped = unit(rng) < params.dropout_fraction;
      const std::array<std::uint8_t, 3>& rgb = label == 0 ? table_rgb : out.objects[static_cast<std::size_t>(label - 1)].color;
      const std::uint8_t r = noisy_channel(rgb[0]), g = noisy_channel(rgb[1]), b = noisy_channel(rgb[2]);
      if (dropped) continue;
      const Eigen::Vector3d p = z * d_camera;
      pt.x = static_cast<float>(p.x());
      pt.y = static_cast<float>(p.y());
      pt.z = static_cast<float>(p.z());
      pt.r = r;
      pt.g = g;
      pt.b = b;
    }
  }
  for (std::size_t o = 0; o < out.objects.size(); ++o) {
    if (out.objects[o].visible_pixels > 0) {
      out.objects[o].visible_centroid = sums[o] / static_cast<double>(out.objects[o].visible_pixels);
    }
  }
  return out;
}

}  // namespace ris::cloud
