#include "ris/inference/clustering.h"

#include <gtest/gtest.h>

#include <queue>
#include <random>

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
