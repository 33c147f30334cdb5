#include "ris/reconstruction/shape_problem.h"

#include <cmath>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"
#include "ris/vision/image_features.h"
#include "ris/vision/image_segmentation.h"

namespace ris::reconstruction {

void ShapeTarget::validate() const {
  if (names.empty()) throw InputError("shape target: no feature named");
  if (static_cast<std::size_t>(values.size()) != names.size())
    throw InputError(fmt::format("shape target: {} values for {} feature names", values.size(), names.size()));
  if (weights.size() != 0 && weights.size() != values.size())
    throw InputError(fmt::format("shape target: {} weights for {} features", weights.size(), values.size()));
  const auto& all = vision::image_feature_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(all.begin(), all.end(), names[i]) == all.end())
      throw InputError(fmt::format("shape target: '{}' is not an image feature", names[i]));
    if (!std::isfinite(values[static_cast<Eigen::Index>(i)]))
      throw InputError(fmt::format("shape target: {} = {} is not finite", names[i], values[static_cast<Eigen::Index>(i)]));
    if (weights.size() != 0 && !(weights[static_cast<Eigen::Index>(i)] >= 0.0))
      throw InputError(fmt::format("shape target: weight of {} = {} must be >= 0", names[i], weights[static_cast<Eigen::Index>(i)]));
  }
}

Eigen::VectorXd normalized_errors(const features::FeatureSchema& schema, const std::vector<std::string>& names,
                                  const Eigen::Ref<const Eigen::VectorXd>& achieved,
                                  const Eigen::Ref<const Eigen::VectorXd>& target) {
  Eigen::VectorXd e(static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto k = schema.index_of(names[i]);
    if (!k) throw InputError(fmt::format("normalized_errors: the schema has no feature '{}'", names[i]));
    const features::FeatureDef& d = schema[*k];
    const double range = d.hi - d.lo;
    double diff = std::abs(achieved[static_cast<Eigen::Index>(i)] - target[static_cast<Eigen::Index>(i)]);
    if (d.periodic) {
      diff = std::fmod(diff, range);
      diff = std::min(diff, range - diff);
    }
    e[static_cast<Eigen::Index>(i)] = diff / range;
  }
  return e;
}

pagmo::vector_double simple_polygon(const pagmo::vector_double& points) {
  const std::size_t n = points.size() / 2;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += points[2 * i];
    my += points[2 * i + 1];
  }
  mx /= std::max<std::size_t>(n, 1);
  my /= std::max<std::size_t>(n, 1);
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::atan2(points[2 * a + 1] - my, points[2 * a] - mx) < std::atan2(points[2 * b + 1] - my, points[2 * b] - mx);
  });
  pagmo::vector_double out(points.size());
  for (std::size_t i = 0; i < n; ++i) {
    out[2 * i] = points[2 * order[i]];
    out[2 * i + 1] = points[2 * order[i] + 1];
  }
  return out;
}

pagmo::vector_double outline_points(const pagmo::vector_double& points, Outline outline) {
  const pagmo::vector_double corners = simple_polygon(points);
  if (outline == Outline::polygon || corners.size() < 6) return corners;
  // Barry and Goldman's pyramid for the centripetal Catmull-Rom span P1 → P2 (knots spaced by the square root
  // of the chord), each span from its neighbours P0 and P3.
  const std::size_t n = corners.size() / 2;
  auto at = [&](std::size_t i) {
    i %= n;
    return Eigen::Vector2d(corners[2 * i], corners[2 * i + 1]);
  };
  // A knot step of zero (two points at one place) is given a tiny one: the span is then a point or a line.
  auto step = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return std::max(1e-6, std::sqrt((b - a).norm())); };
  pagmo::vector_double out;
  out.reserve(corners.size() * kSplineSamples);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d p0 = at(i + n - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
    const double t0 = 0.0, t1 = t0 + step(p0, p1), t2 = t1 + step(p1, p2), t3 = t2 + step(p2, p3);
    for (int k = 0; k < kSplineSamples; ++k) {
      const double t = t1 + (t2 - t1) * k / kSplineSamples;
      const Eigen::Vector2d a1 = ((t1 - t) * p0 + (t - t0) * p1) / (t1 - t0);
      const Eigen::Vector2d a2 = ((t2 - t) * p1 + (t - t1) * p2) / (t2 - t1);
      const Eigen::Vector2d a3 = ((t3 - t) * p2 + (t - t2) * p3) / (t3 - t2);
      const Eigen::Vector2d b1 = ((t2 - t) * a1 + (t - t0) * a2) / (t2 - t0);
      const Eigen::Vector2d b2 = ((t3 - t) * a2 + (t - t1) * a3) / (t3 - t1);
      const Eigen::Vector2d c = ((t2 - t) * b1 + (t - t1) * b2) / (t2 - t1);
      // Two corners at one place make a span of one point: it is kept once.
      if (out.size() >= 2 && std::abs(out[out.size() - 2] - c.x()) < 1e-9 && std::abs(out.back() - c.y()) < 1e-9) continue;
      out.push_back(c.x());
      out.push_back(c.y());
    }
  }
  if (out.size() >= 4 && std::abs(out[0] - out[out.size() - 2]) < 1e-9 && std::abs(out[1] - out.back()) < 1e-9) out.resize(out.size() - 2);
  return out;
}

void render_shape(const pagmo::vector_double& points, const Canvas& canvas, const cv::Scalar& bgr, cv::Mat& out,
                  Outline outline) {
  out.create(canvas.height, canvas.width, CV_8UC3);
  out.setTo(canvas.background);
  // The outline (corners in angular order, or the spline through them), at sub-pixel precision (8 fractional
  // bits) so that small moves of a point change the drawing.
  constexpr int kShift = 8;
  const pagmo::vector_double ordered = outline_points(points, outline);
  std::vector<cv::Point> poly(ordered.size() / 2);
  for (std::size_t i = 0; i < poly.size(); ++i)
    poly[i] = {static_cast<int>(std::lround(ordered[2 * i] * (1 << kShift))),
               static_cast<int>(std::lround(ordered[2 * i + 1] * (1 << kShift)))};
  const cv::Point* pts = poly.data();
  const int n = static_cast<int>(poly.size());
  cv::fillPoly(out, &pts, &n, 1, bgr, cv::LINE_8, kShift);
}

namespace {
// Everything that is not the background is the shape: HSV hue band over the whole circle, value >= 1 on black.
vision::SegmentationParams shape_segmentation() {
  vision::SegmentationParams p;
  p.method = vision::SegmentationMethod::hsv_hue;
  p.hsv = {0.0, 360.0, vision::Band::pass, 0.0, 1.0};
  p.morphology = vision::Morphology::none;
  p.min_area_px = 1.0;
  p.max_objects = 1;
  return p;
}
}  // namespace

Eigen::VectorXd measure_shape(const cv::Mat& image, const Canvas& canvas) {
  if (canvas.background != cv::Scalar(0, 0, 0))
    throw InputError("measure_shape: only a black background is supported (the drawing experiment's)");
  thread_local vision::ImageSegmenter segmenter(shape_segmentation());
  thread_local vision::ImageSegmentation seg;
  vision::Frame frame;
  frame.bgr = image;
  segmenter.segment(frame, seg);
  if (seg.objects.empty()) return {};
  return seg.objects[0].features;
}

ShapeProblem::ShapeProblem(ShapeTarget target, Canvas canvas, int points, cv::Scalar fill_bgr, Outline outline)
    : target_(std::move(target)), canvas_(canvas), points_(points), fill_(fill_bgr), outline_(outline) {
  target_.validate();
  if (canvas_.width < 8 || canvas_.height < 8)
    throw InputError(fmt::format("shape problem: canvas {}x{} must be at least 8x8 pixels", canvas_.width, canvas_.height));
  if (points_ < 3) throw InputError(fmt::format("shape problem: {} points cannot enclose a shape (at least 3)", points_));
  if (target_.weights.size() == 0) target_.weights = Eigen::VectorXd::Ones(target_.values.size());
  const features::FeatureSchema full = vision::image_feature_schema(canvas_.width, canvas_.height);
  schema_ = full.select(target_.names);
  for (const auto& n : target_.names) index_.push_back(*full.index_of(n));
}

std::pair<pagmo::vector_double, pagmo::vector_double> ShapeProblem::get_bounds() const {
  pagmo::vector_double lb(2 * static_cast<std::size_t>(points_), 0.0), ub(lb.size());
  for (std::size_t i = 0; i < ub.size(); i += 2) {
    ub[i] = canvas_.width - 1;
    ub[i + 1] = canvas_.height - 1;
  }
  return {lb, ub};
}

Eigen::VectorXd ShapeProblem::measure(const pagmo::vector_double& x) const {
  thread_local cv::Mat image;
  render_shape(x, canvas_, fill_, image, outline_);
  const Eigen::VectorXd all = measure_shape(image, canvas_);
  if (all.size() == 0) return {};
  Eigen::VectorXd f(static_cast<Eigen::Index>(index_.size()));
  for (std::size_t i = 0; i < index_.size(); ++i) f[static_cast<Eigen::Index>(i)] = all[static_cast<Eigen::Index>(index_[i])];
  return f;
}

pagmo::vector_double ShapeProblem::fitness(const pagmo::vector_double& x) const {
  const Eigen::VectorXd f = measure(x);
  if (f.size() == 0) return {target_.weights.sum()};  // nothing drawn: every feature off by its whole range
  return {target_.weights.dot(normalized_errors(schema_, target_.names, f, target_.values))};
}

}  // namespace ris::reconstruction
