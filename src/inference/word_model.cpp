#include "ris/inference/word_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>

namespace ris::inference {

namespace {

// Flips v so that its largest-magnitude component is positive.
void canonical_sign(Eigen::Ref<Eigen::VectorXd> v) {
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < v.size(); ++i) {
    if (std::abs(v[i]) > std::abs(v[best]) + 1e-12) best = i;
  }
  if (v[best] < 0) v = -v;
}

}  // namespace

PointStats compute_stats(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  assert(points.rows() >= 1);
  PointStats s;
  s.count = static_cast<std::size_t>(points.rows());
  s.mean = points.colwise().mean().transpose();
  const Eigen::MatrixXd centred = points.rowwise() - s.mean.transpose();
  s.covariance = (centred.transpose() * centred) / static_cast<double>(points.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(s.covariance);
  const Eigen::Index n = s.covariance.rows();
  // The solver sorts ascending; store descending.
  s.eigenvalues = solver.eigenvalues().reverse();
  s.eigenvectors = solver.eigenvectors().rowwise().reverse();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (s.eigenvalues[i] < 0.0) s.eigenvalues[i] = 0.0;  // round-off on a PSD matrix
    canonical_sign(s.eigenvectors.col(i));
  }
  return s;
}

Hyperplane fit_hyperplane(const PointStats& stats) {
  const Eigen::Index n = stats.eigenvalues.size();
  Hyperplane h;
  h.centre = stats.mean;
  const double smallest = stats.eigenvalues[n - 1];
  const double tol = std::max(kEigenTolerance * stats.eigenvalues[0], 1e-15);
  Eigen::Index k = 1;  // eigenvalues within tol of the smallest: its eigenspace is the last k columns
  while (k < n && stats.eigenvalues[n - 1 - k] - smallest <= tol) ++k;
  h.null_dimension = static_cast<std::size_t>(k);
  if (k == 1) {
    h.normal = stats.eigenvectors.col(n - 1);
  } else {
    const Eigen::MatrixXd basis = stats.eigenvectors.rightCols(k);
    // The coordinate axis with the largest projection on the eigenspace (row norms of the basis).
    Eigen::Index axis = 0;
    for (Eigen::Index i = 1; i < n; ++i) {
      if (basis.row(i).norm() > basis.row(axis).norm() + 1e-12) axis = i;
    }
    h.normal = basis * basis.row(axis).transpose();
    h.normal.normalize();
    canonical_sign(h.normal);
  }
  h.offset = h.normal.dot(h.centre);
  return h;
}

bool is_hypersphere(const PointStats& stats, double theta_min) {
  if (!(theta_min > 0.0)) return false;
  Eigen::VectorXd v = stats.eigenvalues.cwiseAbs();
  std::sort(v.data(), v.data() + v.size(), std::greater<>());
  for (Eigen::Index j = 0; j + 1 < v.size(); ++j) {
    if (!(v[j] - v[j + 1] < theta_min)) return false;
  }
  return true;
}

}  // namespace ris::inference
