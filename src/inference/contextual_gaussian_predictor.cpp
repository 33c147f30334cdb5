#include "ris/inference/contextual_gaussian_predictor.h"
#include "ris/inference/detail/predictor_support.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"

namespace ris::inference {

using grounding::WordId;

namespace {

// The model cache key: the word, then its context as sorted (word, times) pairs.
std::vector<WordId> query_context_key(WordId word, std::vector<std::pair<WordId, std::size_t>> context) {
  std::sort(context.begin(), context.end());
  std::vector<WordId> key{word};
  for (const auto& [c, times] : context) key.insert(key.end(), times, c);
  return key;
}

}  // namespace

CovarianceModel parse_covariance_model(const std::string& name) { return kCovarianceModels.parse(name, "covariance"); }

std::string to_string(CovarianceModel model) { return kCovarianceModels.name(model); }

void ContextualParams::validate() const {
  if (min_support < 1) throw InputError("min_support must be at least 1 point, got 0");
  if (!std::isfinite(prior_weight) || prior_weight <= 0.0) {
    throw InputError(fmt::format("prior_weight must be a finite number of pseudo-points > 0, got {}", prior_weight));
  }
  if (!std::isfinite(prior_scale) || prior_scale <= 0.0) {
    throw InputError(fmt::format("prior_scale must be a finite fraction > 0, got {}", prior_scale));
  }
}

ContextualGaussianPredictor::ContextualGaussianPredictor(ContextualParams params)
    : params_(params), cache_(params.cache_models) {
  params_.validate();
}

const ContextualGaussianPredictor::Model& ContextualGaussianPredictor::model(
    const grounding::SemanticPointCloud& cloud, WordId word,
    const std::vector<std::pair<WordId, std::size_t>>& context) {
  std::vector<WordId> key = query_context_key(word, context);
  auto it = models_.find(key);
  if (it != models_.end()) return it->second;

  // Context level of each point: how many context words (as a multiset) its accompanying words hold.
  const auto& points = cloud.points_of(word);
  std::vector<std::size_t> level(points.size(), 0);
  std::size_t top = 0;
  if (!context.empty()) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      for (const auto& [c, times] : context) level[i] += std::min(times, cloud.accompanying_count(points[i], c));
      top = std::max(top, level[i]);
    }
  }
  // The most specific level with enough support.
  const std::size_t support = std::min(params_.min_support, points.size());
  std::size_t chosen = top;
  auto count_at = [&](std::size_t l) {
    return static_cast<std::size_t>(std::count_if(level.begin(), level.end(), [&](std::size_t v) { return v >= l; }));
  };
  while (chosen > 0 && count_at(chosen) < support) --chosen;

  const Eigen::MatrixXd& x = cache_.points(cloud, word);
  const Eigen::VectorXd& prior = cache_.prior_variance(cloud);
  const Eigen::Index n = x.cols();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
  std::size_t used = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (level[i] >= chosen) sum += x.row(static_cast<Eigen::Index>(i)).transpose(), ++used;
  }
  Model m;
  m.mean = sum / static_cast<double>(used);
  // Shrinkage toward the prior: (scatter + κ s diag(prior)) / (used + κ), κ = prior_weight, s = prior_scale.
  const double kappa = params_.prior_weight;
  const Eigen::VectorXd prior_diagonal = (kappa * params_.prior_scale) * prior;
  if (params_.covariance == CovarianceModel::diagonal) {
    // Per-feature variances only: O(points × N).
    Eigen::VectorXd squares = Eigen::VectorXd::Zero(n);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (level[i] >= chosen) squares += (x.row(static_cast<Eigen::Index>(i)).transpose() - m.mean).cwiseAbs2();
    }
    const Eigen::VectorXd variance = (squares + prior_diagonal) / (static_cast<double>(used) + kappa);
    m.covariance = variance.asDiagonal();
    m.precision = variance.cwiseInverse().asDiagonal();
  } else {
    Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(n, n);
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (level[i] < chosen) continue;
      const Eigen::VectorXd d = x.row(static_cast<Eigen::Index>(i)).transpose() - m.mean;
      scatter.selfadjointView<Eigen::Lower>().rankUpdate(d);
    }
    Eigen::MatrixXd cov = scatter.selfadjointView<Eigen::Lower>();
    cov.diagonal() += prior_diagonal;
    cov /= static_cast<double>(used) + kappa;
    if (params_.covariance == CovarianceModel::shrunk) {
      // Correlations scaled by used / (used + N); the variances stay.
      const Eigen::VectorXd variance = cov.diagonal();
      cov *= static_cast<double>(used) / (static_cast<double>(used) + static_cast<double>(n));
      cov.diagonal() = variance;
    }
    m.precision = cov.llt().solve(Eigen::MatrixXd::Identity(n, n));
    m.covariance = std::move(cov);
  }
  m.precision_mean = m.precision * m.mean;
  m.points_used = used;
  m.level = chosen;
  return models_.emplace(std::move(key), std::move(m)).first->second;
}

Prediction ContextualGaussianPredictor::predict(const grounding::SemanticPointCloud& cloud,
                                                const std::vector<std::string>& words) {
  const Query query = resolve_query(cloud, words);
  cache_.begin_query();
  // Models live until the cloud changes (or, uncached, for this query only); the pointers below rely on it.
  if (!params_.cache_models || models_cloud_ != cloud.instance() || models_revision_ != cloud.revision()) {
    models_.clear();
    models_cloud_ = cloud.instance();
    models_revision_ = cloud.revision();
  }
  Prediction pred;
  pred.algorithm = name();
  const auto n = static_cast<Eigen::Index>(cloud.schema().normalized_size());
  Eigen::MatrixXd precision = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd information = Eigen::VectorXd::Zero(n);
  std::vector<const Model*> models;
  for (WordId w : query.words) {
    const Model& m = model(cloud, w, query.context_counts(w));
    precision += m.precision;
    information += m.precision_mean;
    models.push_back(&m);
  }
  // The product of Gaussians: its mean maximizes the joint density of all the query words.
  pred.normalized = precision.llt().solve(information);
  pred.precision = precision;
  for (std::size_t i = 0; i < models.size(); ++i) {
    WordDiagnostics d;
    d.word = cloud.word(query.words[i]);
    d.model = "gaussian";
    d.points_used = models[i]->points_used;
    d.points_total = cloud.points_of(query.words[i]).size();
    d.cluster = models[i]->level;
    d.residual = (pred.normalized - models[i]->mean).norm();
    d.centre = cloud.schema().denormalize(models[i]->mean);
    pred.words.push_back(std::move(d));
  }
  // Contradictions are judged on the words' models in this context ("my left" against "my right").
  std::vector<WordGaussian> gaussians;
  for (const Model* m : models) gaussians.push_back({&m->mean, &m->covariance});
  finish_prediction(cloud, query, cache_, pred, &gaussians);
  return pred;
}

}  // namespace ris::inference
