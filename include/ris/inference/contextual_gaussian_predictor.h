// ris' own predictor: a product of contextual word Gaussians.
//
// Why (the thesis' limits it addresses, see also its future lines 8.2):
//  - A hyperplane keeps one invariant per word and extends the word to infinity along every other
//    direction. With few samples its normal is not even unique, and a word without one clear invariant
//    ("middle", which is vertical *or* horizontal middle; "my", which is everywhere) gives an arbitrary
//    normal, so intersections land outside the data (Table 7.1's -40.7 and 111.4).
//  - The enhanced algorithm fixes some of this with two hand-set parameters (ω_max, Θ_min) whose right values
//    change per experiment (Tables 7.5, 7.6).
// The contextual predictor models each query word by a Gaussian in the normalized space: a word constrains
// the features it varies little in (small variance, a soft invariant) and leaves free those it varies a lot
// in. The predicted object is the most probable point under all the query words at once, the product of
// their Gaussians: precision-weighted means, with no intersection that can fail to exist or run to infinity.
//
// Context: a word's meaning can depend on the words it comes with ("my left" vs "your left", thesis 5.1.2).
// Instead of clustering with ω_max, the word's Gaussian is fitted on its points whose accompanying words
// (R_A) share the most words with the rest of the query; when fewer than min_support points reach that
// level, the next lower level is added, down to all of the word's points. This generalizes the Cluster
// Bigram Co-Occurrence of Eq. 5.18 without a distance threshold.
//
// Small samples: each word's variances are shrunk toward prior_scale times the cloud's per-feature variance
// by prior_weight pseudo-points, so one sample, identical samples or fewer samples than dimensions still
// give a well-defined, positive definite model (and never NaN). A person teaches a word with a handful of
// samples, and correlations estimated from a handful of samples are mostly noise (two samples always look
// perfectly correlated), so by default a word's Gaussian is diagonal: per feature, how much the word pins it
// down. The shrunk and full covariance models keep correlations for users with many samples per word.
//
// Recognition: the prediction carries its precision matrix, so objects are ranked by the Mahalanobis
// distance it defines: features the query pins down count, features it leaves free count little.
#pragma once

#include <map>

#include "ris/core/config.h"
#include "ris/inference/model_cache.h"
#include "ris/inference/prediction.h"

namespace ris::inference {

/// Which correlations between features a word's Gaussian keeps.
enum class CovarianceModel {
  diagonal,  ///< None: each feature on its own (the default).
  shrunk,    ///< The sample correlations scaled by p / (p + N), p the points used, N the dimension.
  full,      ///< The sample covariance as it is (still shrunk toward the prior).
};
inline constexpr auto kCovarianceModels = config::enum_table<CovarianceModel>(
    {{"diagonal", CovarianceModel::diagonal}, {"shrunk", CovarianceModel::shrunk}, {"full", CovarianceModel::full}});
CovarianceModel parse_covariance_model(const std::string& name);  ///< Throws InputError for an unknown name.
std::string to_string(CovarianceModel model);

struct ContextualParams {
  /// Fewest points a word's context level must have before lower levels are added [points].
  std::size_t min_support = 1;
  /// Weight of the prior covariance [pseudo-points].
  double prior_weight = 1.0;
  /// The prior covariance as a fraction of the cloud's per-feature variance [dimensionless]: the spread
  /// assumed for a word along a feature before its samples say otherwise.
  double prior_scale = 0.1;
  CovarianceModel covariance = CovarianceModel::diagonal;
  bool cache_models = true;  ///< Keep the Gaussians of (word, context) pairs between queries.
  /// Throws InputError naming a bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("min_support", min_support)("prior_weight", prior_weight)("prior_scale", prior_scale)(
        "covariance", covariance, kCovarianceModels)("cache_models", cache_models);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ContextualParams from_json(const nlohmann::json& j, const std::string& path = "contextual") {
    return config::from_json<ContextualParams>(j, path);
  }
};

class ContextualGaussianPredictor : public Predictor {
 public:
  explicit ContextualGaussianPredictor(ContextualParams params = {});
  std::string name() const override { return "contextual"; }
  Prediction predict(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words) override;
  const ContextualParams& params() const { return params_; }

 private:
  /// A word's Gaussian in one context.
  struct Model {
    Eigen::VectorXd mean;
    Eigen::MatrixXd covariance;
    Eigen::MatrixXd precision;
    Eigen::VectorXd precision_mean;  // precision * mean
    std::size_t points_used = 0;
    std::size_t level = 0;  // context words shared by the points used
  };
  /// `context`: Query::context_counts() of the word.
  const Model& model(const grounding::SemanticPointCloud& cloud, grounding::WordId word,
                     const std::vector<std::pair<grounding::WordId, std::size_t>>& context);

  ContextualParams params_;
  WordStatsCache cache_;
  std::uint64_t models_revision_ = 0;
  std::uint64_t models_cloud_ = 0;  // SemanticPointCloud::instance() the models belong to
  std::map<std::vector<grounding::WordId>, Model> models_;  // key: word, then its sorted context
};

}  // namespace ris::inference
