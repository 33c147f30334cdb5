#include "ris/inference/model_cache.h"

namespace ris::inference {

void WordStatsCache::sync(const grounding::SemanticPointCloud& cloud) {
  if (cloud_ != cloud.instance() || dimension_ != cloud.schema().normalized_size()) {
    entries_.clear();
    has_prior_ = false;
    cloud_ = cloud.instance();
    dimension_ = cloud.schema().normalized_size();
  }
}

WordStatsCache::Entry& WordStatsCache::entry(const grounding::SemanticPointCloud& cloud, grounding::WordId word) {
  sync(cloud);
  Entry& e = entries_[word];
  if (e.revision != cloud.revision(word)) {
    e.revision = cloud.revision(word);
    e.has_points = e.has_stats = e.has_plane = false;
  }
  return e;
}

const Eigen::MatrixXd& WordStatsCache::points(const grounding::SemanticPointCloud& cloud, grounding::WordId word) {
  Entry& e = entry(cloud, word);
  if (!e.has_points) {
    e.points = cloud.normalized_points(word);
    e.has_points = true;
  }
  return e.points;
}

const PointStats& WordStatsCache::moments(const grounding::SemanticPointCloud& cloud, grounding::WordId word) {
  Entry& e = entry(cloud, word);
  if (!e.has_stats) {
    if (!e.has_points) {
      e.points = cloud.normalized_points(word);
      e.has_points = true;
    }
    e.stats = compute_moments(e.points);
    e.has_stats = true;
  }
  return e.stats;
}

const Hyperplane& WordStatsCache::hyperplane(const grounding::SemanticPointCloud& cloud, grounding::WordId word) {
  Entry& e = entry(cloud, word);
  if (!e.has_plane) {
    e.plane = fit_hyperplane(moments(cloud, word));
    e.has_plane = true;
  }
  return e.plane;
}

const Eigen::VectorXd& WordStatsCache::prior_variance(const grounding::SemanticPointCloud& cloud) {
  sync(cloud);
  if (!has_prior_ || prior_revision_ != cloud.revision()) {
    prior_ = cloud.normalized_variance().cwiseMax(kVarianceFloor);
    prior_revision_ = cloud.revision();
    has_prior_ = true;
  }
  return prior_;
}

}  // namespace ris::inference
