// Generalization of a word (thesis 5.1.1): statistics of a set of points and the hyperplane fitted by PCA.
//
// All quantities are in the normalized space (see grounding/feature_schema.h). Matrices of points hold one
// point per row.
#pragma once

#include <Eigen/Core>

namespace ris::inference {

/// Centre of mass, covariance and (optionally) its eigen-decomposition for a set of points.
struct PointStats {
  std::size_t count = 0;
  Eigen::VectorXd mean;          ///< Eq. 5.5.
  Eigen::MatrixXd covariance;    ///< Eq. 5.7–5.8, population form (divided by count).
  Eigen::VectorXd eigenvalues;   ///< Descending; empty when only the moments were computed.
  Eigen::MatrixXd eigenvectors;  ///< Column i belongs to eigenvalues[i]; each with the sign convention below.
};

/// Mean and covariance of `points` (count >= 1), without the eigen-decomposition.
PointStats compute_moments(const Eigen::Ref<const Eigen::MatrixXd>& points);
/// compute_moments() plus the full eigen-decomposition. Eigenvector sign convention: the component of
/// largest magnitude is positive (the first one on ties), so results do not depend on the solver's signs.
PointStats compute_stats(const Eigen::Ref<const Eigen::MatrixXd>& points);

/// The smallest eigenvalue of a covariance matrix and the eigenspace that belongs to it.
struct SmallestEigen {
  double value = 0.0;
  /// Orthonormal basis of the eigenspace (columns): eigenvalues within kEigenTolerance of the smallest.
  Eigen::MatrixXd basis;
};

/// Smallest eigenpair of a symmetric positive semi-definite matrix without the full decomposition:
/// Householder tridiagonalization, Sturm-sequence bisection for the smallest eigenvalue and its
/// multiplicity, then inverse iteration for its eigenvector. A multiple smallest eigenvalue falls back to
/// the full decomposition for a basis of its eigenspace. The tolerance is relative to a Gershgorin bound
/// of the largest eigenvalue.
SmallestEigen smallest_eigen(const Eigen::Ref<const Eigen::MatrixXd>& covariance);

/// A word's hyperplane h_w = {x : a·x = b} (thesis 5.1.1).
struct Hyperplane {
  Eigen::VectorXd normal;  ///< a, unit length: eigenvector of the smallest eigenvalue.
  double offset = 0.0;     ///< b = a · centre.
  Eigen::VectorXd centre;  ///< The centre of mass the plane passes through.
  /// Dimension of the smallest eigenvalue's eigenspace. Above 1 (fewer independent samples than
  /// dimensions, identical samples, one sample) the normal is not unique and is chosen as the projection,
  /// onto that eigenspace, of the coordinate axis it contains best (lowest index on ties).
  std::size_t null_dimension = 1;
  bool ambiguous() const { return null_dimension > 1; }
};

/// Relative tolerance under which two eigenvalues are taken as equal when finding the eigenspace of the
/// smallest one (relative to the largest eigenvalue; absolute floor 1e-15).
inline constexpr double kEigenTolerance = 1e-9;

/// The hyperplane of a point set from its moments (stats.mean, stats.covariance) via smallest_eigen().
Hyperplane fit_hyperplane(const PointStats& stats);

/// Eq. 5.19 with sorted absolute eigenvalues (stats must hold them: use compute_stats): true when every consecutive difference is below theta_min.
/// theta_min <= 0 never gives a sphere. A one-dimensional space gives a sphere for any theta_min > 0.
bool is_hypersphere(const PointStats& stats, double theta_min);

}  // namespace ris::inference
