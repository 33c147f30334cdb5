#include "ris/robot/arm_drawing.h"
#include "ris/features/names.h"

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
}

const std::vector<std::string>& drawn_shape_features() {
  static const std::vector<std::string> n = {fn::aspect_ratio, fn::rectangularity, fn::solidity};
  return n;
}

std::vector<Eigen::Vector2d> stroke_on_sheet(const reconstruction::Reconstruction& mental, const sim::DrawingSheet& sheet) {
  const double w = mental.canvas.width, h = mental.canvas.height;
  std::vector<Eigen::Vector2d> s;
  // Pixel centres: u ∈ [0, w−1] → x ∈ [0.5, w−0.5] / w of the sheet's width.
  for (const auto& p : mental.points) s.emplace_back((p.x() + 0.5) / w * sheet.width_m, (h - p.y() - 0.5) / h * sheet.height_m);
  if (!s.empty()) s.push_back(s.front());
  return s;
}

ArmDrawing draw_mental_model(sim::SimWorld& world, const reconstruction::Reconstruction& mental,
                             const ArmDrawingParams& params) {
  ArmDrawing q;
  q.mental = mental;
  world.set_ink_color(mental.fill);
  q.drawn = world.draw({stroke_on_sheet(mental, params.sheet)}, params.sheet, params.draw);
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
  // Both measured by the same pipeline: the mental image on its canvas, the capture on its larger one.
  const Eigen::VectorXd m = reconstruction::measure_shape(mental.image, mental.canvas);
  reconstruction::Canvas capture_canvas = mental.canvas;
  capture_canvas.width = cw;
  capture_canvas.height = ch;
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
