// Object Recognition I_2A (thesis 5.1, Eq. 5.3): which object of a scene best fits a prediction.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/features/feature_schema.h"
#include "ris/features/scene_object.h"
#include "ris/inference/prediction.h"

namespace ris::inference {

enum class Metric {
  euclidean,  ///< The thesis' metric: Euclidean distance in the normalized space.
  predictor,  ///< The prediction's own metric: Mahalanobis under its precision, Euclidean if it has none.
};
inline constexpr auto kMetrics =
    config::enum_table<Metric>({{"euclidean", Metric::euclidean}, {"predictor", Metric::predictor}});

Metric parse_metric(const std::string& name);  ///< "euclidean" or "predictor"; throws InputError otherwise.

struct Match {
  std::size_t index;  ///< Index into the scene.
  double distance;    ///< In the metric's units (normalized units, or Mahalanobis units).
};

struct Ranking {
  std::vector<Match> matches;  ///< Best first; empty for an empty scene (a normal outcome).
  std::string metric;          ///< "euclidean" or "mahalanobis".
};

/// Ranks the scene's objects by distance to the prediction. Throws InputError naming an object whose
/// feature count differs from the schema or that holds a non-finite feature.
Ranking recognize(const Prediction& prediction, const features::FeatureSchema& schema,
                  const std::vector<features::SceneObject>& scene, Metric metric = Metric::predictor);

}  // namespace ris::inference
