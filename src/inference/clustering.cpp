#include "ris/inference/clustering.h"

#include <limits>
#include <numeric>

#include "ris/core/error.h"

namespace ris::inference {

namespace {

// Relabels arbitrary root ids to 0..k-1 by first appearance.
std::vector<std::size_t> dense_labels(const std::vector<std::size_t>& roots) {
  std::vector<std::size_t> map(roots.size(), std::numeric_limits<std::size_t>::max());
  std::vector<std::size_t> out(roots.size());
  std::size_t next = 0;
  for (std::size_t i = 0; i < roots.size(); ++i) {
    std::size_t& m = map[roots[i]];
    if (m == std::numeric_limits<std::size_t>::max()) m = next++;
    out[i] = m;
  }
  return out;
}

std::vector<std::size_t> single_linkage(const Eigen::Ref<const Eigen::MatrixXd>& rows, double omega_max) {
  const Eigen::MatrixXd x = rows.transpose();  // one point per column: contiguous in memory
  const auto p = static_cast<std::size_t>(x.cols());
  std::vector<std::size_t> parent(p);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  const double limit = omega_max * omega_max;
  for (std::size_t i = 0; i < p; ++i) {
    for (std::size_t j = i + 1; j < p; ++j) {
      if ((x.col(static_cast<Eigen::Index>(i)) - x.col(static_cast<Eigen::Index>(j))).squaredNorm() <= limit) {
        const std::size_t a = find(i), b = find(j);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  std::vector<std::size_t> roots(p);
  for (std::size_t i = 0; i < p; ++i) roots[i] = find(i);
  return dense_labels(roots);
}

std::vector<std::size_t> centroid_linkage(const Eigen::Ref<const Eigen::MatrixXd>& x, double omega_max) {
  const auto p = static_cast<std::size_t>(x.rows());
  Eigen::MatrixXd centre = x;
  std::vector<double> weight(p, 1.0);
  std::vector<bool> alive(p, true);
  std::vector<std::size_t> owner(p);
  std::iota(owner.begin(), owner.end(), 0);
  const double limit = omega_max * omega_max;
  for (;;) {
    // The closest pair of live clusters (lowest indices on ties).
    double best = std::numeric_limits<double>::infinity();
    std::size_t bi = 0, bj = 0;
    for (std::size_t i = 0; i < p; ++i) {
      if (!alive[i]) continue;
      for (std::size_t j = i + 1; j < p; ++j) {
        if (!alive[j]) continue;
        const double d = (centre.row(static_cast<Eigen::Index>(i)) - centre.row(static_cast<Eigen::Index>(j))).squaredNorm();
        if (d < best) best = d, bi = i, bj = j;
      }
    }
    if (!(best <= limit)) break;
    const double w = weight[bi] + weight[bj];
    centre.row(static_cast<Eigen::Index>(bi)) =
        (weight[bi] * centre.row(static_cast<Eigen::Index>(bi)) + weight[bj] * centre.row(static_cast<Eigen::Index>(bj))) / w;
    weight[bi] = w;
    alive[bj] = false;
    for (std::size_t& o : owner) {
      if (o == bj) o = bi;
    }
  }
  return dense_labels(owner);
}

}  // namespace

Linkage parse_linkage(const std::string& name) { return kLinkages.parse(name, "linkage"); }

std::string to_string(Linkage linkage) { return kLinkages.name(linkage); }

std::vector<std::size_t> cluster_points(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max,
                                        Linkage linkage) {
  if (points.rows() == 0) return {};
  return linkage == Linkage::single ? single_linkage(points, omega_max) : centroid_linkage(points, omega_max);
}

}  // namespace ris::inference
