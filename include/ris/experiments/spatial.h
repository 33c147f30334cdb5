// The spatial-language experiment, synthetic test (thesis 7.3.1; protocol in the brief).
//
// 100×100 images with one white circle on black at a random position; the features are the circle's centroid
// measured from the pixels (x to the right, y up, in pixels). Each axis is cut in thirds. A sample is described
// by its vertical word (top/middle/bottom) and its horizontal word (left/middle/right). In the possessive
// variant a coin flip describes it from the demonstrator's view ("my": as above) or the robot's ("your": left
// and right swap, top and bottom stay). 70 % of the samples are taught, 30 % are kept for the RSS of Table 7.2.
//
// Cell score: a query is right when its predicted point falls in the area its words name (for "your",
// mirrored left-right). Two-word variant: the 9 area queries; possessive: the 18 my/your area queries.
// Novel (beyond the thesis): the 9 two-word area queries, each against a cloud from which every sample of
// that combination was removed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/grounding/semantic_point_cloud.h"
#include "ris/inference/predictor_factory.h"

namespace ris::experiments {

/// The thesis predictors' parameters for this experiment: enhanced ω_max = 0.25, Θ_min = 0.03
/// (normalized units, the image side being 1), chosen as the README explains.
inference::PredictorConfig spatial_thesis_config();

struct SpatialParams {
  std::uint64_t seed = 1;
  int samples = 300;            ///< Images generated [count].
  double train_fraction = 0.7;  ///< Share of the samples taught; the rest is the test set.
  int image_size = 100;         ///< Image width and height [px].
  int circle_radius = 5;        ///< Radius of the white circle [px].
  /// Predictors to run, each on the same data.
  std::vector<std::string> predictors = {"basic", "enhanced", "contextual"};
  /// Their parameters. The thesis' predictors take this experiment's documented values (see
  /// spatial_thesis_config()); ris' own predictor keeps its defaults everywhere.
  inference::PredictorConfig config = spatial_thesis_config();
  /// Throws InputError naming a bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("seed", seed)("samples", samples)("train_fraction", train_fraction)("image_size", image_size)(
        "circle_radius", circle_radius)("predictors", predictors)("config", config);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static SpatialParams from_json(const nlohmann::json& j, const std::string& path = "spatial") {
    return config::from_json<SpatialParams>(j, path);
  }
};

/// One generated image, described.
struct SpatialSample {
  double x = 0.0, y = 0.0;          ///< Measured centroid [px], x right, y up.
  double drawn_x = 0.0, drawn_y = 0.0;  ///< Centre the circle was drawn at [px], same frame (ground truth).
  int column = 0, row = 0;          ///< Third of the image it falls in: column 0 = left, row 0 = bottom.
  std::string possessive;           ///< "", "my" or "your".
  std::vector<std::string> words;   ///< As taught: [possessive,] vertical, horizontal.
};

struct SpatialDataset {
  std::vector<SpatialSample> train, test;
};

/// Renders and measures the samples of one variant. Same seed, same dataset.
SpatialDataset make_spatial_dataset(const SpatialParams& params, bool possessive);

/// The feature schema of the experiment: centroid_x, centroid_y in [0, image_size] px.
features::FeatureSchema spatial_schema(const SpatialParams& params);

/// The five words of Tables 7.1–7.4, in the thesis' order.
const std::vector<std::string>& spatial_words();

/// One cell of a word×word table.
struct SpatialTableCell {
  bool defined = false;              ///< False for contradictory pairs ("*").
  Eigen::Vector2d predicted{0, 0};   ///< Predicted (x, y) [px].
  bool low_confidence = false;
  bool has_rss = false;              ///< False when no test sample carries both words ("*").
  Eigen::Vector2d rss{0, 0};         ///< Eq. 7.1 over the test samples with both words [px].
  std::size_t test_samples = 0;
};

/// A 5×5 table in spatial_words() order (rows, then columns).
struct SpatialTable {
  std::string possessive;  ///< "", "my" or "your".
  std::vector<std::vector<SpatialTableCell>> cells;
};

/// One area query of the cell score.
struct SpatialQuery {
  std::vector<std::string> words;
  int row = 0, column = 0;  ///< The area the words name (row 0 = bottom, column 0 = left, after mirroring).
  Eigen::Vector2d predicted{0, 0};
  bool right = false;
  bool low_confidence = false;
};

struct SpatialVariantResult {
  std::string predictor;
  bool possessive = false;
  std::vector<SpatialTable> tables;    ///< One (two-word), or two ("my", "your").
  std::vector<SpatialQuery> queries;   ///< 9 or 18 area queries.
  int right() const;
  int of() const { return static_cast<int>(queries.size()); }
};

struct SpatialResult {
  SpatialParams params;
  std::vector<SpatialVariantResult> two_word;    ///< Per predictor, in params.predictors order.
  std::vector<SpatialVariantResult> possessive;  ///< Per predictor.
  /// Beyond the thesis, per predictor: the 9 two-word area queries, each asked of a cloud taught without
  /// any sample of that word combination, so every answer combines words never taught together.
  std::vector<SpatialVariantResult> novel;
  /// What was taught in each variant (the 70 % training samples), e.g. to keep in a store.
  grounding::SemanticPointCloud two_word_cloud, possessive_cloud;
  double seconds = 0.0;                          ///< Wall time of the run.
  nlohmann::json to_json() const;
};

/// Runs both variants with every predictor on the same data.
SpatialResult run_spatial(const SpatialParams& params);

/// Cell scores over several seeds.
struct SpatialSweep {
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> predictors;
  std::vector<std::vector<int>> two_word;    ///< [predictor][seed] right of 9.
  std::vector<std::vector<int>> possessive;  ///< [predictor][seed] right of 18.
  std::vector<std::vector<int>> novel;       ///< [predictor][seed] right of 9, combinations held out.
  nlohmann::json to_json() const;
  std::string to_markdown() const;
};

/// Runs run_spatial for every seed; `progress(done, total)` is called after each seed.
SpatialSweep run_spatial_sweep(SpatialParams params, const std::vector<std::uint64_t>& seeds,
                               const std::function<void(std::size_t, std::size_t)>& progress = {});

}  // namespace ris::experiments
