#include "ris/experiments/robot_drawing.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <opencv2/imgproc.hpp>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/core/text.h"
#include "ris/experiments/report_files.h"
#include "ris/sim/hand_eye.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"

namespace ris::experiments {

void RobotDrawingParams::validate() const {
  drawing.validate();
  inference::make_predictor(predictor, drawing.config);  // names an unknown predictor
  arm.validate();
  if (!(tolerance > 0.0)) throw InputError(fmt::format("robot drawing: tolerance = {} must be positive", tolerance));
  (void)sim::parse_world_kind(world);
}

int RobotDrawingResult::within() const {
  int n = 0;
  for (const auto& q : queries) n += q.within;
  return n;
}

RobotDrawingResult run_robot_drawing(const RobotDrawingParams& params,
                                     const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  RobotDrawingResult r;
  r.params = params;
  const grounding::SemanticPointCloud cloud = drawing_cloud(make_drawing_dataset(params.drawing), params.drawing.image_size);
  const auto predictor = inference::make_predictor(params.predictor, params.drawing.config);
  // Every query draws on an empty table of the same world: the same camera and encoders, calibrated once.
  sim::TabletopScene table;
  table.world = sim::parse_world_kind(params.world);
  table.imperfections.seed = derive_seed(params.drawing.seed, "world");
  if (table.world != sim::WorldKind::ideal && progress) progress("calibrating the camera (hand-eye)");
  const std::optional<sim::HandEyeResult> calibration = sim::calibrate_if_realistic(table);
  if (calibration) r.calibration_error_m = calibration->translation_error_m;
  for (const auto& words : drawing_thesis_queries()) {
    const DrawingQuery imagined = imagine_query(cloud, words, *predictor, params.drawing.image_size,
                                                params.drawing.image_size, params.drawing.reconstruction);
    sim::SimWorld world(table);
    if (calibration) world.set_calibration(calibration->calibration);
    RobotDrawingQuery q;
    static_cast<robot::ArmDrawing&>(q) = robot::draw_mental_model(world, imagined.result, params.arm);
    q.within = (q.relative_error.array() <= params.tolerance).all();
    q.words = words;
    if (progress)
      progress(fmt::format("'{}': drawn in {:.1f} s simulated; aspect {:.3f}/{:.3f}, rectangularity {:.3f}/{:.3f}, "
                           "solidity {:.3f}/{:.3f} (drawn/mental)",
                           join_words(words), q.drawn.duration_s, q.drawn_shape[0], q.mental_shape[0], q.drawn_shape[1],
                           q.mental_shape[1], q.drawn_shape[2], q.mental_shape[2]));
    r.queries.push_back(std::move(q));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json RobotDrawingResult::to_json() const {
  nlohmann::json qs = nlohmann::json::array();
  for (const auto& q : queries) {
    nlohmann::json f = nlohmann::json::object();
    for (std::size_t i = 0; i < 3; ++i)
      f[drawn_shape_features()[i]] = {{"mental", q.mental_shape[Eigen::Index(i)]},
                                      {"drawn", q.drawn_shape[Eigen::Index(i)]},
                                      {"relative_error", q.relative_error[Eigen::Index(i)]}};
    qs.push_back({{"words", q.words}, {"features", f}, {"within", q.within}, {"simulated_s", q.drawn.duration_s},
                  {"ink_polylines", q.drawn.ink.size()}});
  }
  return {{"predictor", params.predictor}, {"seed", params.drawing.seed}, {"world", params.world},
          {"calibration_error_m", calibration_error_m}, {"tolerance", params.tolerance},
          {"queries", qs}, {"within", within()}, {"of", queries.size()}, {"seconds", seconds}};
}

std::vector<std::filesystem::path> write_robot_drawing_report(const RobotDrawingResult& r, const std::filesystem::path& dir) {
  ReportFolder folder(dir);
  std::string md = fmt::format(
      "# The robot draws its mental models (thesis 7.2 in the {} simulated world), {} predictor, seed {}\n\n"
      "Each query is imagined, then drawn on a {:.0f} × {:.0f} cm sheet of the table with the fingertip as a pen. The "
      "pen's trace is scanned and measured like the mental image. Relative differences, tolerance {:.0f} %.\n\n"
      "| query | aspect ratio (mental / drawn) | rectangularity | solidity | worst difference | within |\n"
      "|---|---|---|---|---|---|\n",
      r.params.world, r.params.predictor, r.params.drawing.seed, 100 * r.params.arm.sheet.width_m, 100 * r.params.arm.sheet.height_m,
      100 * r.params.tolerance);
  for (const auto& q : r.queries)
    md += fmt::format("| {} | {:.3f} / {:.3f} | {:.3f} / {:.3f} | {:.3f} / {:.3f} | {:.1f} % | {} |\n", join_words(q.words),
                      q.mental_shape[0], q.drawn_shape[0], q.mental_shape[1], q.drawn_shape[1], q.mental_shape[2],
                      q.drawn_shape[2], 100 * q.relative_error.maxCoeff(), q.within ? "yes" : "no");
  md += fmt::format("\n{} of {} drawings within {:.0f} %; {:.1f} s wall time.\n\n![mental, drawn, camera](robot_drawing.png)\n",
                    r.within(), r.queries.size(), 100 * r.params.tolerance, r.seconds);
  // The figure: one row per query, mental model | scan of the drawing | camera view (cropped to the sheet).
  const int cell = 240, caption = 22;
  cv::Mat fig(int(r.queries.size()) * (cell + caption), 3 * cell, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t i = 0; i < r.queries.size(); ++i) {
    const auto& q = r.queries[i];
    const int y = int(i) * (cell + caption);
    cv::Mat panel;
    cv::resize(q.mental.image, panel, {cell, cell}, 0, 0, cv::INTER_NEAREST);
    panel.copyTo(fig(cv::Rect(0, y, cell, cell)));
    cv::resize(q.capture, panel, {cell, cell}, 0, 0, cv::INTER_AREA);
    panel.copyTo(fig(cv::Rect(cell, y, cell, cell)));
    cv::resize(q.camera, panel, {cell, cell}, 0, 0, cv::INTER_AREA);
    panel.copyTo(fig(cv::Rect(2 * cell, y, cell, cell)));
    const std::string text = fmt::format("{}: mental | drawn (scan) | camera   worst diff {:.1f} %", join_words(q.words),
                                         100 * q.relative_error.maxCoeff());
    cv::putText(fig, text, {4, y + cell + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                q.within ? cv::Scalar(0, 110, 0) : cv::Scalar(0, 0, 200), 1, cv::LINE_AA);
    const std::string stem = fmt::format("{}", fmt::join(q.words, "_"));
    for (const auto& [suffix, image] : {std::pair{"mental", &q.mental.image}, std::pair{"capture", &q.capture},
                                        std::pair{"camera", &q.camera}})
      folder.image(fmt::format("{}_{}.png", stem, suffix), *image);
  }
  folder.image("robot_drawing.png", fig);
  folder.text("report.md", md);
  return folder.files();
}

}  // namespace ris::experiments
