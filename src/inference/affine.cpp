#include "ris/inference/affine.h"

#include <Eigen/QR>
#include <cassert>
#include <cmath>

namespace ris::inference {

AffineSubspace::AffineSubspace(Eigen::Index dimension)
    : ambient_(dimension), basis_(0, dimension), gamma_(0) {}

AffineSubspace::AffineSubspace(const Eigen::Ref<const Eigen::MatrixXd>& normals,
                               const Eigen::Ref<const Eigen::VectorXd>& offsets)
    : ambient_(normals.cols()) {
  assert(normals.rows() == offsets.size());
  const Eigen::Index q = normals.rows();
  Eigen::MatrixXd u(std::min(q, ambient_), ambient_);
  Eigen::VectorXd g(std::min(q, ambient_));
  Eigen::Index r = 0;
  bool inconsistent = false;
  // Modified Gram-Schmidt (Eq. 5.16): subtract from v, one accepted vector at a time, its projection,
  // updating v before the next one; the offsets follow the same row operations.
  for (Eigen::Index k = 0; k < q; ++k) {
    Eigen::VectorXd v = normals.row(k).transpose();
    double beta = offsets[k];
    for (Eigen::Index j = 0; j < r; ++j) {
      const double c = u.row(j).dot(v);
      v -= c * u.row(j).transpose();
      beta -= c * g[j];
    }
    const double norm = v.norm();
    if (norm > kDependenceTolerance && r < ambient_) {
      u.row(r) = v.transpose() / norm;
      g[r] = beta / norm;
      ++r;
    } else {
      dependent_.push_back(k);
      if (std::abs(beta) > kConsistencyTolerance) inconsistent = true;
    }
  }
  basis_ = u.topRows(r);
  gamma_ = g.head(r);
  if (inconsistent) {
    // No common point: M is the least-squares solution set, x_LS + null(A), with the same row space U.
    least_squares_ = true;
    // The same rank decision as MGS: pivots below kDependenceTolerance count as zero.
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(normals);
    cod.setThreshold(kDependenceTolerance);
    const Eigen::VectorXd x_ls = cod.solve(offsets);
    gamma_ = basis_ * x_ls;
    inconsistency_ = (normals * x_ls - offsets).norm();
  }
}

Eigen::VectorXd AffineSubspace::project(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  assert(x.size() == ambient_);
  if (basis_.rows() == 0) return x;
  return x - basis_.transpose() * (basis_ * x - gamma_);
}

}  // namespace ris::inference

#include <fmt/format.h>

#include "ris/inference/prediction.h"
#include "ris/inference/word_model.h"

namespace ris::inference {

void intersect_project_average(const std::vector<Hyperplane>& planes, const std::vector<bool>& use_plane,
                               Prediction& prediction) {
  assert(!planes.empty() && planes.size() == use_plane.size() && planes.size() == prediction.words.size());
  const Eigen::Index n = planes.front().centre.size();
  const auto q = static_cast<Eigen::Index>(std::count(use_plane.begin(), use_plane.end(), true));
  Eigen::MatrixXd normals(q, n);
  Eigen::VectorXd offsets(q);
  for (std::size_t i = 0, k = 0; i < planes.size(); ++i) {
    if (!use_plane[i]) continue;
    normals.row(static_cast<Eigen::Index>(k)) = planes[i].normal.transpose();
    offsets[static_cast<Eigen::Index>(k)] = planes[i].offset;
    ++k;
  }
  const AffineSubspace m = q > 0 ? AffineSubspace(normals, offsets) : AffineSubspace(n);
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  for (const Hyperplane& h : planes) sum += m.project(h.centre);
  prediction.normalized = sum / static_cast<double>(planes.size());
  prediction.m_dimension = static_cast<int>(m.dimension());
  prediction.least_squares = m.least_squares();
  prediction.overdetermined = q > n;
  if (m.least_squares()) {
    prediction.low_confidence = true;
    prediction.warnings.push_back(fmt::format(
        "the hyperplanes have no common point ({} planes in {} dimensions); M was found in least squares, "
        "residual {:.3g}",
        q, n, m.inconsistency()));
  }
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const Hyperplane& h = planes[i];
    prediction.words[i].residual = use_plane[i] ? std::abs(h.normal.dot(prediction.normalized) - h.offset)
                                                : (prediction.normalized - h.centre).norm();
  }
}

}  // namespace ris::inference
