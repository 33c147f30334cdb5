// The features of a spatial relation ("on", "next to", "away from", "between"): where an object was put, relative
// to the objects the relation names, measured the same way whether a person put it there (a demonstration) or the
// robot means to (a goal). A relation's word is grounded on these as an object's words are on the object features
// (thesis 4.2): one point per demonstration in a Semantic Point Cloud of their own.
//
// Lengths are in the references' width (the square root of their seen area): "next to" is about one width away
// for a small token and a large one alike. The reference point C is the reference's centre, or the midpoint of
// two references. With P the object's centre where it was put and P0 where it was before, in the table plane:
//   offset_x, offset_y   P − C                                  [widths]
//   distance             |P − C|                                [widths]
//   approach             |P − C| − |P0 − C|  (> 0: moved away)  [widths]
//   rise                 P's height − C's height                [m]   (a token on another: its thickness)
//   along, across        two references A, B: P's position along A→B (0 at A, 1 at B) and its distance from
//                        the line AB [widths]; 0 and 0 for one reference.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ris/features/feature_schema.h"

namespace ris::features {

/// Where an object is, for relations: its centre [m, robot frame; z up] and its width [m].
struct Placement {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double width_m = 0.0;
  /// How far it reaches from its centre on the table [m] (a disc's radius, a square's half diagonal); 0: not
  /// known, taken as a square's of its width.
  double reach_m = 0.0;
  double reach() const { return reach_m > 0.0 ? reach_m : width_m * 0.7071067811865476; }
};

/// offset_x, offset_y, distance, approach, rise, along, across (units above).
const FeatureSchema& relation_schema();

/// The relation features of an object moved from `before` to `after` relative to `references` (1 or 2). Throws
/// InputError for another count of references, a reference of no width, or a non-finite coordinate.
Eigen::VectorXd relation_features(const Placement& before, const Placement& after, const std::vector<Placement>& references);

}  // namespace ris::features
