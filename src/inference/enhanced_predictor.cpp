#include "ris/inference/enhanced_predictor.h"
#include "ris/inference/detail/predictor_support.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"
#include "ris/inference/affine.h"

namespace ris::inference {

void EnhancedParams::validate() const {
  if (!std::isfinite(omega_max) || omega_max < 0.0) {
    throw InputError(fmt::format("omega_max must be a finite distance >= 0, got {}", omega_max));
  }
  if (!std::isfinite(theta_min) || theta_min < 0.0) {
    throw InputError(fmt::format("theta_min must be finite and >= 0, got {}", theta_min));
  }
}

EnhancedPredictor::EnhancedPredictor(EnhancedParams params) : params_(params), cache_(params.cache_models) {
  params_.validate();
}

EnhancedPredictor::WordClusters& EnhancedPredictor::clusters(const grounding::SemanticPointCloud& cloud,
                                                                   grounding::WordId word) {
  if (cloud_ != cloud.instance()) clusters_.clear(), cloud_ = cloud.instance();
  WordClusters& wc = clusters_[word];
  if (params_.cache_models && !wc.members.empty() && wc.revision == cloud.revision(word) &&
      wc.dimension == cloud.schema().normalized_size()) {
    return wc;
  }
  const Eigen::MatrixXd& x = cache_.points(cloud, word);
  wc.revision = cloud.revision(word);
  wc.labels = cluster_points(x, params_.omega_max, params_.linkage);
  const std::size_t k = *std::max_element(wc.labels.begin(), wc.labels.end()) + 1;
  wc.members.assign(k, {});
  for (std::size_t i = 0; i < wc.labels.size(); ++i) wc.members[wc.labels[i]].push_back(static_cast<std::uint32_t>(i));
  wc.dimension = cloud.schema().normalized_size();
  wc.stats.assign(k, std::nullopt);
  wc.planes.assign(k, std::nullopt);
  return wc;
}

Prediction EnhancedPredictor::predict(const grounding::SemanticPointCloud& cloud,
                                      const std::vector<std::string>& words) {
  const Query query = resolve_query(cloud, words);
  cache_.begin_query();
  Prediction pred;
  pred.algorithm = name();
  std::vector<Hyperplane> planes;
  std::vector<bool> use_plane;
  for (grounding::WordId w : query.words) {
    WordClusters& wc = clusters(cloud, w);
    // Cluster Bigram Co-Occurrence (Eq. 5.18): per cluster, how many of its points have each context word
    // among their accompanying words, summed over the context words.
    // Each other query word counts once, however often it was said.
    const auto context = query.context_counts(w);
    const auto& word_points = cloud.points_of(w);
    std::vector<std::size_t> score(wc.members.size(), 0);
    if (!context.empty()) {
      for (std::size_t i = 0; i < word_points.size(); ++i) {
        for (const auto& said : context) {
          if (cloud.accompanying_count(word_points[i], said.first) > 0) ++score[wc.labels[i]];
        }
      }
    }
    std::size_t best = 0;
    for (std::size_t c = 1; c < score.size(); ++c) {
      if (score[c] > score[best] || (score[c] == score[best] && wc.members[c].size() > wc.members[best].size())) best = c;
    }
    if (!wc.stats[best]) {
      const Eigen::MatrixXd& x = cache_.points(cloud, w);
      Eigen::MatrixXd rows(static_cast<Eigen::Index>(wc.members[best].size()), x.cols());
      for (std::size_t r = 0; r < wc.members[best].size(); ++r) rows.row(static_cast<Eigen::Index>(r)) = x.row(wc.members[best][r]);
      wc.stats[best] = compute_stats(rows);
      wc.planes[best] = fit_hyperplane(*wc.stats[best]);
    }
    const PointStats& stats = *wc.stats[best];
    planes.push_back(*wc.planes[best]);
    const bool sphere = is_hypersphere(stats, params_.theta_min);
    use_plane.push_back(!sphere);
    WordDiagnostics d;
    d.word = cloud.word(w);
    d.model = query.words.size() == 1 ? "centre" : (sphere ? "sphere" : "plane");
    d.points_used = stats.count;
    d.points_total = word_points.size();
    d.cluster = best;
    d.clusters = wc.members.size();
    d.null_dimension = planes.back().null_dimension;
    d.normal_ambiguous = planes.back().ambiguous();
    d.centre = cloud.schema().denormalize(stats.mean);
    pred.words.push_back(std::move(d));
  }
  if (planes.size() == 1) {
    // Special case q = 1: the centre of mass of the chosen cluster.
    pred.normalized = planes.front().centre;
    pred.m_dimension = static_cast<int>(cloud.schema().normalized_size()) - (use_plane.front() ? 1 : 0);
  } else {
    intersect_project_average(planes, use_plane, pred);
  }
  for (const WordDiagnostics& d : pred.words) {
    if (d.normal_ambiguous && d.model == "plane") {
      pred.warnings.push_back("'" + d.word + "' (cluster " + std::to_string(d.cluster) +
                              ") has fewer independent samples than dimensions: its hyperplane normal is not "
                              "unique and was chosen deterministically");
    }
  }
  finish_prediction(cloud, query, cache_, pred);
  return pred;
}

}  // namespace ris::inference
