// Object Reconstruction (thesis 5.1.3, I_2B): from predicted features to a mental image, by evolution.
//
// Two-level scheme (after Logie's visual cache and inner scribe): the shape is first evolved on a small canvas
// against the non-spatial features (the centroid left out; sizes scaled to the small canvas), then its points
// are scaled up and placed on the large canvas at the predicted centroid, and refined there against every
// feature (scaling changes the pixels a small drawing is made of); the final drawing is measured there.
// With `two_level` off, the shape is evolved on the large canvas against every feature.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "ris/core/config.h"
#include "ris/evolution/evolve.h"
#include "ris/reconstruction/shape_problem.h"

namespace ris::reconstruction {

struct ReconstructionParams {
  int points = 8;                 ///< Corners of the shape (the genome has 2 × points genes).
  Outline outline = Outline::polygon;  ///< polygon: the thesis' straight sides; spline: ris' smooth outline.
  bool two_level = true;          ///< The 5.1.3 scheme; off evolves on the large canvas directly.
  int small_canvas_px = 64;       ///< Side of the small (visual cache) canvas [px], at most the large one's.
  int refine_stall_generations = 20;  ///< Two-level: refine the placed shape on the large canvas against every
                                      ///< feature until this many generations bring nothing; 0 skips it.
  int population = 30;            ///< Individuals.
  evolution::Optimizer optimizer = evolution::Optimizer::thesis_ga;
  evolution::SteadyStateGAParams ga;         ///< Thesis values by default: tournament 3, mutation 0.7, stall 50.
  int cmaes_max_generations = 400;  ///< CMA-ES: at most this many generations [generations].
  double cmaes_sigma0 = 0.3;      ///< CMA-ES: initial step, relative to the bounds.
  int threads = 1;                ///< GA fitness evaluations in parallel: 1 = the calling thread, 0 = all cores,
                                  ///< n > 1 = at most n (evolve.h). pagmo 2.18's CMA-ES has no batch evaluator.
  std::uint64_t seed = 1;         ///< Seeds the initial population and the optimizer.

  /// Throws InputError naming the bad field.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("points", points)("outline", outline, kOutlines)("two_level", two_level)("small_canvas_px", small_canvas_px)(
        "refine_stall_generations", refine_stall_generations)("population", population)(
        "optimizer", optimizer, evolution::kOptimizers)("ga", ga)("cmaes_max_generations", cmaes_max_generations)(
        "cmaes_sigma0", cmaes_sigma0)("threads", threads)("seed", seed);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ReconstructionParams from_json(const nlohmann::json& j, const std::string& path = "reconstruction") {
    return config::from_json<ReconstructionParams>(j, path);
  }
};

/// Where a drawing goes in the world, for the stroke trajectory in metres: the canvas spans a rectangle of the
/// surface; surface x runs along canvas +u, surface y along canvas −v (up), from the canvas' bottom-left corner.
struct DrawingSurface {
  double width_m = 0.2;   ///< Width the canvas covers on the surface [m].
  double height_m = 0.2;  ///< Height the canvas covers [m].
  double z_m = 0.0;       ///< Height of the surface in its frame [m] (constant along the stroke).
  /// Throws InputError "<what> W,H,Z: width and height must be positive and z finite [m]" otherwise.
  void validate(const std::string& what = "drawing surface") const;
};

struct Reconstruction {
  std::vector<std::string> names;       ///< The target's features.
  Eigen::VectorXd target;               ///< Target values (names order), clipped to the schema's ranges.
  std::vector<std::string> clipped;     ///< Features whose predicted value lay outside the schema's range.
  Eigen::VectorXd achieved;             ///< Measured on the final drawing (names order); empty if nothing drawn.
  Eigen::VectorXd errors;               ///< Normalized absolute errors per feature (large-canvas schema).
  double mean_error = 0.0;              ///< Mean of `errors`.
  double mean_shape_error = 0.0;        ///< Mean of `errors` without the centroid and the colour features (which
                                        ///< the placement and the fill set directly).
  double fitness = 0.0;                 ///< The final drawing's fitness on the large canvas (weighted sum).
  double cache_fitness = 0.0;           ///< Two-level: the best fitness on the small canvas (level 1).
  std::vector<Eigen::Vector2d> points;  ///< The shape's outline on the large canvas [px], the stroke drawn: its
                                        ///< corners (polygon) or the spline through them, sampled (spline).
  std::vector<Eigen::Vector2d> corners; ///< The evolved points, in angular order [px].
  Outline outline = Outline::polygon;
  cv::Scalar fill;                      ///< BGR fill colour (from the target's hue, saturation, value).
  Canvas canvas;                        ///< The large canvas.
  cv::Mat image;                        ///< The mental image: the shape drawn on the large canvas.
  unsigned long long evaluations = 0;   ///< Fitness evaluations, initial population included.
  int generations = 0;
  double seconds = 0.0;                 ///< Wall time of the evolution.
  std::vector<evolution::GenerationLog> log;       ///< Best fitness per generation.
  evolution::Optimizer optimizer = evolution::Optimizer::thesis_ga;
};

/// Reconstructs a shape whose features approach `target` on `canvas`. Progress (per generation) goes to
/// `progress` when given. Throws InputError on a bad target or parameters.
Reconstruction reconstruct(const ShapeTarget& target, const Canvas& canvas, const ReconstructionParams& params,
                           const std::function<void(const evolution::GenerationLog&)>& progress = {});

/// The fill colour for a target: HSV from its h_mean, s_mean, v_mean when present (s defaults to 255 and v to 255).
cv::Scalar fill_color(const ShapeTarget& target);

/// The mental model as SVG (a filled polygon on the canvas' background), as PNG, the stroke as JSON (closed
/// polyline in canvas pixels and in metres on `surface`), and target vs achieved features as JSON.
std::string to_svg(const Reconstruction& r);
nlohmann::json stroke_json(const Reconstruction& r, const DrawingSurface& surface);
nlohmann::json features_json(const Reconstruction& r);
/// Writes <stem>.png, <stem>.svg, <stem>_stroke.json and <stem>_features.json; throws InputError on I/O failure.
void write_reconstruction(const Reconstruction& r, const std::string& png_path, const DrawingSurface& surface = {});

}  // namespace ris::reconstruction
