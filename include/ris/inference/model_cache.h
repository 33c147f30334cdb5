// Per-word model cache shared by the predictors: learned models (a word's statistics) are kept apart from
// per-query working data and recomputed only when the word's points change.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <unordered_map>

#include "ris/grounding/semantic_point_cloud.h"
#include "ris/inference/word_model.h"

namespace ris::inference {

class WordStatsCache {
 public:
  /// With enabled = false, begin_query() forgets every per-word model, so each query recomputes them from
  /// the words' points (for benchmarks of the uncached path); the cloud-wide prior_variance() is always kept
  /// until the cloud changes.
  explicit WordStatsCache(bool enabled = true) : enabled_(enabled) {}

  /// Called by a predictor at the start of each query.
  void begin_query() {
    if (!enabled_) entries_.clear();
  }

  /// Mean and covariance of all the points of a word, in the normalized space (no eigen-decomposition).
  const PointStats& moments(const grounding::SemanticPointCloud& cloud, grounding::WordId word);
  /// The hyperplane of all the points of a word (fit_hyperplane of its moments).
  const Hyperplane& hyperplane(const grounding::SemanticPointCloud& cloud, grounding::WordId word);
  /// A word's normalized points (rows), as SemanticPointCloud::normalized_points().
  const Eigen::MatrixXd& points(const grounding::SemanticPointCloud& cloud, grounding::WordId word);
  /// Per normalized dimension, the variance over every push of the cloud, floored at kVarianceFloor: the
  /// spread of everything the robot has seen, used as a prior.
  const Eigen::VectorXd& prior_variance(const grounding::SemanticPointCloud& cloud);


  /// Smallest variance of the prior, normalized units squared (a 0.001-wide feature).
  static constexpr double kVarianceFloor = 1e-6;

 private:
  struct Entry {
    std::uint64_t revision = 0;
    bool has_points = false, has_stats = false, has_plane = false;
    Eigen::MatrixXd points;
    PointStats stats;
    Hyperplane plane;
  };
  // Forgets everything when another cloud, or a cloud of another dimension, is passed.
  void sync(const grounding::SemanticPointCloud& cloud);
  Entry& entry(const grounding::SemanticPointCloud& cloud, grounding::WordId word);

  bool enabled_;
  std::uint64_t cloud_ = 0;  // SemanticPointCloud::instance() of the cached cloud
  std::size_t dimension_ = 0;
  std::unordered_map<grounding::WordId, Entry> entries_;
  std::uint64_t prior_revision_ = 0;
  bool has_prior_ = false;
  Eigen::VectorXd prior_;
};

}  // namespace ris::inference
