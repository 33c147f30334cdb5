#include "ris/inference/word_model.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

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

// Number of eigenvalues of the symmetric tridiagonal (a, b) below x (Sturm sequence).
Eigen::Index sturm_count(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double x) {
  constexpr double kTiny = std::numeric_limits<double>::min();
  Eigen::Index count = 0;
  double q = a[0] - x;
  for (Eigen::Index i = 0;; ++i) {
    if (q < 0) ++count;
    if (i + 1 == a.size()) break;
    if (q == 0) q = kTiny;
    q = a[i + 1] - x - b[i] * b[i] / q;
  }
  return count;
}

}  // namespace

PointStats compute_moments(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  assert(points.rows() >= 1);
  PointStats s;
  s.count = static_cast<std::size_t>(points.rows());
  s.mean = points.colwise().mean().transpose();
  const Eigen::MatrixXd centred = points.rowwise() - s.mean.transpose();
  const Eigen::Index n = points.cols();
  s.covariance.resize(n, n);
  // Lower triangle by column dot products, mirrored: half the work of a general product at these sizes.
  const double inv = 1.0 / static_cast<double>(points.rows());
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index k = j; k < n; ++k) s.covariance(k, j) = s.covariance(j, k) = centred.col(k).dot(centred.col(j)) * inv;
  }
  return s;
}

PointStats compute_stats(const Eigen::Ref<const Eigen::MatrixXd>& points) {
  PointStats s = compute_moments(points);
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

SmallestEigen smallest_eigen(const Eigen::Ref<const Eigen::MatrixXd>& c) {
  const Eigen::Index n = c.rows();
  SmallestEigen out;
  if (n == 1) {
    out.value = c(0, 0);
    out.basis = Eigen::MatrixXd::Ones(1, 1);
    return out;
  }
  Eigen::Tridiagonalization<Eigen::MatrixXd> tri(c);
  const Eigen::VectorXd a = tri.diagonal();
  const Eigen::VectorXd b = tri.subDiagonal();
  // Gershgorin bounds of the spectrum.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = (i > 0 ? std::abs(b[i - 1]) : 0.0) + (i + 1 < n ? std::abs(b[i]) : 0.0);
    lo = std::min(lo, a[i] - r);
    hi = std::max(hi, a[i] + r);
  }
  const double scale = std::max(std::abs(lo), std::abs(hi));
  const double tol = std::max(kEigenTolerance * scale, 1e-15);
  // Bisection for the smallest eigenvalue λ1 (the least x with one eigenvalue below it), first to a coarse
  // width: enough to isolate it and to shift the inverse iteration below it.
  double l = lo - tol, h = hi + tol;
  auto bisect = [&](double width) {
    while (h - l > width) {
      const double m = 0.5 * (l + h);
      if (m <= l || m >= h) break;
      (sturm_count(a, b, m) >= 1 ? h : l) = m;
    }
  };
  // Locates λ1 to full precision; true when it is multiple (then out.basis is its eigenspace).
  bool precise = false;
  auto refine = [&]() {
    precise = true;
    bisect(4.0 * std::numeric_limits<double>::epsilon() * std::max(scale, 1e-300));
    out.value = 0.5 * (l + h);
    const Eigen::Index multiplicity = sturm_count(a, b, out.value + tol);
    if (multiplicity <= 1) return false;
    // A multiple eigenvalue: its eigenspace from the full decomposition (ascending order).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(c);
    out.basis = solver.eigenvectors().leftCols(multiplicity);
    return true;
  };
  // Inverse iteration on the tridiagonal T shifted to l < λ1: T − lI is positive definite, so its LDLᵀ needs
  // no pivoting, and its inverse amplifies the wanted eigenvector by (λ2 − l) / (λ1 − l) per step. Returns
  // false when T − lI is not definite or the iteration does not converge in its budget.
  Eigen::VectorXd d(n), e(n - 1), y(n), previous(n);
  auto iterate = [&]() {
    d[0] = a[0] - l;
    if (!(d[0] > 0)) return false;
    for (Eigen::Index i = 1; i < n; ++i) {
      e[i - 1] = b[i - 1] / d[i - 1];
      d[i] = a[i] - l - e[i - 1] * b[i - 1];
      if (!(d[i] > 0)) return false;
    }
    for (Eigen::Index i = 0; i < n; ++i) y[i] = 1.0 + 0.37 * std::sin(1.3 * static_cast<double>(i) + 0.5);  // fixed, generic
    y.normalize();
    for (int iteration = 0; iteration < 40; ++iteration) {
      previous = y;
      for (Eigen::Index i = 1; i < n; ++i) y[i] -= e[i - 1] * y[i - 1];  // L z = y
      for (Eigen::Index i = 0; i < n; ++i) y[i] /= d[i];                 // D w = z
      for (Eigen::Index i = n - 2; i >= 0; --i) y[i] -= e[i] * y[i + 1]; // Lᵀ x = w
      y.normalize();
      if (!y.allFinite()) return false;
      if (y.dot(previous) < 0) y = -y;
      if ((y - previous).norm() < 1e-14) return true;
    }
    return false;
  };
  // First a coarse λ1, enough to isolate it when its gap is not tiny: one step then gains at least
  // gap / (1e-6 · scale). A possible second eigenvalue nearby, or an iteration that does not converge (a gap
  // under ~1e-5 · scale), asks for λ1 to full precision, which makes the shift nearly exact.
  bisect(1e-6 * std::max(scale, 1e-300));
  if (sturm_count(a, b, h + tol) > 1 && refine()) return out;
  bool converged = iterate();
  if (!converged && !precise) {
    if (refine()) return out;
    converged = iterate();
  }
  Eigen::VectorXd v;
  if (converged) {
    v = tri.matrixQ() * y;
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(c);
    v = solver.eigenvectors().col(0);
  }
  out.value = v.dot(c * v);  // Rayleigh quotient
  out.basis = v;
  return out;
}

Hyperplane fit_hyperplane(const PointStats& stats) {
  const Eigen::Index n = stats.covariance.rows();
  Hyperplane h;
  h.centre = stats.mean;
  const SmallestEigen e = smallest_eigen(stats.covariance);
  h.null_dimension = static_cast<std::size_t>(e.basis.cols());
  if (e.basis.cols() == 1) {
    h.normal = e.basis.col(0);
  } else {
    // The coordinate axis with the largest projection on the eigenspace (row norms of the basis).
    Eigen::Index axis = 0;
    for (Eigen::Index i = 1; i < n; ++i) {
      if (e.basis.row(i).norm() > e.basis.row(axis).norm() + 1e-12) axis = i;
    }
    h.normal = e.basis * e.basis.row(axis).transpose();
    h.normal.normalize();
  }
  canonical_sign(h.normal);
  h.offset = h.normal.dot(h.centre);
  return h;
}

bool is_hypersphere(const PointStats& stats, double theta_min) {
  assert(stats.eigenvalues.size() > 0);
  if (!(theta_min > 0.0)) return false;
  Eigen::VectorXd v = stats.eigenvalues.cwiseAbs();
  std::sort(v.data(), v.data() + v.size(), std::greater<>());
  for (Eigen::Index j = 0; j + 1 < v.size(); ++j) {
    if (!(v[j] - v[j + 1] < theta_min)) return false;
  }
  return true;
}

}  // namespace ris::inference
