// The thesis' enhanced prediction algorithm (5.1.2), as the thesis describes it: the reference.
#pragma once

#include <optional>
#include <unordered_map>

#include "ris/core/config.h"
#include "ris/inference/clustering.h"
#include "ris/inference/model_cache.h"
#include "ris/inference/prediction.h"

namespace ris::inference {

struct EnhancedParams {
  double omega_max = 0.75;  ///< ω_max: clustering stops above this distance [normalized units].
  double theta_min = 0.0;   ///< Θ_min of Eq. 5.19 [normalized variance units]; 0 makes every word a plane.
  Linkage linkage = Linkage::single;
  bool cache_models = true;  ///< Keep each word's clusters and their PCA between queries.
  /// Throws InputError naming a negative or non-finite value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("omega_max", omega_max)("theta_min", theta_min)("linkage", linkage, kLinkages)("cache_models", cache_models);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static EnhancedParams from_json(const nlohmann::json& j, const std::string& path = "enhanced") {
    return config::from_json<EnhancedParams>(j, path);
  }
};

/// The basic algorithm with Context Detection and Hyperspherical Shape Detection:
/// - each word's points are clustered (single linkage stopped at ω_max);
/// - per query word, the cluster with the largest Cluster Bigram Co-Occurrence with the other query words
///   is used (Eq. 5.18; ties: the larger cluster, then the first one);
/// - a cluster whose sorted absolute eigenvalues differ consecutively by less than Θ_min is a hypersphere
///   (Eq. 5.19): it does not take part in M, and only its centre of mass is projected onto M;
/// - M is the intersection of the remaining hyperplanes (the whole space if none), then projection and
///   average as in the basic algorithm.
class EnhancedPredictor : public Predictor {
 public:
  explicit EnhancedPredictor(EnhancedParams params = {});
  std::string name() const override { return "enhanced"; }
  Prediction predict(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words) override;
  const EnhancedParams& params() const { return params_; }

 private:
  struct WordClusters {
    std::uint64_t revision = 0;
    std::size_t dimension = 0;                   // normalized dimension the clusters were made in
    std::vector<std::size_t> labels;             // per point of the word
    std::vector<std::vector<std::uint32_t>> members;  // rows of the word's point matrix, per cluster
    // Per cluster, computed when the cluster is first chosen: statistics with eigenvalues (Eq. 5.19) and
    // the hyperplane.
    std::vector<std::optional<PointStats>> stats;
    std::vector<std::optional<Hyperplane>> planes;
  };
  WordClusters& clusters(const grounding::SemanticPointCloud& cloud, grounding::WordId word);

  EnhancedParams params_;
  WordStatsCache cache_;
  std::uint64_t cloud_ = 0;  // SemanticPointCloud::instance() the clusters belong to
  std::unordered_map<grounding::WordId, WordClusters> clusters_;
};

}  // namespace ris::inference
