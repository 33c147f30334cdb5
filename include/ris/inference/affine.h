// Intersection M of hyperplanes and orthogonal projection onto it (thesis 5.1.1, Eq. 5.13–5.16).
//
// M = {x : A x = b} with one row a_k (unit normal) and offset b_k per plane. The normals are orthonormalized
// by Modified Gram-Schmidt, as the thesis does, carrying the offsets along, which gives M as
// {x : U x = γ} with orthonormal rows U. A normal that MGS finds dependent on the previous ones is
// redundant when its offset agrees and makes the system inconsistent (parallel planes, or more planes than
// dimensions) otherwise; then M is the least-squares solution set of A x = b: x_LS + null(A).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "ris/inference/word_model.h"

namespace ris::inference {

class AffineSubspace {
 public:
  /// The whole space R^dimension (no constraint).
  explicit AffineSubspace(Eigen::Index dimension);
  /// M for the planes with unit normals as the rows of `normals` and the given offsets.
  AffineSubspace(const Eigen::Ref<const Eigen::MatrixXd>& normals, const Eigen::Ref<const Eigen::VectorXd>& offsets);

  /// Orthogonal projection of x onto M.
  Eigen::VectorXd project(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  Eigen::Index ambient_dimension() const { return ambient_; }
  /// Dimension of M: ambient dimension minus the rank of the normals.
  Eigen::Index dimension() const { return ambient_ - basis_.rows(); }
  /// True when the planes have no common point and M was found in least squares.
  bool least_squares() const { return least_squares_; }
  /// Root-sum-square of A x − b over the planes at any point of M (0 when the planes intersect).
  double inconsistency() const { return inconsistency_; }
  /// Indices of planes whose normal MGS found dependent on earlier ones.
  const std::vector<Eigen::Index>& dependent() const { return dependent_; }

 private:
  Eigen::Index ambient_;
  Eigen::MatrixXd basis_;  // U: orthonormal rows spanning the normals
  Eigen::VectorXd gamma_;  // γ: M = {x : U x = γ}
  bool least_squares_ = false;
  double inconsistency_ = 0.0;
  std::vector<Eigen::Index> dependent_;
};

/// Tolerance of MGS: a normal whose remainder has norm below this is dependent (normals have unit length).
inline constexpr double kDependenceTolerance = 1e-10;
/// Offsets that disagree by more than this (normalized units) make the planes inconsistent.
inline constexpr double kConsistencyTolerance = 1e-9;

}  // namespace ris::inference

namespace ris::inference {

struct Prediction;

/// Steps 2–4 of the thesis' prediction (5.1.1): intersect the hyperplanes of the words marked as planes
/// into M, project every word's centre of mass orthogonally onto M (sphere words included, 5.1.2), and
/// average the projections with equal weights. `planes` holds one entry per word; `use_plane[i]` false
/// marks a sphere word whose plane is ignored. Fills normalized, m_dimension, least_squares, overdetermined
/// and each word's residual (words must already hold one entry per plane, in the same order).
void intersect_project_average(const std::vector<Hyperplane>& planes, const std::vector<bool>& use_plane,
                               Prediction& prediction);

}  // namespace ris::inference
