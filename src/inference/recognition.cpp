#include "ris/inference/recognition.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "ris/core/error.h"

namespace ris::inference {

Metric parse_metric(const std::string& name) { return kMetrics.parse(name, "metric"); }

Ranking recognize(const Prediction& prediction, const features::FeatureSchema& schema,
                  const std::vector<features::SceneObject>& scene, Metric metric) {
  const bool mahalanobis = metric == Metric::predictor && prediction.precision.has_value();
  Ranking ranking;
  ranking.metric = mahalanobis ? "mahalanobis" : "euclidean";
  Eigen::VectorXd z(static_cast<Eigen::Index>(schema.normalized_size()));
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const features::SceneObject& o = scene[i];
    if (static_cast<std::size_t>(o.features.size()) != schema.size()) {
      throw InputError(fmt::format("scene object {} ('{}') has {} features, expected {}", i, o.label,
                                   o.features.size(), schema.size()));
    }
    if (!o.features.allFinite()) {
      throw InputError(fmt::format("scene object {} ('{}') has a non-finite feature", i, o.label));
    }
    schema.normalize(o.features, z);
    const Eigen::VectorXd d = z - prediction.normalized;
    const double dist = mahalanobis ? std::sqrt(std::max(0.0, d.dot(*prediction.precision * d))) : d.norm();
    ranking.matches.push_back(Match{i, dist});
  }
  std::stable_sort(ranking.matches.begin(), ranking.matches.end(),
                   [](const Match& a, const Match& b) { return a.distance < b.distance; });
  return ranking;
}

}  // namespace ris::inference
