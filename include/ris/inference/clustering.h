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
  /// joining points closer than ω_max.
  single,
  /// The merging the thesis text describes: the two closest (pseudo)points are replaced by their average,
  /// weighted by size, until the closest pair is farther than ω_max.
  centroid,
};
inline constexpr auto kLinkages =
    config::enum_table<Linkage>({{"single", Linkage::single}, {"centroid", Linkage::centroid}});

Linkage parse_linkage(const std::string& name);  ///< "single" or "centroid"; throws InputError otherwise.
std::string to_string(Linkage linkage);

/// Cluster labels 0..k-1 for the rows of `points`, numbered in order of each cluster's first row, so the
/// result is deterministic. omega_max is a Euclidean distance in the same units as the points.
std::vector<std::size_t> cluster_points(const Eigen::Ref<const Eigen::MatrixXd>& points, double omega_max,
                                        Linkage linkage = Linkage::single);

}  // namespace ris::inference
