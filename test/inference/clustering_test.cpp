#include "ris/inference/clustering.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <queue>
#include <random>
#include <set>
#include <sstream>

#include "support/test_util.h"
#include "ris/core/error.h"

using namespace ris::inference;

namespace {

// Reference: connected components (BFS) of the graph linking points at distance <= ω.
std::vector<std::size_t> components(const Eigen::MatrixXd& x, double omega) {
  const auto p = static_cast<std::size_t>(x.rows());
  std::vector<std::size_t> label(p, SIZE_MAX);
  std::size_t next = 0;
  for (std::size_t s = 0; s < p; ++s) {
    if (label[s] != SIZE_MAX) continue;
    std::queue<std::size_t> open;
    open.push(s);
    label[s] = next;
    while (!open.empty()) {
      const std::size_t i = open.front();
      open.pop();
      for (std::size_t j = 0; j < p; ++j) {
        if (label[j] == SIZE_MAX && (x.row(static_cast<Eigen::Index>(i)) - x.row(static_cast<Eigen::Index>(j))).norm() <= omega) {
          label[j] = next;
          open.push(j);
        }
      }
    }
    ++next;
  }
  return label;
}

// Points around k Gaussian centres drawn in [0, 1]^n: the shape of a word's contexts.
Eigen::MatrixXd gaussian_clusters(std::mt19937_64& rng, Eigen::Index p, Eigen::Index n, int k, double sigma) {
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, sigma);
  const Eigen::MatrixXd centres = Eigen::MatrixXd::NullaryExpr(k, n, [&] { return u(rng); });
  std::uniform_int_distribution<int> which(0, k - 1);
  Eigen::MatrixXd x(p, n);
  for (Eigen::Index i = 0; i < p; ++i) x.row(i) = centres.row(which(rng)) + Eigen::RowVectorXd::NullaryExpr(n, [&] { return g(rng); });
  return x;
}

// Whether labels are numbered 0, 1, 2, ... in order of each cluster's first row.
bool in_first_row_order(const std::vector<std::size_t>& labels) {
  std::size_t next = 0;
  for (const std::size_t l : labels) {
    if (l > next) return false;
    if (l == next) ++next;
  }
  return true;
}

std::string describe(const Eigen::MatrixXd& x, double omega) {
  std::ostringstream s;
  s << "p = " << x.rows() << ", n = " << x.cols() << ", omega_max = " << omega;
  return s.str();
}

// The fast path against the brute force, and both against the contract: same labels, first-row order.
void expect_same_as_brute_force(const Eigen::MatrixXd& x, double omega, const std::string& what) {
  const std::vector<std::size_t> brute = detail::single_linkage_brute_force(x, omega);
  const std::vector<std::size_t> tree = detail::single_linkage_kd_tree(x, omega);
  EXPECT_EQ(tree, brute) << what << ", " << describe(x, omega);
  EXPECT_EQ(cluster_points(x, omega, Linkage::single), brute) << what << ", " << describe(x, omega);
  EXPECT_TRUE(in_first_row_order(tree)) << what << ", " << describe(x, omega);
}

}  // namespace

TEST(Clustering, SingleLinkageEqualsConnectedComponents) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(60, 2 + trial % 3, [&] { return u(rng); });
    const double omega = 0.05 + 0.01 * trial;
    EXPECT_EQ(cluster_points(x, omega, Linkage::single), components(x, omega)) << "trial " << trial;
  }
}

TEST(Clustering, TwoSeparatedGroupsInFirstAppearanceOrder) {
  Eigen::MatrixXd x(5, 1);
  x << 5.0, 0.0, 5.1, 0.1, 0.2;
  const auto labels = cluster_points(x, 0.5);
  EXPECT_EQ(labels, (std::vector<std::size_t>{0, 1, 0, 1, 1}));
}

TEST(Clustering, SingleLinkageChainsButCentroidDoesNot) {
  // A chain of points 0.4 apart: single linkage at ω = 0.5 joins it all; centroid merging moves the
  // pseudopoints' centres, so the chain's ends stay apart.
  Eigen::MatrixXd x(6, 1);
  x << 0.0, 0.4, 0.8, 1.2, 1.6, 2.0;
  const auto single = cluster_points(x, 0.5, Linkage::single);
  EXPECT_EQ(*std::max_element(single.begin(), single.end()), 0u);
  const auto centroid = cluster_points(x, 0.5, Linkage::centroid);
  EXPECT_GT(*std::max_element(centroid.begin(), centroid.end()), 0u);
}

TEST(Clustering, ZeroThresholdKeepsDistinctPointsApart) {
  Eigen::MatrixXd x(3, 2);
  x << 0, 0, 0, 0, 1, 1;
  EXPECT_EQ(cluster_points(x, 0.0), (std::vector<std::size_t>{0, 0, 1}));
}

TEST(Clustering, ParseLinkageNamesTheBadValue) {
  EXPECT_EQ(parse_linkage("single"), Linkage::single);
  EXPECT_EQ(parse_linkage("centroid"), Linkage::centroid);
  RIS_EXPECT_THROW_MSG(parse_linkage("complete"), ris::InputError, "'complete'",
                       "linkage: expected single or centroid, got 'complete'");
  EXPECT_EQ(to_string(Linkage::centroid), "centroid");
}

TEST(Clustering, KdTreeEqualsBruteForceOnRandomClusters) {
  // Per dimension, ω_max from far below the points' spacing (all apart) to above the clusters' gaps (one
  // cluster), through the threshold where clusters fall apart into chains and outliers.
  std::mt19937_64 rng(11);
  for (const Eigen::Index n : {1, 2, 3, 8, 20}) {
    for (int trial = 0; trial < 12; ++trial) {
      std::uniform_int_distribution<int> size(1, 700), count(1, 6);
      const Eigen::MatrixXd x = gaussian_clusters(rng, size(rng), n, count(rng), 0.02 + 0.01 * (trial % 4));
      for (const double omega : {0.0, 0.005, 0.02, 0.05, 0.1, 0.2, 0.4, 1.0, 5.0}) {
        expect_same_as_brute_force(x, omega, "trial " + std::to_string(trial));
      }
    }
  }
}

TEST(Clustering, KdTreeJoinsPointsAtExactlyOmegaMax) {
  // Points on a grid of step 0.25 (exact in binary), so that many pairs are at exactly ω_max and its square
  // is exact too; with few grid values per coordinate, many points are duplicates.
  std::mt19937_64 rng(12);
  for (const Eigen::Index n : {1, 2, 3, 8, 20}) {
    for (const int levels : {3, 8}) {
      std::uniform_int_distribution<int> level(0, levels - 1);
      const Eigen::MatrixXd x = Eigen::MatrixXd::NullaryExpr(500, n, [&] { return 0.25 * level(rng); });
      for (const double omega : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        expect_same_as_brute_force(x, omega, "levels " + std::to_string(levels));
      }
    }
  }
  // The tie itself: 0.5 apart joins at ω_max = 0.5, not just below.
  Eigen::MatrixXd line(100, 1);
  for (Eigen::Index i = 0; i < line.rows(); ++i) line(i, 0) = 0.5 * static_cast<double>(i);
  const std::vector<std::size_t> joined = detail::single_linkage_kd_tree(line, 0.5);
  EXPECT_EQ(*std::max_element(joined.begin(), joined.end()), 0u);
  const std::vector<std::size_t> apart = detail::single_linkage_kd_tree(line, std::nextafter(0.5, 0.0));
  EXPECT_EQ(*std::max_element(apart.begin(), apart.end()), 99u);
}

TEST(Clustering, KdTreeDegenerateInputs) {
  for (const Eigen::Index n : {1, 3, 20}) {
    // All points equal: one cluster, even at ω_max = 0 (the tree cannot split them: one leaf of 300).
    const Eigen::MatrixXd same = Eigen::MatrixXd::Constant(300, n, 0.3);
    for (const double omega : {0.0, 0.1}) {
      expect_same_as_brute_force(same, omega, "all equal");
      EXPECT_EQ(detail::single_linkage_kd_tree(same, omega), std::vector<std::size_t>(300, 0));
    }
    // One point.
    const Eigen::MatrixXd one = Eigen::MatrixXd::Constant(1, n, 0.7);
    EXPECT_EQ(detail::single_linkage_kd_tree(one, 0.0), std::vector<std::size_t>{0});
    EXPECT_EQ(cluster_points(one, 0.5), std::vector<std::size_t>{0});
    // No point.
    EXPECT_TRUE(detail::single_linkage_kd_tree(Eigen::MatrixXd(0, n), 0.5).empty());
    EXPECT_TRUE(cluster_points(Eigen::MatrixXd(0, n), 0.5).empty());
    // ω_max = 0 keeps distinct points apart and joins duplicates: two copies of 100 distinct points.
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> u(0, 1);
    const Eigen::MatrixXd distinct = Eigen::MatrixXd::NullaryExpr(100, n, [&] { return u(rng); });
    Eigen::MatrixXd twice(200, n);
    twice << distinct, distinct;
    std::vector<std::size_t> expected(200);
    for (std::size_t i = 0; i < 200; ++i) expected[i] = i % 100;
    EXPECT_EQ(detail::single_linkage_kd_tree(twice, 0.0), expected);
    expect_same_as_brute_force(twice, 0.0, "duplicates");
  }
  // A point in no dimension: every point is the same point.
  EXPECT_EQ(detail::single_linkage_kd_tree(Eigen::MatrixXd(5, 0), 0.0), std::vector<std::size_t>(5, 0));
}

TEST(Clustering, KdTreeLabelsDoNotDependOnRowOrder) {
  // The partition is the same after shuffling the rows; only the numbering follows the new first rows.
  std::mt19937_64 rng(14);
  const Eigen::MatrixXd x = gaussian_clusters(rng, 2000, 3, 5, 0.03);
  const std::vector<std::size_t> labels = detail::single_linkage_kd_tree(x, 0.03);
  std::vector<Eigen::Index> order(static_cast<std::size_t>(x.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  Eigen::MatrixXd shuffled(x.rows(), x.cols());
  for (std::size_t i = 0; i < order.size(); ++i) shuffled.row(static_cast<Eigen::Index>(i)) = x.row(order[i]);
  const std::vector<std::size_t> relabelled = detail::single_linkage_kd_tree(shuffled, 0.03);
  std::map<std::size_t, std::size_t> to_new;
  for (std::size_t i = 0; i < order.size(); ++i) {
    const auto [it, fresh] = to_new.emplace(labels[static_cast<std::size_t>(order[i])], relabelled[i]);
    ASSERT_EQ(it->second, relabelled[i]) << "row " << i << " changed cluster";
  }
  std::set<std::size_t> images;
  for (const auto& [from, to] : to_new) images.insert(to);
  EXPECT_EQ(images.size(), to_new.size()) << "two clusters merged";
}

TEST(Clustering, OmegaMaxMustBeAFiniteDistance) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(3, 2);
  for (const Linkage linkage : {Linkage::single, Linkage::centroid}) {
    RIS_EXPECT_THROW_MSG(cluster_points(x, -0.5, linkage), ris::InputError, "omega_max", "-0.5");
    RIS_EXPECT_THROW_MSG(cluster_points(x, std::nan(""), linkage), ris::InputError, "omega_max", "nan");
    RIS_EXPECT_THROW_MSG(cluster_points(x, std::numeric_limits<double>::infinity(), linkage), ris::InputError,
                         "omega_max must be a finite distance >= 0, got inf");
  }
  RIS_EXPECT_THROW_MSG(detail::single_linkage_kd_tree(x, -1.0), ris::InputError, "got -1");
  RIS_EXPECT_THROW_MSG(detail::single_linkage_brute_force(x, -1.0), ris::InputError, "got -1");
  // Even without points: the parameter is wrong whatever the data.
  RIS_EXPECT_THROW_MSG(cluster_points(Eigen::MatrixXd(0, 2), -1.0), ris::InputError, "got -1");
}

TEST(Clustering, PointsMustBeFinite) {
  // NaN is at no distance from anything: the clusters would silently depend on where it sits.
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(200, 3);
  x(150, 2) = std::nan("");
  for (const Linkage linkage : {Linkage::single, Linkage::centroid}) {
    RIS_EXPECT_THROW_MSG(cluster_points(x, 0.5, linkage), ris::InputError, "row 150, column 2 is nan");
  }
  x(150, 2) = -std::numeric_limits<double>::infinity();
  RIS_EXPECT_THROW_MSG(detail::single_linkage_kd_tree(x, 0.5), ris::InputError, "row 150, column 2 is -inf");
  RIS_EXPECT_THROW_MSG(detail::single_linkage_brute_force(x, 0.5), ris::InputError, "must be finite");
}
