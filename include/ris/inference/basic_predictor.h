// The thesis' basic prediction algorithm (5.1.1), as the thesis describes it: the reference.
#pragma once

#include "ris/core/config.h"
#include "ris/inference/model_cache.h"
#include "ris/inference/prediction.h"

namespace ris::inference {

struct BasicParams {
  bool cache_models = true;  ///< Keep each word's PCA between queries (recomputed when the word changes).
  void validate() const {}

  template <class V>
  void fields(V& v) {
    v("cache_models", cache_models);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static BasicParams from_json(const nlohmann::json& j, const std::string& path = "basic") {
    return config::from_json<BasicParams>(j, path);
  }
};

/// 1. Generalization: a hyperplane per query word by PCA (normal = eigenvector of the smallest eigenvalue of
///    the word cloud's covariance, b = a · centre of mass).
/// 2. Intersection M of the query words' hyperplanes.
/// 3. Orthogonal projection of each word's centre of mass onto M (Modified Gram-Schmidt).
/// 4. Equal-weight average of the projections.
/// Special cases: q = 1 gives the centre of mass; q = N gives the intersection point by a direct solve;
/// q > N (not treated in the thesis) and parallel planes are solved in least squares and reported.
class BasicPredictor : public Predictor {
 public:
  explicit BasicPredictor(BasicParams params = {});
  std::string name() const override { return "basic"; }
  Prediction predict(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words) override;

 private:
  BasicParams params_;
  WordStatsCache cache_;
};

}  // namespace ris::inference
