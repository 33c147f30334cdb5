#include "ris/vision/box_sight.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

#include "ris/core/error.h"

namespace ris::vision {

std::optional<Eigen::Vector3d> seen_point(const BoxShape& box, const CameraModel& camera) {
  const Eigen::Vector3d& h = box.half_extents;
  if (!h.allFinite() || h.minCoeff() <= 0.0)
    throw InputError(fmt::format("box sight: half extents ({}, {}, {}) m must be finite and positive", h.x(), h.y(), h.z()));
  camera.intrinsics.validate();
  const Eigen::Isometry3d box_from_camera = box.robot_from_box.inverse() * camera.robot_from_camera;
  const Eigen::Isometry3d camera_from_box = box_from_camera.inverse();
  // The pixels the box can cover: the bounding rectangle of its corners' projections.
  const PinholeIntrinsics& k = camera.intrinsics;
  double u0 = std::numeric_limits<double>::max(), v0 = u0, u1 = -u0, v1 = -u0;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1 ? 1 : -1) * h.x(), (c & 2 ? 1 : -1) * h.y(), (c & 4 ? 1 : -1) * h.z());
    const Eigen::Vector3d p = camera_from_box * corner;
    if (p.z() <= 1e-6) return std::nullopt;  // (partly) behind the camera: not a view the segmenter measures
    const Eigen::Vector2d px = k.project(p);
    u0 = std::min(u0, px.x()), u1 = std::max(u1, px.x()), v0 = std::min(v0, px.y()), v1 = std::max(v1, px.y());
  }
  const int ua = std::max(0, int(std::floor(u0))), ub = std::min(camera.image.width - 1, int(std::ceil(u1)));
  const int va = std::max(0, int(std::floor(v0))), vb = std::min(camera.image.height - 1, int(std::ceil(v1)));
  if (ua > ub || va > vb) return std::nullopt;
  // Each pixel's ray (camera frame: origin 0, direction ((u − cx) / fx, (v − cy) / fy, 1), so the ray parameter
  // is the depth along the optical axis) against the box's slabs, in the box's frame.
  const Eigen::Vector3d origin = box_from_camera.translation();
  const Eigen::Matrix3d rotation = box_from_camera.linear();
  double sum_u = 0.0, sum_v = 0.0;
  std::vector<double> depths;
  depths.reserve(std::size_t(ub - ua + 1) * std::size_t(vb - va + 1));
  for (int v = va; v <= vb; ++v) {
    for (int u = ua; u <= ub; ++u) {
      const Eigen::Vector3d d = rotation * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double near = 0.0, far = std::numeric_limits<double>::max();
      for (int a = 0; a < 3 && near <= far; ++a) {
        if (std::abs(d[a]) < 1e-12) {
          if (std::abs(origin[a]) > h[a]) far = -1.0;  // parallel to the slab and outside it
          continue;
        }
        double t0 = (-h[a] - origin[a]) / d[a], t1 = (h[a] - origin[a]) / d[a];
        if (t0 > t1) std::swap(t0, t1);
        near = std::max(near, t0);
        far = std::min(far, t1);
      }
      if (near > far || near <= 0.0) continue;
      sum_u += u;
      sum_v += v;
      depths.push_back(near);
    }
  }
  if (depths.empty()) return std::nullopt;
  const double n = double(depths.size());
  const auto mid = depths.begin() + std::ptrdiff_t(depths.size() / 2);
  std::nth_element(depths.begin(), mid, depths.end());
  return camera.robot_from_camera * k.deproject(sum_u / n, sum_v / n, *mid);
}

std::optional<Eigen::Vector3d> centre_seen_at(const Eigen::Vector3d& seen, BoxShape box, const CameraModel& camera,
                                              std::optional<double> rest_z) {
  if (!seen.allFinite()) throw InputError("box sight: the seen point is not finite");
  if (rest_z) box.robot_from_box.translation().z() = *rest_z;
  // The measured point moves with the box almost one to one (it shifts only as the view of the box changes), so
  // the iteration contracts quickly; 0.05 mm is far below what a camera resolves.
  for (int iteration = 0; iteration < 20; ++iteration) {
    const std::optional<Eigen::Vector3d> at = seen_point(box, camera);
    if (!at) return std::nullopt;
    Eigen::Vector3d step = seen - *at;
    if (rest_z) step.z() = 0.0;
    box.robot_from_box.translation() += step;
    if (step.norm() < 5e-5) break;
  }
  return box.robot_from_box.translation();
}

}  // namespace ris::vision
