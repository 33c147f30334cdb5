#include "ris/inference/clustering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <fmt/format.h>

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

// Union-find with path halving. Which root survives a union does not matter: dense_labels numbers the sets
// by their first row whatever their root.
struct DisjointSets {
  std::vector<std::size_t> parent;

  explicit DisjointSets(std::size_t p) : parent(p) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  /// Joins the sets of a and b; returns the root of the joined set.
  std::size_t join(std::size_t a, std::size_t b) {
    a = find(a), b = find(b);
    if (a == b) return a;
    parent[std::max(a, b)] = std::min(a, b);
    return std::min(a, b);
  }
};

// Squared distance between two points of n coordinates, summed in coordinate order, stopping early once the
// partial sum exceeds `limit` (checked every four coordinates; the sum only grows, even rounded, so the full
// one would exceed it too). The brute force and the k-d tree both decide "joined" with this function alone,
// so that they agree on pairs at exactly ω_max.
double squared_distance(const double* a, const double* b, std::size_t n, double limit) {
  double s = 0.0;
  std::size_t k = 0;
  for (; k + 4 <= n && s <= limit; k += 4) {
    const double d0 = a[k] - b[k], d1 = a[k + 1] - b[k + 1], d2 = a[k + 2] - b[k + 2], d3 = a[k + 3] - b[k + 3];
    s += d0 * d0;
    s += d1 * d1;
    s += d2 * d2;
    s += d3 * d3;
  }
  for (; k < n; ++k) {
    const double d = a[k] - b[k];
    s += d * d;
  }
  return s;
}

// One point per column: each point's coordinates contiguous in memory.
Eigen::MatrixXd by_columns(const Eigen::Ref<const Eigen::MatrixXd>& rows) { return rows.transpose(); }

// A k-d tree over a word's points, built once per clustering, with one copy of the points. Points are
// reordered so that every node holds a contiguous range of them; nodes split the widest side of their
// bounding box at the median, so the depth is log2(p / kLeafSize) whatever the data.
struct KdTree {
  static constexpr std::size_t kLeafSize = 16;  // measured: 8 and 32 are no faster in 3 to 15 dimensions

  struct Node {
    std::size_t begin = 0, end = 0;   // range of tree positions
    std::size_t left = 0, right = 0;  // children; 0 for a leaf (the root, node 0, is nobody's child)
  };

  std::size_t n = 0;                // dimension
  Eigen::MatrixXd x;                // n × p: column i is the point at tree position i
  std::vector<std::size_t> row_of;  // tree position -> row of the input
  std::vector<Node> nodes;
  std::vector<double> boxes;        // 2n per node: the lowest then the highest coordinates of its points

  explicit KdTree(const Eigen::Ref<const Eigen::MatrixXd>& rows) : n(static_cast<std::size_t>(rows.cols())), x(by_columns(rows)) {
    const auto p = static_cast<std::size_t>(rows.rows());
    row_of.resize(p);
    std::iota(row_of.begin(), row_of.end(), 0);
    // Leaves hold at least kLeafSize / 2 points, so there are at most 4p / kLeafSize nodes.
    nodes.reserve(4 * p / kLeafSize + 1);
    boxes.reserve(nodes.capacity() * 2 * n);
    build(0, p);
    // Columns into tree order, in place, cycle by cycle.
    std::vector<bool> placed(p, false);
    std::vector<double> held(n);
    double* data = x.data();
    for (std::size_t start = 0; start < p; ++start) {
      if (placed[start]) continue;
      std::copy(data + start * n, data + (start + 1) * n, held.begin());
      std::size_t i = start;
      for (; row_of[i] != start; i = row_of[i]) {
        std::copy(data + row_of[i] * n, data + (row_of[i] + 1) * n, data + i * n);
        placed[i] = true;
      }
      std::copy(held.begin(), held.end(), data + i * n);
      placed[i] = true;
    }
  }

  const double* point(std::size_t i) const { return x.data() + i * n; }
  double* box_lo(std::size_t node) { return boxes.data() + node * 2 * n; }
  double* box_hi(std::size_t node) { return boxes.data() + node * 2 * n + n; }

 private:
  // While building, x is still in input order: the points of tree positions begin..end are the columns
  // row_of[begin..end).
  std::size_t build(std::size_t begin, std::size_t end) {
    const std::size_t id = nodes.size();
    nodes.push_back({begin, end});
    boxes.resize(boxes.size() + n, std::numeric_limits<double>::infinity());
    boxes.resize(boxes.size() + n, -std::numeric_limits<double>::infinity());
    double* lo = box_lo(id);
    double* hi = box_hi(id);
    for (std::size_t i = begin; i < end; ++i) {
      const double* c = x.data() + row_of[i] * n;
      for (std::size_t k = 0; k < n; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
    }
    std::size_t axis = 0;
    for (std::size_t k = 1; k < n; ++k) {
      if (hi[k] - lo[k] > hi[axis] - lo[axis]) axis = k;
    }
    // A node of identical points stays a leaf however large: it cannot be split, and a query reaches all
    // its points or none.
    if (end - begin <= kLeafSize || !(hi[axis] > lo[axis])) return id;
    const std::size_t mid = begin + (end - begin) / 2;
    const auto first = row_of.begin();
    std::nth_element(first + static_cast<std::ptrdiff_t>(begin), first + static_cast<std::ptrdiff_t>(mid),
                     first + static_cast<std::ptrdiff_t>(end),
                     [&](std::size_t a, std::size_t b) { return x.data()[a * n + axis] < x.data()[b * n + axis]; });
    const std::size_t left = build(begin, mid);  // lo and hi may move from here on
    const std::size_t right = build(mid, end);
    nodes[id].left = left, nodes[id].right = right;
    return id;
  }
};

// The connected components of the ω_max graph by a graph search whose neighbours come from radius queries
// of ω_max in the tree. A query only looks for points the search has not reached yet, and each node's box
// shrinks to the points of it not yet reached: once the body of a cluster is reached, a query inside it
// skips the body and only meets the few points left around it (outliers, small clusters), instead of the
// neighbours it has, which at a useful ω_max are a large share of the cluster. Each point is reached, and
// queried, once.
class KdComponents {
 public:
  KdComponents(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max)
      : tree_(points), unreached_(tree_.nodes.size()), stale_(tree_.nodes.size(), false),
        reached_(tree_.row_of.size(), false), limit_(omega_max * omega_max) {
    for (std::size_t node = 0; node < tree_.nodes.size(); ++node) unreached_[node] = tree_.nodes[node].end - tree_.nodes[node].begin;
    // The bounds from the boxes are computed with other roundings than squared_distance, so they decide only
    // with a margin: a node is skipped when it is farther than ω_max by more than the rounding error of a sum
    // of n rounded squares of rounded differences (relative, (n + 3) units of roundoff, doubled here; plus
    // an absolute 1e-300 for squares that underflow), taken whole when it is nearer by as much. The pairs
    // in between are decided by squared_distance, point by point, as in the brute force.
    const double gamma = 2.0 * static_cast<double>(tree_.n + 3) * std::numeric_limits<double>::epsilon();
    skip_above_ = limit_ * (1.0 + gamma) + 1e-300;
    whole_within_ = limit_ * (1.0 - gamma) - 1e-300;
  }

  /// Per row of the input, a number shared by exactly the rows of its component.
  std::vector<std::size_t> components() {
    const std::size_t p = tree_.row_of.size();
    std::vector<std::size_t> component(p);
    std::vector<std::size_t> open;  // reached, not yet queried
    std::size_t count = 0;
    // Searches start in tree order, so that the tree empties from one end.
    for (std::size_t start = 0; start < p; ++start) {
      if (reached_[start]) continue;
      reach(start, open);
      while (!open.empty()) {
        const std::size_t q = open.back();
        open.pop_back();
        component[tree_.row_of[q]] = count;
        query(0, tree_.point(q), open);
      }
      ++count;
    }
    return component;
  }

 private:
  // Marks tree position i reached, counting it off the nodes that hold it, from the root down; their boxes
  // are now stale (larger than needed, still bounds).
  void reach(std::size_t i, std::vector<std::size_t>& open) {
    reached_[i] = true;
    open.push_back(i);
    std::size_t node = 0;
    for (;;) {
      --unreached_[node];
      stale_[node] = true;
      const KdTree::Node& nd = tree_.nodes[node];
      if (nd.left == 0) break;
      node = i < tree_.nodes[nd.left].end ? nd.left : nd.right;
    }
  }

  // Reaches every unreached point of `node` within ω_max of c.
  void query(std::size_t node, const double* c, std::vector<std::size_t>& open) {
    if (unreached_[node] == 0) return;
    const KdTree::Node& nd = tree_.nodes[node];
    // Nearest and farthest squared distance from c to the node's box, each stopping once it decides.
    const double *lo = tree_.box_lo(node), *hi = tree_.box_hi(node);
    const std::size_t n = tree_.n;
    double near = 0.0;
    std::size_t k = 0;
    // Four coordinates at a time, without branches: this loop is most of the time in high dimension.
    for (; k + 4 <= n && near <= skip_above_; k += 4) {
      double gap[4];
      for (std::size_t j = 0; j < 4; ++j) gap[j] = std::max(lo[k + j] - c[k + j], 0.0) + std::max(c[k + j] - hi[k + j], 0.0);
      near += (gap[0] * gap[0] + gap[1] * gap[1]) + (gap[2] * gap[2] + gap[3] * gap[3]);
    }
    for (; k < n && near <= skip_above_; ++k) {
      const double gap = std::max(lo[k] - c[k], 0.0) + std::max(c[k] - hi[k], 0.0);
      near += gap * gap;
    }
    if (near > skip_above_) return;
    double far = 0.0;
    for (k = 0; k < n && far <= whole_within_; ++k) {
      const double reach = std::max(c[k] - lo[k], hi[k] - c[k]);
      far += reach * reach;
    }
    if (far <= whole_within_) {
      reach_all(node, open);  // nothing left to bound
    } else if (nd.left == 0) {
      for (std::size_t i = nd.begin; i < nd.end; ++i) {
        if (!reached_[i] && squared_distance(c, tree_.point(i), n, limit_) <= limit_) reach(i, open);
      }
      if (stale_[node]) shrink_leaf(node);
    } else {
      query(nd.left, c, open);
      query(nd.right, c, open);
      if (stale_[node]) shrink_inner(node);
    }
  }

  // Reaches every unreached point of a node entirely within ω_max of the query.
  void reach_all(std::size_t node, std::vector<std::size_t>& open) {
    if (unreached_[node] == 0) return;
    const KdTree::Node& nd = tree_.nodes[node];
    if (nd.left == 0) {
      for (std::size_t i = nd.begin; i < nd.end; ++i) {
        if (!reached_[i]) reach(i, open);
      }
    } else {
      reach_all(nd.left, open);
      reach_all(nd.right, open);
    }
  }

  // The box of a leaf's unreached points.
  void shrink_leaf(std::size_t node) {
    const KdTree::Node& nd = tree_.nodes[node];
    double *lo = tree_.box_lo(node), *hi = tree_.box_hi(node);
    std::fill(lo, lo + tree_.n, std::numeric_limits<double>::infinity());
    std::fill(hi, hi + tree_.n, -std::numeric_limits<double>::infinity());
    for (std::size_t i = nd.begin; i < nd.end; ++i) {
      if (reached_[i]) continue;
      const double* c = tree_.point(i);
      for (std::size_t k = 0; k < tree_.n; ++k) lo[k] = std::min(lo[k], c[k]), hi[k] = std::max(hi[k], c[k]);
    }
    stale_[node] = false;
  }

  // The box of an inner node's unreached points, from its children's boxes: as tight as theirs, so it stays
  // stale while one of theirs is.
  void shrink_inner(std::size_t node) {
    const KdTree::Node& nd = tree_.nodes[node];
    double *lo = tree_.box_lo(node), *hi = tree_.box_hi(node);
    std::fill(lo, lo + tree_.n, std::numeric_limits<double>::infinity());
    std::fill(hi, hi + tree_.n, -std::numeric_limits<double>::infinity());
    bool stale = false;
    for (const std::size_t child : {nd.left, nd.right}) {
      if (unreached_[child] == 0) continue;
      const double *clo = tree_.box_lo(child), *chi = tree_.box_hi(child);
      for (std::size_t k = 0; k < tree_.n; ++k) lo[k] = std::min(lo[k], clo[k]), hi[k] = std::max(hi[k], chi[k]);
      stale = stale || stale_[child];
    }
    stale_[node] = stale;
  }

  KdTree tree_;
  std::vector<std::size_t> unreached_;  // per node: how many of its points the search has not reached
  std::vector<bool> stale_;             // per node: its box still holds points the search has reached
  std::vector<bool> reached_;           // per tree position
  double limit_, skip_above_, whole_within_;
};

// Throws InputError for what would make the clusters meaningless: a bad ω_max, a coordinate that is not a
// number (NaN is at no distance from anything, and would break the tree's ordering).
void check_input(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max) {
  if (!std::isfinite(omega_max) || omega_max < 0.0) {
    throw InputError(fmt::format("omega_max must be a finite distance >= 0, got {}", omega_max));
  }
  if (!points.allFinite()) {
    for (Eigen::Index c = 0; c < points.cols(); ++c) {
      for (Eigen::Index r = 0; r < points.rows(); ++r) {
        if (!std::isfinite(points(r, c))) {
          throw InputError(fmt::format("points to cluster must be finite: row {}, column {} is {}", r, c, points(r, c)));
        }
      }
    }
  }
}

std::vector<std::size_t> brute_force(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max) {
  const Eigen::MatrixXd x = by_columns(points);
  const auto p = static_cast<std::size_t>(x.cols()), n = static_cast<std::size_t>(x.rows());
  DisjointSets sets(p);
  const double limit = omega_max * omega_max;
  for (std::size_t i = 0; i < p; ++i) {
    for (std::size_t j = i + 1; j < p; ++j) {
      if (squared_distance(x.data() + i * n, x.data() + j * n, n, limit) <= limit) sets.join(i, j);
    }
  }
  std::vector<std::size_t> roots(p);
  for (std::size_t i = 0; i < p; ++i) roots[i] = sets.find(i);
  return dense_labels(roots);
}

std::vector<std::size_t> kd_tree(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max) {
  if (points.rows() == 0) return {};
  return dense_labels(KdComponents(points, omega_max).components());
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

namespace detail {

std::vector<std::size_t> single_linkage_brute_force(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max) {
  check_input(points, omega_max);
  return brute_force(points, omega_max);
}

std::vector<std::size_t> single_linkage_kd_tree(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max) {
  check_input(points, omega_max);
  return kd_tree(points, omega_max);
}

}  // namespace detail

Linkage parse_linkage(const std::string& name) { return kLinkages.parse(name, "linkage"); }

std::string to_string(Linkage linkage) { return kLinkages.name(linkage); }

std::vector<std::size_t> cluster_points(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max,
                                        Linkage linkage) {
  check_input(points, omega_max);
  if (points.rows() == 0) return {};
  if (linkage == Linkage::centroid) return centroid_linkage(points, omega_max);
  return points.rows() < detail::kKdTreeFromPoints ? brute_force(points, omega_max) : kd_tree(points, omega_max);
}

}  // namespace ris::inference
