// What writing a predictor takes, beyond its public interface (prediction.h): the query resolved against the
// dictionary, the Gaussians a predictor modelled its words with, and the shared finish of every prediction
// (raw point, undefined angles, duplicates, the contradiction check). The thesis' predictors and ris' own use it;
// a user of predictions does not need it.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ris/grounding/semantic_point_cloud.h"
#include "ris/inference/model_cache.h"
#include "ris/inference/prediction.h"

namespace ris::inference {

/// A query resolved against the dictionary.
struct Query {
  std::vector<grounding::WordId> words;        ///< Distinct words, in query order.
  std::vector<grounding::WordId> occurrences;  ///< Every word as given, duplicates included.
  std::vector<std::string> duplicates;
  /// The query minus one occurrence of `w`: the context words of w (Eq. 5.18).
  std::vector<grounding::WordId> context_of(grounding::WordId w) const;
  /// context_of(w) as distinct words, in query order, each with how often it was said.
  std::vector<std::pair<grounding::WordId, std::size_t>> context_counts(grounding::WordId w) const;
};

/// Resolves words, throwing as Predictor::predict documents.
Query resolve_query(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words);

/// A query word's Gaussian as a predictor modelled it, in the normalized space; a view of the predictor's
/// own model, which must outlive the call it is passed to.
struct WordGaussian {
  const Eigen::VectorXd* mean;
  const Eigen::MatrixXd* covariance;
};

/// Fills the shared parts of a prediction from its normalized point (used by every predictor): the raw
/// point, undefined angles, duplicates, and the contradiction check. Two distinct query words are
/// contradictory when no push ever had both and the Mahalanobis distance between their Gaussians is
/// improbable under a chi-square law with N degrees of freedom (Wilson–Hilferty z > kContradictionZ);
/// "left right" is the typical case. The Gaussians are `models` (one per distinct query word, in query order)
/// when the predictor has its own, else each word's whole cloud with its covariance shrunk toward the cloud's
/// prior variance by one pseudo-point. Such a prediction is flagged low_confidence with a warning naming the
/// words.
void finish_prediction(const grounding::SemanticPointCloud& cloud, const Query& query, WordStatsCache& cache,
                       Prediction& prediction, const std::vector<WordGaussian>* models = nullptr);

/// One-sided z of the contradiction test (p < 0.001).
inline constexpr double kContradictionZ = 3.09;

}  // namespace ris::inference
