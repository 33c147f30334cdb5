#include "ris/robot/arm_drawing.h"
#include "ris/features/names.h"

#include <algorithm>
#include <fmt/format.h>

#include "ris/core/error.h"
#include "ris/reconstruction/shape_problem.h"
#include "ris/vision/image_features.h"

namespace ris::robot {

namespace fn = features::name;

namespace {
Eigen::Vector3d shape_of(const Eigen::VectorXd& features) {
  return {features[vision::kAspectRatio], features[vision::kRectangularity], features[vision::kSolidity]};
}
}  // namespace

void ArmDrawingParams::validate() const {
  sheet.validate();
  if (!(pen_width_m > 0.0 && pen_width_m < 0.05))
    throw InputError(fmt::format("drawing: pen_width_m = {} must be in (0, 0.05)", pen_width_m));
  if (capture_scale < 1 || capture_scale > 16)
    throw InputError(fmt::format("drawing: capture_scale = {} must be in 1..16", capture_scale));
  if (!(fill_spacing_m > 0.0 && fill_spacing_m < 0.05))
    throw InputError(fmt::format("drawing: fill_spacing_m = {} must be in (0, 0.05)", fill_spacing_m));
}

const std::vector<std::string>& drawn_shape_features() {
  static const std::vector<std::string> n = {fn::aspect_ratio, fn::rectangularity, fn::solidity};
  return n;
}

std::vector<Eigen::Vector2d> stroke_on_sheet(const reconstruction::Reconstruction& mental, const sim::DrawingSheet& sheet,
                                             double inset_m) {
  if (!(inset_m >= 0.0 && inset_m < 0.05)) throw InputError(fmt::format("drawing: inset {} m must be in [0, 0.05)", inset_m));
  const double w = mental.canvas.width, h = mental.canvas.height;
  std::vector<Eigen::Vector2d> s;
  // Pixel centres: u ∈ [0, w−1] → x ∈ [0.5, w−0.5] / w of the sheet's width.
  for (const auto& p : mental.points) s.emplace_back((p.x() + 0.5) / w * sheet.width_m, (h - p.y() - 0.5) / h * sheet.height_m);
  const std::size_t n = s.size();
  if (inset_m > 0.0 && n >= 3) {
    // Each corner moves inset_m along its inward bisector. The pen's round tip then still reaches the corner
    // itself, where a mitre (the corner of the edges moved inward) would round it off by the mitre's excess, a
    // millimetre at a sharp corner; the edges near a corner stay out by inset_m · (1 − sin(angle / 2)), 0.13 mm
    // at an octagon's 135°. Inward is to the left of a counter-clockwise outline.
    double area2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) area2 += s[i].x() * s[(i + 1) % n].y() - s[(i + 1) % n].x() * s[i].y();
    const double side = area2 >= 0.0 ? 1.0 : -1.0;
    const auto inward = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) -> Eigen::Vector2d {
      const Eigen::Vector2d d = b - a;
      const double len = d.norm();
      return len > 1e-12 ? Eigen::Vector2d(Eigen::Vector2d(-d.y(), d.x()) * (side / len)) : Eigen::Vector2d(0.0, 0.0);
    };
    std::vector<Eigen::Vector2d> inset(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector2d n1 = inward(s[(i + n - 1) % n], s[i]), n2 = inward(s[i], s[(i + 1) % n]);
      const Eigen::Vector2d bisector = n1 + n2;
      inset[i] = s[i] + (bisector.norm() > 1e-9 ? Eigen::Vector2d(bisector.normalized()) : n1) * inset_m;
    }
    s = std::move(inset);
  }
  if (!s.empty()) s.push_back(s.front());
  return s;
}

std::vector<std::vector<Eigen::Vector2d>> fill_strokes(const std::vector<Eigen::Vector2d>& outline, double spacing_m) {
  if (!(spacing_m > 0.0 && spacing_m < 0.05)) throw InputError(fmt::format("drawing: fill spacing {} m must be in (0, 0.05)", spacing_m));
  std::vector<std::vector<Eigen::Vector2d>> strokes;
  if (outline.size() < 3) return strokes;
  double lo = outline[0].y(), hi = lo;
  for (const auto& p : outline) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  // Whether the segment a–b crosses a side of the outline (touching one at an end does not count).
  const auto crosses = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const auto side = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r) {
      return (q.x() - p.x()) * (r.y() - p.y()) - (q.y() - p.y()) * (r.x() - p.x());
    };
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const Eigen::Vector2d& c = outline[i];
      const Eigen::Vector2d& d = outline[(i + 1) % outline.size()];
      const double d1 = side(a, b, c), d2 = side(a, b, d), d3 = side(c, d, a), d4 = side(c, d, b);
      if (((d1 > 1e-15 && d2 < -1e-15) || (d1 < -1e-15 && d2 > 1e-15)) && ((d3 > 1e-15 && d4 < -1e-15) || (d3 < -1e-15 && d4 > 1e-15)))
        return true;
    }
    return false;
  };
  std::vector<double> cuts;
  bool forward = true, joined = false;
  for (double y = lo + spacing_m / 2; y < hi; y += spacing_m) {
    cuts.clear();
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const Eigen::Vector2d& a = outline[i];
      const Eigen::Vector2d& b = outline[(i + 1) % outline.size()];
      if ((a.y() <= y) != (b.y() <= y)) cuts.push_back(a.x() + (y - a.y()) / (b.y() - a.y()) * (b.x() - a.x()));
    }
    std::sort(cuts.begin(), cuts.end());
    const bool once = cuts.size() == 2;
    for (std::size_t k = 0; k + 1 < cuts.size(); k += 2) {
      Eigen::Vector2d from(cuts[k], y), to(cuts[k + 1], y);
      if (!forward) std::swap(from, to);
      if (!(once && joined && !crosses(strokes.back().back(), from))) strokes.emplace_back();
      strokes.back().push_back(from);
      strokes.back().push_back(to);
    }
    joined = once;
    forward = !forward;
  }
  return strokes;
}

ArmDrawing draw_mental_model(sim::SimWorld& world, const reconstruction::Reconstruction& mental,
                             const ArmDrawingParams& params) {
  params.validate();
  ArmDrawing q;
  q.mental = mental;
  world.set_ink_color(mental.fill);
  std::vector<std::vector<Eigen::Vector2d>> strokes = {
      stroke_on_sheet(mental, params.sheet, params.compensate_pen ? params.pen_width_m / 2 : 0.0)};
  if (params.fill && strokes[0].size() > 3) {
    const std::vector<Eigen::Vector2d> inside(strokes[0].begin(), strokes[0].end() - 1);  // the stroke closes on its start
    for (auto& s : fill_strokes(inside, params.fill_spacing_m)) strokes.push_back(std::move(s));
  }
  q.drawn = world.draw(strokes, params.sheet, params.draw);
  if (q.drawn.status != sim::ActionStatus::done) {
    world.move_to(world.home());
    throw InputError(fmt::format("drawing: the arm could not draw ({}): {}", sim::to_string(q.drawn.status),
                                 q.drawn.message));
  }
  world.move_to(world.home());
  // The camera's view of the sheet (its corners projected, with a margin).
  const vision::Frame& frame = world.render();
  const Eigen::Isometry3d camera_from_robot = frame.robot_from_camera->inverse();
  cv::Rect2d box;
  for (const double fx : {-0.1, 1.1})
    for (const double fy : {-0.1, 1.1}) {
      const Eigen::Vector2d w = params.sheet.to_world({fx * params.sheet.width_m, fy * params.sheet.height_m});
      const Eigen::Vector2d px =
          frame.intrinsics->project(camera_from_robot * Eigen::Vector3d(w.x(), w.y(), world.scene().table_height));
      box = box.area() == 0 ? cv::Rect2d(px.x(), px.y(), 1e-6, 1e-6) : (box | cv::Rect2d(px.x(), px.y(), 1e-6, 1e-6));
    }
  const cv::Rect crop = cv::Rect(box) & cv::Rect(0, 0, frame.bgr.cols, frame.bgr.rows);
  q.camera = (crop.area() > 0 ? frame.bgr(crop) : frame.bgr).clone();
  const int cw = mental.canvas.width * params.capture_scale, ch = mental.canvas.height * params.capture_scale;
  q.capture = sim::capture_ink(q.drawn.ink, params.sheet, cw, ch, params.pen_width_m, mental.fill);
  // Both measured by the same pipeline at the same resolution: the mental model's outline rendered on the
  // capture's canvas (at the mental image's 2 mm pixels a 3 cm shape's aspect ratio moves 7 % with one pixel).
  reconstruction::Canvas capture_canvas = mental.canvas;
  capture_canvas.width = cw;
  capture_canvas.height = ch;
  // The corners scaled, outlined as the mental image was (a centripetal spline scales with its points).
  pagmo::vector_double scaled;
  for (const auto& p : mental.corners.empty() ? mental.points : mental.corners) {
    scaled.push_back((p.x() + 0.5) * params.capture_scale - 0.5);
    scaled.push_back((p.y() + 0.5) * params.capture_scale - 0.5);
  }
  Eigen::VectorXd m;  // empty: no shape
  if (!scaled.empty()) {
    cv::Mat mental_at_capture;
    reconstruction::render_shape(scaled, capture_canvas, mental.fill, mental_at_capture,
                                 mental.corners.empty() ? reconstruction::Outline::polygon : mental.outline);
    m = reconstruction::measure_shape(mental_at_capture, capture_canvas);
  }
  const Eigen::VectorXd d = reconstruction::measure_shape(q.capture, capture_canvas);
  if (m.size() == 0) throw InputError("drawing: the mental image shows no shape");
  q.mental_shape = shape_of(m);
  if (d.size() == 0) {
    q.drawn_shape.setZero();
    q.relative_error.setConstant(1.0);
  } else {
    q.drawn_shape = shape_of(d);
    q.relative_error = (q.drawn_shape - q.mental_shape).cwiseAbs().cwiseQuotient(q.mental_shape);
  }
  return q;
}

}  // namespace ris::robot
