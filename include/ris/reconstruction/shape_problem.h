// Object Reconstruction's search problem (thesis 5.1.3, I_2B) as a pagmo user-defined problem: the genome is
// k points on a canvas forming a closed shape (joined in angular order around their mean, by straight sides as in
// the thesis or by a smooth closed spline) filled with one colour; the fitness renders the shape with OpenCV,
// measures it with the vision component (the same feature code as perception) and sums the weighted, normalized
// absolute errors of its features against the target's.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>

#include "ris/core/config.h"
#include "ris/features/feature_schema.h"

namespace ris::reconstruction {

/// What a drawing must look like: target values of some image features (names from
/// vision::image_feature_names(), e.g. the drawing experiment's 12), with a weight each.
struct ShapeTarget {
  std::vector<std::string> names;  ///< Image feature names.
  Eigen::VectorXd values;          ///< Target raw values, in the units of vision::image_feature_schema().
  Eigen::VectorXd weights;         ///< Per feature weight (>= 0); empty means all 1.
  /// Throws InputError naming an unknown feature, a size mismatch, a non-finite value or a negative weight.
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("names", names)("values", values)("weights", weights);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  static ShapeTarget from_json(const nlohmann::json& j, const std::string& path = "target") {
    return config::from_json<ShapeTarget>(j, path);
  }
};

/// The canvas a shape is drawn on: `width` × `height` pixels of `background` (BGR).
struct Canvas {
  int width = 100;   ///< [px]
  int height = 100;  ///< [px]
  cv::Scalar background{0, 0, 0};
};

/// Normalized absolute error of each feature of `achieved` against `target` (both laid out by `names`), in the
/// normalization of `schema` (range hi − lo; periodic features by their circular difference over the period).
Eigen::VectorXd normalized_errors(const features::FeatureSchema& schema, const std::vector<std::string>& names,
                                  const Eigen::Ref<const Eigen::VectorXd>& achieved,
                                  const Eigen::Ref<const Eigen::VectorXd>& target);

/// The corners `points` (x0, y0, x1, y1, ...) joined in angular order around their mean: a star-shaped outline
/// that never crosses itself, so the drawing has no holes and its stroke is its outline.
pagmo::vector_double simple_polygon(const pagmo::vector_double& points);

/// How the genome's points outline a shape.
enum class Outline {
  polygon,  ///< The thesis: straight sides between the corners (an 8-point circle is an octagon at best).
  spline,   ///< ris: a closed centripetal Catmull-Rom spline through them: round where the points spread evenly,
            ///< a corner where two lie close together; centripetal, so it has no cusps or loops between points.
};
inline constexpr auto kOutlines =
    config::enum_table<Outline>({{"polygon", Outline::polygon}, {"spline", Outline::spline}});

/// Points per span of the spline outline.
inline constexpr int kSplineSamples = 8;

/// The closed outline `points` make (canvas pixels, x0, y0, ...): polygon, simple_polygon(points); spline,
/// kSplineSamples points per span of the spline through the points of simple_polygon(points), each span's first
/// at its point (a point repeated next to itself is kept once).
pagmo::vector_double outline_points(const pagmo::vector_double& points, Outline outline);

/// Draws the closed outline outline_points(points, outline) (canvas pixels) filled with `bgr` on `canvas`, into
/// `out` (reused when it has the right size and type).
void render_shape(const pagmo::vector_double& points, const Canvas& canvas, const cv::Scalar& bgr, cv::Mat& out,
                  Outline outline = Outline::polygon);

/// The image features of the largest object of a rendered canvas (everything that is not the background),
/// all 24, in vision::image_feature_schema() order. Empty when nothing is drawn.
Eigen::VectorXd measure_shape(const cv::Mat& image, const Canvas& canvas);

class ShapeProblem {
 public:
  ShapeProblem() = default;  // pagmo needs it
  /// `points` corners (>= 3). Throws InputError on a bad target, canvas or point count.
  ShapeProblem(ShapeTarget target, Canvas canvas, int points, cv::Scalar fill_bgr, Outline outline = Outline::polygon);

  /// The weighted sum of the normalized feature errors of the rendered shape; an empty drawing scores as if
  /// every feature were off by its whole range.
  pagmo::vector_double fitness(const pagmo::vector_double& x) const;
  /// Each point's x in [0, width − 1], y in [0, height − 1].
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const;
  std::string get_name() const { return "ris shape reconstruction"; }
  /// Fitness may run on several threads at once (its buffers are per thread).
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::constant; }

  /// The target's features as measured on the rendering of `x` (target order).
  Eigen::VectorXd measure(const pagmo::vector_double& x) const;
  const ShapeTarget& target() const { return target_; }
  const Canvas& canvas() const { return canvas_; }
  const cv::Scalar& fill() const { return fill_; }
  int points() const { return points_; }
  Outline outline() const { return outline_; }

 private:
  ShapeTarget target_;
  Canvas canvas_;
  int points_ = 8;
  cv::Scalar fill_{255, 255, 255};
  Outline outline_ = Outline::polygon;
  features::FeatureSchema schema_;       // the target's features on this canvas
  std::vector<std::size_t> index_;        // positions of the target's features among all 24
};

}  // namespace ris::reconstruction
