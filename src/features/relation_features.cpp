#include "ris/features/relation_features.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"

namespace ris::features {

const FeatureSchema& relation_schema() {
  static const FeatureSchema s({{"offset_x", "widths", -10.0, 10.0, false},
                                {"offset_y", "widths", -10.0, 10.0, false},
                                {"distance", "widths", 0.0, 15.0, false},
                                {"approach", "widths", -15.0, 15.0, false},
                                {"rise", "m", -0.05, 0.05, false},
                                {"along", "", -1.0, 2.0, false},
                                {"across", "widths", 0.0, 10.0, false}});
  return s;
}

namespace {
void check(const Placement& p, const char* what) {
  if (!p.centre.allFinite() || !std::isfinite(p.width_m))
    throw InputError(fmt::format("relation features: the {} has a non-finite position or width", what));
}
}  // namespace

Eigen::VectorXd relation_features(const Placement& before, const Placement& after, const std::vector<Placement>& references) {
  if (references.empty() || references.size() > 2)
    throw InputError(fmt::format("relation features: {} reference objects; a relation has 1 or 2", references.size()));
  check(before, "object before");
  check(after, "object after");
  double width = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& r : references) {
    check(r, "reference");
    if (!(r.width_m > 0.0))
      throw InputError(fmt::format("relation features: a reference of width {} m; it must be positive", r.width_m));
    width += r.width_m / double(references.size());
    c += r.centre / double(references.size());
  }
  const Eigen::Vector2d p = after.centre.head<2>(), p0 = before.centre.head<2>(), c2 = c.head<2>();
  Eigen::VectorXd f = Eigen::VectorXd::Zero(7);
  f[0] = (p - c2).x() / width;
  f[1] = (p - c2).y() / width;
  f[2] = (p - c2).norm() / width;
  f[3] = ((p - c2).norm() - (p0 - c2).norm()) / width;
  f[4] = after.centre.z() - c.z();
  if (references.size() == 2) {
    const Eigen::Vector2d a = references[0].centre.head<2>(), ab = references[1].centre.head<2>() - a;
    const double len2 = ab.squaredNorm();
    if (len2 > 1e-12) {
      f[5] = (p - a).dot(ab) / len2;
      f[6] = std::abs(ab.x() * (p - a).y() - ab.y() * (p - a).x()) / std::sqrt(len2) / width;
    }
  }
  // Within the schema's ranges (a demonstration far across the table stays a point of the cloud).
  const FeatureSchema& s = relation_schema();
  for (Eigen::Index i = 0; i < f.size(); ++i) f[i] = std::clamp(f[i], s[std::size_t(i)].lo, s[std::size_t(i)].hi);
  return f;
}

}  // namespace ris::features
