// The drawing experiment (thesis 7.2; protocol in the brief): a robot imagines and draws objects it has never
// seen.
//
// 300 synthetic images of a coloured figure on black, each described by 7 words, one per slot, each slot with
// 3 values: vertical (top, middle, bottom), horizontal (left, center, right), brightness (dark, medium, bright),
// hue (red, green, blue), size (small, medium, large), aspect (fat, slim, thin) and shape (box, triangle,
// ellipse). Every generating parameter gets 1 % Gaussian noise. The 12 features of 7.2 are measured from the
// pixels: centroid y, x, mean hue, mean value, aspect ratio, area, rectangularity, max axis, min axis,
// solidity, arc, radius. A query's predicted features are the target of Object Reconstruction (5.1.3); the
// mental image's features are measured with the same code.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/grounding/semantic_point_cloud.h"
#include "ris/inference/predictor_factory.h"
#include "ris/reconstruction/reconstruction.h"

namespace ris::experiments {

/// The 12 features of thesis 7.2, in its order.
const std::vector<std::string>& drawing_feature_names();
/// The 7 word slots, each with its 3 words.
const std::vector<std::vector<std::string>>& drawing_slots();
/// The four queries of Figure 7.2.
const std::vector<std::vector<std::string>>& drawing_thesis_queries();

struct DrawingParams {
  std::uint64_t seed = 1;
  int samples = 300;            ///< Training images [count].
  int image_size = 100;         ///< Canvas width and height [px].
  double noise = 0.01;          ///< Gaussian noise on every generating parameter, relative to its range.
  std::vector<std::string> predictors = {"basic", "contextual"};
  inference::PredictorConfig config;               ///< Predictor parameters (defaults).
  reconstruction::ReconstructionParams reconstruction;  ///< Thesis GA by default.
  bool grid = true;             ///< Also imagine every valid 2-word query (Figure 7.2 as a grid).
  int comparison_seeds = 3;     ///< Seeds of the GA vs CMA-ES comparison per thesis query; 0 skips it.
  /// Throws InputError naming the bad value.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("seed", seed)("samples", samples)("image_size", image_size)("noise", noise)("predictors", predictors)(
        "config", config)("reconstruction", reconstruction)("grid", grid)("comparison_seeds", comparison_seeds);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static DrawingParams from_json(const nlohmann::json& j, const std::string& path = "drawing") {
    return config::from_json<DrawingParams>(j, path);
  }
};

/// One training image, as generated and as measured.
struct DrawingSample {
  std::vector<std::string> words;  ///< 7 words, slot order.
  Eigen::VectorXd features;        ///< The 12 features, drawing_feature_names() order.
  cv::Mat image;                   ///< The rendered image (BGR, black background).
};

/// Renders and measures `params.samples` images. Same seed, same dataset.
std::vector<DrawingSample> make_drawing_dataset(const DrawingParams& params);
/// The Semantic Point Cloud of a dataset, in the 12-feature schema of a `image_size` canvas.
grounding::SemanticPointCloud drawing_cloud(const std::vector<DrawingSample>& samples, int image_size);

/// One imagined query.
struct DrawingQuery {
  std::vector<std::string> words;
  std::string predictor;
  reconstruction::Reconstruction result;  ///< Its target is the prediction.
  bool positional = false; ///< The query names a vertical or horizontal position.
  bool in_region = true;   ///< The drawing's centroid lies in the thirds its position words name (true when
                           ///< it names none).
  bool bounded = true;     ///< Every predicted feature the words leave unnamed lies within the training data's
                           ///< range ± 10 % (hue, periodic, is always bounded).
  bool low_confidence = false;  ///< The prediction was flagged (contradictory words).
};

/// Evaluations and wall time of each optimizer to reach the same error on one query and seed.
struct OptimizerComparison {
  std::vector<std::string> words;
  std::uint64_t seed = 0;
  double threshold = 0.0;  ///< The fitness both reached: the worse of the two final fitnesses (single level: the
                           ///< drawing's weighted feature error on the canvas).
  unsigned long long ga_evaluations = 0, cmaes_evaluations = 0;
  double ga_seconds = 0.0, cmaes_seconds = 0.0;
  double ga_final = 0.0, cmaes_final = 0.0;
};

struct DrawingResult {
  DrawingParams params;
  grounding::SemanticPointCloud cloud;       ///< What the robot was taught (the training images).
  std::vector<DrawingQuery> thesis_queries;  ///< Per predictor, the four thesis queries.
  std::vector<DrawingQuery> grid;            ///< Per predictor, every valid 2-word query.
  std::vector<OptimizerComparison> comparison;
  double seconds = 0.0;
};

/// Runs the experiment; progress lines go to `progress` when given.
DrawingResult run_drawing(const DrawingParams& params, const std::function<void(const std::string&)>& progress = {});

/// Imagines one query against `cloud` (any image-feature subset schema) on a `width` × `height` canvas.
DrawingQuery imagine_query(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words,
                           inference::Predictor& predictor, int width, int height,
                           const reconstruction::ReconstructionParams& params,
                           const std::function<void(const evolution::GenerationLog&)>& progress = {});

/// report.md with the tables, fig7_2_<predictor>.png (the four queries), grid_<predictor>.png, the four
/// queries' mental models (png, svg, stroke and features JSON) and drawing.db (result.cloud). Returns the
/// files written.
std::vector<std::filesystem::path> write_drawing_report(const DrawingResult& result, const std::filesystem::path& dir);
nlohmann::json drawing_summary_json(const DrawingResult& result);

}  // namespace ris::experiments
