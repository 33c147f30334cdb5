#include "ris/inference/relation_model.h"

#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "ris/core/error.h"

namespace ris::inference {

using features::Placement;

void RelationParams::validate() const {
  if (spread_floor.size() != features::relation_schema().size())
    throw InputError(fmt::format("relations: spread_floor has {} entries; one per relation feature ({})",
                                 spread_floor.size(), features::relation_schema().size()));
  for (double f : spread_floor)
    if (!(f > 0.0)) throw InputError(fmt::format("relations: spread_floor {} must be positive", f));
  if (!(grid_m >= 0.001 && grid_m <= 0.05)) throw InputError(fmt::format("relations: grid_m = {} must be in [0.001, 0.05] m", grid_m));
  if (!(search_widths > 0.0 && search_widths <= 50.0))
    throw InputError(fmt::format("relations: search_widths = {} must be in (0, 50]", search_widths));
  if (!(clearance_m >= 0.0 && clearance_m < 0.1)) throw InputError(fmt::format("relations: clearance_m = {} must be in [0, 0.1) m", clearance_m));
  if (!(travel_weight >= 0.0)) throw InputError(fmt::format("relations: travel_weight = {} must be >= 0", travel_weight));
  if (!(next_to_gap_widths >= 0.0)) throw InputError(fmt::format("relations: next_to_gap_widths = {} must be >= 0", next_to_gap_widths));
  if (!(away_from_widths > 0.0)) throw InputError(fmt::format("relations: away_from_widths = {} must be > 0", away_from_widths));
}

double RelationModel::cost(const Eigen::VectorXd& f) const {
  return ((f - mean).array() / spread.array()).square().sum();
}

std::string relation_key(const std::string& relation) {
  std::string k;
  for (char c : relation) {
    if (c == ' ') {
      if (!k.empty() && k.back() != '_') k += '_';
    } else {
      k += c;
    }
  }
  while (!k.empty() && k.back() == '_') k.pop_back();
  if (k.empty()) throw InputError("relations: a relation of no words");
  return k;
}

RelationModel learn_relation(const grounding::SemanticPointCloud& relations, const std::string& relation,
                             const RelationParams& params) {
  params.validate();
  if (!(relations.schema() == features::relation_schema()))
    throw InputError("relations: the cloud is not on the relation features (features::relation_schema())");
  const auto& points = relations.points_of(relations.word_id(relation_key(relation)));  // UnknownWordError: never shown
  RelationModel m;
  m.relation = relation;
  m.demonstrations = points.size();
  const Eigen::Index n = Eigen::Index(features::relation_schema().size());
  m.mean = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(n);
  for (auto p : points) m.mean += relations.features(p);
  m.mean /= double(points.size());
  for (auto p : points) sq += (relations.features(p) - m.mean).array().square().matrix();
  m.spread = Eigen::VectorXd(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sd = points.size() > 1 ? std::sqrt(sq[i] / double(points.size() - 1)) : 0.0;
    m.spread[i] = std::max(sd, params.spread_floor[std::size_t(i)]);
  }
  // The distance and the approach say the same of where it was put, given where it started (approach = distance
  // − the start's distance): the person meant one of them, and the other follows the start. With s the start's
  // distance, the slope of the distance over s tells which: about 0 when the person puts it at a distance
  // whatever the start ("on", "next to"), about 1 when they move it by an amount ("away from"). The one that
  // follows the start is left out; when the starts did not vary (one demonstration) the data cannot tell, and the
  // distance, where it ends, is kept.
  const Eigen::Index distance = 2, approach = 3;
  double ms = 0.0, md = 0.0;
  for (auto p : points) {
    const Eigen::VectorXd f = relations.features(p);
    ms += f[distance] - f[approach], md += f[distance];
  }
  ms /= double(points.size()), md /= double(points.size());
  double var_s = 0.0, cov = 0.0;
  for (auto p : points) {
    const Eigen::VectorXd f = relations.features(p);
    const double s0 = f[distance] - f[approach] - ms;
    var_s += s0 * s0, cov += s0 * (f[distance] - md);
  }
  const bool moved_by = var_s > 1e-6 * double(points.size()) && cov / var_s > 0.5;
  m.spread[moved_by ? distance : approach] = std::numeric_limits<double>::infinity();
  return m;
}

namespace {

Eigen::Vector2d direction(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1.0, 0.0);
}

}  // namespace

std::optional<RelationGoal> relation_goal(const std::string& word, const Placement& moved,
                                          const std::vector<Placement>& references, const TableSpace& table,
                                          const RelationModel* model, const RelationParams& params) {
  params.validate();
  if (references.empty() || references.size() > 2)
    throw InputError(fmt::format("relations: '{}' with {} reference objects; 1 or 2", word, references.size()));
  double width = 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& r : references) width += r.width_m / double(references.size()), c += r.centre.head<2>() / double(references.size());
  const Eigen::Vector2d p0 = moved.centre.head<2>();
  const double height = moved.centre.z() - table.table_z;  // the object's top above the table

  // fixed: the geometric point the definition names.
  std::optional<Eigen::Vector2d> target;
  if (params.method == RelationMethod::fixed) {
    const Eigen::Vector2d r = references[0].centre.head<2>();
    if (word == "on") target = r;
    else if (word == "next to")
      target = r + direction(r, p0) * ((references[0].width_m + moved.width_m) / 2 + params.next_to_gap_widths * width);
    else if (word == "away from") target = p0 + direction(r, p0) * params.away_from_widths * width;
    else if (word == "between") target = c;
    else throw InputError(fmt::format("relations: the fixed method has no definition of '{}' (on, next to, away from, between)", word));
  } else if (!model) {
    throw InputError(fmt::format("relations: '{}' has no learnt model; show it first", word));
  }

  // Around the reference point, and as far beyond the object as that ("away from" may go past it).
  double radius = params.search_widths * width + (p0 - c).norm();
  if (references.size() == 2) radius = std::max(radius, (references[1].centre - references[0].centre).head<2>().norm() / 2 + 2 * width);
  if (target) radius = std::max(radius, (*target - c).norm() + 2 * width);
  const int steps = int(std::ceil(radius / params.grid_m));
  std::optional<RelationGoal> best;
  for (int i = -steps; i <= steps; ++i)
    for (int j = -steps; j <= steps; ++j) {
      const Eigen::Vector2d p = c + params.grid_m * Eigen::Vector2d(i, j);
      if ((p - c).norm() > radius) continue;
      if ((p.array() < table.min.array()).any() || (p.array() > table.max.array()).any()) continue;
      if (table.allowed && !table.allowed(p)) continue;
      // Resting on a reference (centred on it) or clear of it; clear of everything else.
      std::optional<double> z = table.table_z + height;
      const features::Placement* under = nullptr;  // the reference it rests on
      for (const auto& r : references) {
        const double d = (p - r.centre.head<2>()).norm();
        if (d <= 0.25 * r.width_m) z = r.centre.z() + height, under = &r;
        else if (d < r.reach() + moved.reach() + params.clearance_m) z.reset();
        if (!z) break;
      }
      if (!z) continue;
      // Resting on a reference, it is above whatever is no taller than that reference (centre z: the top seen).
      bool clear = true;
      for (const auto& o : table.others)
        if ((!under || o.centre.z() > under->centre.z() + 0.002) &&
            (p - o.centre.head<2>()).norm() < o.reach() + moved.reach() + params.clearance_m)
          clear = false;
      if (!clear) continue;
      RelationGoal g;
      g.centre = Eigen::Vector3d(p.x(), p.y(), *z);
      g.features = features::relation_features(moved, Placement{g.centre, moved.width_m}, references);
      g.cost = target ? (p - *target).norm() : model->cost(g.features);
      const double total = g.cost + params.travel_weight * (p - p0).norm();
      if (!best || total < best->cost + params.travel_weight * (best->centre.head<2>() - p0).norm()) best = g;
    }
  if (best && target) best->cost = 0.0;
  return best;
}

}  // namespace ris::inference
