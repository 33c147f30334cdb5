// Acting on a spatial relation: where to put an object so that it is "on", "next to", "away from" or "between"
// the objects named. Two ways, selectable and measured against each other on the same items:
//  - learnt (ris' default): the relation's demonstrations are points in relation features (features/
//    relation_features.h) in a Semantic Point Cloud of their own. Their mean is the goal, and their spread says
//    which features matter: a feature every demonstration agrees on ("distance" for "next to") weighs much, one
//    they disagree on (the side, offset_x and offset_y) little. Of the distance and the approach, which differ by
//    where the object started, only the one that does not follow the start is kept (the distance when the starts
//    did not vary). The goal is the free place on the table whose
//    features are nearest the mean in that weighting, the nearest to where the object is among equals.
//  - fixed: a geometric definition per word, for the baseline: "on" the centre of the reference; "next to" one
//    width plus a gap from its edge, on the side the object is; "away from" three widths farther, straight out;
//    "between" the midpoint. Only these four words have one.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/features/relation_features.h"
#include "ris/grounding/semantic_point_cloud.h"

namespace ris::inference {

enum class RelationMethod { learnt, fixed };
inline constexpr auto kRelationMethods =
    config::enum_table<RelationMethod>({{"learnt", RelationMethod::learnt}, {"fixed", RelationMethod::fixed}});

struct RelationParams {
  RelationMethod method = RelationMethod::learnt;
  /// The smallest spread a learnt feature is trusted to, per feature of relation_schema(): lengths in widths,
  /// rise in metres, along dimensionless. One demonstration has no spread; these keep it from being exact.
  std::vector<double> spread_floor = {0.25, 0.25, 0.15, 0.25, 0.002, 0.08, 0.15};
  double grid_m = 0.004;          ///< Spacing of the candidate places [m].
  double search_widths = 8.0;     ///< Candidates within this many reference widths beyond the object, around the reference point.
  double clearance_m = 0.008;     ///< Free table kept between the object and any other [m]; put on a reference, it
                                  ///< clears what is no taller than that reference.
  double travel_weight = 0.02;    ///< Cost per metre moved, to prefer the nearest of equally good places.
  double next_to_gap_widths = 0.3;    ///< fixed: the gap between the edges for "next to" [widths].
  double away_from_widths = 3.0;      ///< fixed: how much farther "away from" goes [widths].
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("method", method, kRelationMethods)("spread_floor", spread_floor)("grid_m", grid_m)("search_widths", search_widths)(
        "clearance_m", clearance_m)("travel_weight", travel_weight)("next_to_gap_widths", next_to_gap_widths)(
        "away_from_widths", away_from_widths);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static RelationParams from_json(const nlohmann::json& j, const std::string& path = "relations") {
    return config::from_json<RelationParams>(j, path);
  }
};

/// A relation learnt from its demonstrations.
struct RelationModel {
  std::string relation;  ///< "next to"
  std::size_t demonstrations = 0;
  /// Per relation feature; spread is the standard deviation, floored, and infinite for the one of distance and
  /// approach left out (the one that follows where the object started).
  Eigen::VectorXd mean, spread;
  /// Σ ((f − mean) / spread)² over the features.
  double cost(const Eigen::VectorXd& features) const;
};

/// The word a relation's demonstrations are pushed under: its words joined by '_' ("next to" → "next_to"), as a
/// push's words are single words.
std::string relation_key(const std::string& relation);

/// The model of the relation `relation` ("next to") from `relations` (a cloud on relation_schema(), its
/// demonstrations pushed under relation_key). Throws UnknownWordError when it holds no demonstration of it,
/// InputError when the cloud is on another schema.
RelationModel learn_relation(const grounding::SemanticPointCloud& relations, const std::string& relation,
                             const RelationParams& params = {});

/// The table and what stands on it, for choosing a place.
struct TableSpace {
  std::vector<features::Placement> others;   ///< Every seen object but the one moved and the references.
  double table_z = 0.0;                      ///< The table top's height [m].
  Eigen::Vector2d min = {-1, -1}, max = {1, 1};  ///< The part of the table things may be put on [m].
  /// And, when set, where the arm reaches (a centre it returns false for is no candidate).
  std::function<bool(const Eigen::Vector2d&)> allowed;
};

struct RelationGoal {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< Where the object's centre goes [m]; z: where it rests.
  Eigen::VectorXd features;                          ///< Its relation features there.
  double cost = 0.0;                                 ///< learnt: the model's cost; fixed: 0.
};

/// Where to put `moved` for `word` relative to `references`. learnt: `model` must be given (learn_relation);
/// fixed: `word` must be one of the four. nullopt when no free place exists. Throws InputError for a word the
/// fixed method has no definition of, or a reference count the word's demonstrations did not have.
std::optional<RelationGoal> relation_goal(const std::string& word, const features::Placement& moved,
                                          const std::vector<features::Placement>& references, const TableSpace& table,
                                          const RelationModel* model, const RelationParams& params = {});

}  // namespace ris::inference
