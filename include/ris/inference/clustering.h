// Agglomerative hierarchical clustering of a word's points (thesis 5.1.2, "Context Detection").
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "ris/core/config.h"

namespace ris::inference {

enum class Linkage {
  /// Single linkage, as the thesis names it: the distance between two clusters is that of their closest
  /// points; merging stops when it exceeds ω_max. Equivalent to the connected components of the graph
  /// joining points at most ω_max apart, which is how it is computed (no dendrogram is built).
  single,
  /// The merging the thesis text describes: the two closest (pseudo)points are replaced by their average,
  /// weighted by size, until the closest pair is farther than ω_max.
  centroid,
};
inline constexpr auto kLinkages =
    config::enum_table<Linkage>({{"single", Linkage::single}, {"centroid", Linkage::centroid}});

Linkage parse_linkage(const std::string& name);  ///< "single" or "centroid"; throws InputError otherwise.
std::string to_string(Linkage linkage);

/// Cluster labels 0..k-1 for the rows of `points` (one point per row), numbered in order of each cluster's
/// first row, so the result is deterministic. omega_max is a Euclidean distance in the same units as the
/// points; two points exactly omega_max apart are joined (squared distances are compared: d² <= ω_max²).
/// Throws InputError naming omega_max when it is negative or not finite, and naming the row and column of a
/// coordinate that is not finite.
///
/// Cost for p points in n dimensions: single linkage takes O(p n) memory; its time is far below the
/// all-pairs O(p² n) on clustered data in the dimensions of the Feature Space (5 clusters in 3 to 15
/// dimensions: 10^5 points in under 0.1 s, 10^6 in 1 to 2.5 s; see BM_SingleLinkage), and never much above
/// it (see detail::single_linkage_kd_tree). Centroid linkage takes O(p n) memory but O(p³ n) time: it is for
/// words of a few hundred points.
std::vector<std::size_t> cluster_points(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max,
                                        Linkage linkage = Linkage::single);

namespace detail {

/// Below this many points single linkage takes the brute force: building the tree costs more than it saves
/// (measured: the two are even at 64 to 128 points in 3 dimensions, 128 to 256 in 15).
inline constexpr Eigen::Index kKdTreeFromPoints = 128;

/// Single linkage by brute force: union-find over all p(p-1)/2 pairs. O(p² n) time, O(p n) memory. The
/// reference the fast path is tested against; same labels and same throws as cluster_points.
std::vector<std::size_t> single_linkage_brute_force(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max);

/// Single linkage by a k-d tree: a graph search whose neighbours come from radius queries of omega_max,
/// which skip the tree's nodes whose points are all reached already. Exactly the labels of the brute force
/// (the same squared-distance test decides every pair). O(p n) memory. Each pair is tested at most once, so
/// the worst case (every box within reach, as in high dimension at an omega_max near the points' spacing) is
/// the brute force plus the box tests. No dimension was found where falling back to the brute force would
/// pay: up to n = 100, the tree was at most 2 times slower (one broad cluster cut near its points' spacing,
/// where both take seconds per 10^4 points) and 10 to 100 times faster at an omega_max that separates
/// clusters.
std::vector<std::size_t> single_linkage_kd_tree(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max);

}  // namespace detail

}  // namespace ris::inference
