#include "ris/vision/camera.h"

#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numbers>

#include "ris/core/error.h"

namespace ris::vision {

void PinholeIntrinsics::validate() const {
  for (const auto& [name, value] : {std::pair{"fx", fx}, std::pair{"fy", fy}}) {
    if (!std::isfinite(value) || value <= 0.0)
      throw InputError(fmt::format("camera intrinsics: {} = {} must be a positive focal length in pixels", name, value));
  }
  for (const auto& [name, value] : {std::pair{"cx", cx}, std::pair{"cy", cy}}) {
    if (!std::isfinite(value))
      throw InputError(fmt::format("camera intrinsics: {} = {} must be a finite principal point in pixels", name, value));
  }
}

PinholeIntrinsics PinholeIntrinsics::from_fovy(int width, int height, double fovy_deg) {
  if (width <= 0 || height <= 0)
    throw InputError(fmt::format("camera intrinsics: image size {}x{} must be positive", width, height));
  if (!(fovy_deg > 0.0 && fovy_deg < 180.0))
    throw InputError(fmt::format("camera intrinsics: fovy = {} deg must be in (0, 180)", fovy_deg));
  const double f = 0.5 * height / std::tan(0.5 * fovy_deg * std::numbers::pi / 180.0);
  return {f, f, 0.5 * (width - 1), 0.5 * (height - 1)};
}

Eigen::Isometry3d transform_from_json(const nlohmann::json& j) {
  std::vector<double> v;
  if (j.is_array() && j.size() == 16) {
    for (const auto& x : j) {
      if (!x.is_number()) throw InputError("transform: every entry must be a number, got " + x.dump());
      v.push_back(x.get<double>());
    }
  } else if (j.is_array() && j.size() == 4) {
    for (const auto& row : j) {
      if (!row.is_array() || row.size() != 4) throw InputError("transform: each of the 4 rows needs 4 numbers, got " + row.dump());
      for (const auto& x : row) {
        if (!x.is_number()) throw InputError("transform: every entry must be a number, got " + x.dump());
        v.push_back(x.get<double>());
      }
    }
  } else {
    throw InputError("transform: expected a 4x4 homogeneous matrix (16 numbers row-major, or 4 rows of 4), got " +
                     j.dump());
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<std::size_t>(4 * r + c)];
  if (!m.allFinite()) throw InputError("transform: entries must be finite");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw InputError(fmt::format("transform: last row must be 0 0 0 1, got {} {} {} {}", m(3, 0), m(3, 1), m(3, 2), m(3, 3)));
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 || r.determinant() < 0.0)
    throw InputError("transform: the upper-left 3x3 block is not a rotation matrix");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

nlohmann::json transform_to_json(const Eigen::Isometry3d& t) {
  nlohmann::json rows = nlohmann::json::array();
  const Eigen::Matrix4d m = t.matrix();
  for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
  return rows;
}

}  // namespace ris::vision
