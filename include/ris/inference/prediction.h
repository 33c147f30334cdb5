// Prediction I_1 (thesis 5.1, Eq. 5.2): the features of an object described by a query of words.
//
// Every predictor works in the schema's normalized space (see grounding/feature_schema.h) and reports its
// result in both normalized and raw units, with diagnostics of how it got there.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "ris/grounding/semantic_point_cloud.h"

namespace ris::inference {

/// How one query word took part in a prediction.
struct WordDiagnostics {
  std::string word;
  /// "centre" (q = 1: the centre of mass), "plane" (a hyperplane of M), "sphere" (Eq. 5.19: only its centre
  /// of mass is projected on M), or "gaussian" (the contextual predictor's model).
  std::string model;
  std::size_t points_used = 0;   ///< Points of the word the model was fitted on.
  std::size_t points_total = 0;  ///< Points of the word in the cloud.
  std::size_t cluster = 0;       ///< Chosen cluster (enhanced) or context level (contextual); 0 otherwise.
  std::size_t clusters = 1;      ///< Number of clusters of the word (enhanced).
  /// The smallest eigenvalue was not simple (fewer independent samples than dimensions): the normal was
  /// chosen deterministically inside its eigenspace (see word_model.h).
  bool normal_ambiguous = false;
  std::size_t null_dimension = 0;  ///< Dimension of that eigenspace (1 when the normal is unique).
  /// Planes: |a·x − b| at the prediction; spheres and gaussians: distance from the word's centre to the
  /// prediction. Normalized units.
  double residual = 0.0;
  Eigen::VectorXd centre;  ///< Centre of mass of the points used, raw units.
};

/// The result of I_1.
struct Prediction {
  std::string algorithm;        ///< "basic", "enhanced", "contextual".
  Eigen::VectorXd point;        ///< Predicted features, raw units (length n).
  Eigen::VectorXd normalized;   ///< The same point in the normalized space (length N >= n).
  /// Precision (inverse covariance) of the prediction in the normalized space, when the predictor has one;
  /// recognition then uses the Mahalanobis distance it defines.
  std::optional<Eigen::MatrixXd> precision;
  std::vector<WordDiagnostics> words;  ///< One per distinct query word, in query order.
  std::vector<std::string> duplicates; ///< Query words given more than once (used once as a constraint).
  /// Dimension of the intersection M in the normalized space (N − rank of the normals); N when no word
  /// constrains it. -1 for predictors without an M.
  int m_dimension = -1;
  bool least_squares = false;  ///< M was found in least squares (more constraints than dimensions, or parallel).
  bool overdetermined = false; ///< More independent-looking constraints than dimensions (q > N).
  /// Some query words look contradictory (never taught together and their data do not overlap), or the
  /// hyperplanes do not intersect. `warnings` says which.
  bool low_confidence = false;
  std::vector<std::string> warnings;
  /// Periodic features whose predicted angle is undefined (e.g. an average of opposite hues).
  std::vector<std::size_t> undefined_angles;
  /// Features whose predicted value lies outside the schema's lo..hi by more than kRangeTolerance of the range
  /// (each also has a warning); the prediction is then no object the schema describes.
  std::vector<std::size_t> out_of_range;
  /// How far past lo or hi a prediction may fall, as a fraction of hi − lo, before it is flagged.
  static constexpr double kRangeTolerance = 1e-6;

  nlohmann::json to_json(const features::FeatureSchema& schema) const;
};

/// A predictor I_1. `predict` may cache per-word models between calls (keyed by the cloud's revisions), so
/// it is not const and an instance must not be shared between threads.
class Predictor {
 public:
  virtual ~Predictor() = default;
  virtual std::string name() const = 0;
  /// Throws InputError for an empty query or an empty cloud, UnknownWordError for a word not in the
  /// dictionary (naming it and the nearest known words).
  virtual Prediction predict(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words) = 0;
};

}  // namespace ris::inference
