#include "ris/experiments/spatial3d.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/core/text.h"
#include "ris/experiments/report_files.h"
#include "ris/experiments/spatial.h"
#include "ris/sim/hand_eye.h"
#include "ris/sim/offscreen_camera.h"
#include "ris/vision/image_segmentation.h"
#include "ris/vision/overlay.h"

namespace ris::experiments {

namespace {

// Words by third, low to high, in the person's ("my") view: x runs to the person's left, y away from the
// person's side (+y) toward the robot's, z up.
const char* kHorizontal[3] = {"right", "middle", "left"};  // x low → the person's right
const char* kDepth[3] = {"back", "middle", "front"};       // y low (near the robot) → back for the person
const char* kVertical[3] = {"bottom", "middle", "top"};

int third(double v, double lo, double hi) { return std::clamp(int(std::floor(3.0 * (v - lo) / (hi - lo))), 0, 2); }

bool contains(std::vector<std::string> described, const std::vector<std::string>& query) {
  for (const auto& w : query) {
    const auto it = std::find(described.begin(), described.end(), w);
    if (it == described.end()) return false;
    described.erase(it);  // a multiset: "middle middle" needs two middles
  }
  return true;
}

// The thesis' marker perception: B − G (thesis 4.1.1, method 1) with the depth for the position.
vision::SegmentationParams marker_segmentation() {
  vision::SegmentationParams p;
  p.method = vision::SegmentationMethod::rgb_subtraction;
  p.rgb.plus = vision::Channel::blue;
  p.rgb.minus = vision::Channel::green;
  p.rgb.lo = 50;
  p.min_area_px = 30;
  p.max_objects = 1;
  return p;
}

}  // namespace

Spatial3dParams::Spatial3dParams() : config(spatial_thesis_config()) {}

void Spatial3dParams::validate() const {
  if (samples < 30) throw InputError(fmt::format("spatial3d: samples = {} must be at least 30", samples));
  if (!(train_fraction > 0.0 && train_fraction <= 1.0))
    throw InputError(fmt::format("spatial3d: train_fraction = {} must be in (0, 1]", train_fraction));
  if (!(box_lo.allFinite() && box_hi.allFinite() && (box_hi - box_lo).minCoeff() > 0.06))
    throw InputError("spatial3d: the box must be finite with every side longer than 6 cm");
  if (!(marker_radius_m > 0.005 && marker_radius_m < 0.05))
    throw InputError(fmt::format("spatial3d: marker_radius_m = {} must be in (0.005, 0.05)", marker_radius_m));
  if (predictors.empty()) throw InputError("spatial3d: no predictor to run");
  (void)sim::parse_world_kind(world);
  for (const auto& p : predictors) inference::make_predictor(p, config);
  config.validate();
}

std::vector<std::string> describe_cell(const Eigen::Vector3i& c, const std::string& possessive) {
  if (possessive != "my" && possessive != "your")
    throw InputError("spatial3d: the possessive must be 'my' or 'your', got '" + possessive + "'");
  // The robot faces the person: its left/right and front/back are the person's mirrored.
  const bool yours = possessive == "your";
  return {possessive, kVertical[c.z()], kHorizontal[yours ? 2 - c.x() : c.x()], kDepth[yours ? 2 - c.y() : c.y()]};
}

std::vector<bool> named_region(const std::vector<std::string>& words) {
  std::vector<bool> region(27, false);
  for (int z = 0; z < 3; ++z)
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x)
        for (const char* who : {"my", "your"})
          if (contains(describe_cell({x, y, z}, who), words)) region[std::size_t(x + 3 * y + 9 * z)] = true;
  return region;
}

std::vector<std::vector<std::string>> spatial3d_queries() {
  std::vector<std::vector<std::string>> out;
  std::set<std::multiset<std::string>> seen;
  const std::vector<std::string> vertical = {"top", "middle", "bottom"}, horizontal = {"left", "middle", "right"},
                                 depth = {"front", "middle", "back"};
  auto add = [&](std::vector<std::string> q) {
    if (seen.insert(std::multiset<std::string>(q.begin(), q.end())).second) out.push_back(std::move(q));
  };
  for (const char* who : {"my", "your"}) {
    for (const auto& d : depth)
      for (const auto& h : horizontal) add({who, d, h});  // "your front right"
    for (const auto& v : vertical)
      for (const auto& h : horizontal) add({who, v, h});
    for (const auto& v : vertical)
      for (const auto& d : depth) add({who, v, d});
    for (const auto& v : vertical)
      for (const auto& d : depth)
        for (const auto& h : horizontal) add({who, v, d, h});
  }
  return out;
}

features::FeatureSchema spatial3d_schema(const Spatial3dParams& p) {
  const Eigen::Vector3d lo = p.box_lo.array() - 0.05, hi = p.box_hi.array() + 0.05;
  return features::FeatureSchema({{"x", "m", lo.x(), hi.x(), false}, {"y", "m", lo.y(), hi.y(), false},
                                   {"z", "m", lo.z(), hi.z(), false}});
}

int Spatial3dRun::right() const {
  return int(std::count_if(queries.begin(), queries.end(), [](const Spatial3dQuery& q) { return q.right; }));
}

Spatial3dResult run_spatial3d(const Spatial3dParams& params, const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  Spatial3dResult r;
  r.params = params;
  sim::TabletopScene scene;
  scene.markers.push_back({"marker", "blue", 0.0, 0.0, params.box_hi.z() + 0.3, params.marker_radius_m});
  scene.world = sim::parse_world_kind(params.world);
  scene.imperfections.seed = derive_seed(params.seed, "world");
  sim::SimWorld world(scene);
  if (scene.world != sim::WorldKind::ideal && progress) progress("calibrating the camera (hand-eye)");
  r.calibration_error_m = sim::calibrate_before_looking(world);
  vision::ImageSegmenter segmenter(marker_segmentation());
  std::mt19937_64 rng(params.seed), coin(derive_seed(params.seed, "coin"));
  auto unit = [](std::mt19937_64& g) { return double(g() >> 11) * 0x1.0p-53; };
  const Eigen::Vector3d margin = Eigen::Vector3d::Constant(params.marker_radius_m);
  const Eigen::Vector3d lo = params.box_lo + margin, hi = params.box_hi - margin;
  const std::size_t train = std::size_t(std::lround(params.train_fraction * params.samples));
  double sq = 0.0;
  for (int i = 0; i < params.samples; ++i) {
    Spatial3dSample s;
    for (int k = 0; k < 3; ++k) s.truth[k] = lo[k] + (hi[k] - lo[k]) * unit(rng);
    world.set_marker("marker", s.truth);
    const vision::ImageSegmentation seen = segmenter.segment(world.render());
    if (seen.objects.empty() || !seen.objects[0].robot)
      throw InputError(fmt::format("spatial3d: the camera does not see the marker at ({:.3f}, {:.3f}, {:.3f}) m; shrink the box",
                                   s.truth.x(), s.truth.y(), s.truth.z()));
    s.perceived = *seen.objects[0].robot;
    sq += (s.perceived - s.truth).squaredNorm();
    for (int k = 0; k < 3; ++k) s.cell[k] = third(s.truth[k], params.box_lo[k], params.box_hi[k]);
    s.words = describe_cell(s.cell, (coin() >> 63) ? "your" : "my");
    (std::size_t(i) < train ? r.train : r.test).push_back(std::move(s));
    if (progress && (i + 1) % 100 == 0) progress(fmt::format("shown {}/{} marker positions", i + 1, params.samples));
  }
  r.perception_rms_m = std::sqrt(sq / params.samples);
  r.cloud = grounding::SemanticPointCloud(spatial3d_schema(params));
  for (const auto& s : r.train) r.cloud.push(s.words, s.perceived, {"spatial3d", "", ""});
  const auto queries = spatial3d_queries();
  for (const auto& name : params.predictors) {
    const auto predictor = inference::make_predictor(name, params.config);
    Spatial3dRun run;
    run.predictor = predictor->name();
    for (const auto& words : queries) {
      Spatial3dQuery q;
      q.words = words;
      const inference::Prediction p = predictor->predict(r.cloud, words);
      q.predicted = Eigen::Vector3d(p.point[0], p.point[1], p.point[2]);
      q.low_confidence = p.low_confidence;
      if (q.predicted.allFinite()) {
        q.pointed = world.point(q.predicted, params.point);
        if (q.pointed.status == sim::ActionStatus::done) {
          const Eigen::Vector3d& at = q.pointed.pointed;
          const bool inside = (at.array() >= params.box_lo.array()).all() && (at.array() <= params.box_hi.array()).all();
          const int cx = third(at.x(), params.box_lo.x(), params.box_hi.x()),
                    cy = third(at.y(), params.box_lo.y(), params.box_hi.y()),
                    cz = third(at.z(), params.box_lo.z(), params.box_hi.z());
          q.right = inside && named_region(words)[std::size_t(cx + 3 * cy + 9 * cz)];
        }
      }
      run.queries.push_back(std::move(q));
    }
    double test_sq = 0.0;
    for (const auto& t : r.test) {
      const inference::Prediction p = predictor->predict(r.cloud, t.words);
      test_sq += (Eigen::Vector3d(p.point[0], p.point[1], p.point[2]) - t.perceived).squaredNorm();
    }
    run.test_rms_m = r.test.empty() ? 0.0 : std::sqrt(test_sq / double(r.test.size()));
    world.move_to(world.home());
    if (progress) progress(fmt::format("{}: {}/{} queries pointed into their region", run.predictor, run.right(), run.queries.size()));
    r.runs.push_back(std::move(run));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json Spatial3dResult::to_json() const {
  nlohmann::json runs_j = nlohmann::json::array();
  for (const auto& run : runs) {
    nlohmann::json qs = nlohmann::json::array();
    for (const auto& q : run.queries)
      qs.push_back({{"words", q.words},
                    {"predicted", {q.predicted.x(), q.predicted.y(), q.predicted.z()}},
                    {"status", sim::to_string(q.pointed.status)},
                    {"pointed", {q.pointed.pointed.x(), q.pointed.pointed.y(), q.pointed.pointed.z()}},
                    {"miss_m", q.pointed.miss_m},
                    {"right", q.right},
                    {"low_confidence", q.low_confidence}});
    runs_j.push_back({{"predictor", run.predictor}, {"right", run.right()}, {"of", run.queries.size()},
                      {"test_rms_m", run.test_rms_m}, {"queries", qs}});
  }
  return {{"seed", params.seed}, {"world", params.world}, {"samples", params.samples}, {"taught", train.size()},
          {"perception_rms_m", perception_rms_m}, {"calibration_error_m", calibration_error_m}, {"runs", runs_j}, {"seconds", seconds}};
}

Spatial3dSweep run_spatial3d_sweep(Spatial3dParams params, const std::vector<std::uint64_t>& seeds,
                                   const std::function<void(std::size_t, std::size_t)>& progress, Spatial3dResult* first) {
  if (seeds.empty()) throw InputError("spatial3d: no seeds");
  const auto start = std::chrono::steady_clock::now();
  Spatial3dSweep s;
  s.seeds = seeds;
  s.predictors = params.predictors;
  s.right.assign(params.predictors.size(), {});
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    params.seed = seeds[i];
    Spatial3dResult r = run_spatial3d(params);
    for (std::size_t p = 0; p < r.runs.size(); ++p) s.right[p].push_back(r.runs[p].right());
    s.of = int(r.runs.front().queries.size());
    if (i == 0 && first) *first = std::move(r);
    if (progress) progress(i + 1, seeds.size());
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

nlohmann::json Spatial3dSweep::to_json() const {
  nlohmann::json per = nlohmann::json::object();
  for (std::size_t p = 0; p < predictors.size(); ++p) {
    int total = 0;
    for (int v : right[p]) total += v;
    per[predictors[p]] = {{"right", right[p]}, {"total", total}, {"percent", 100.0 * total / (of * double(seeds.size()))}};
  }
  return {{"seeds", seeds}, {"of_per_seed", of}, {"predictors", per}, {"seconds", seconds}};
}

std::string Spatial3dSweep::to_markdown() const {
  std::string md = "| predictor |";
  for (auto s : seeds) md += fmt::format(" seed {} |", s);
  md += " total |\n|---|";
  for (std::size_t i = 0; i <= seeds.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t p = 0; p < predictors.size(); ++p) {
    md += "| " + predictors[p] + " |";
    int total = 0;
    for (int v : right[p]) md += fmt::format(" {}/{} |", v, of), total += v;
    md += fmt::format(" {}/{} ({:.1f} %) |\n", total, of * int(seeds.size()), 100.0 * total / (of * double(seeds.size())));
  }
  return md;
}

std::vector<std::filesystem::path> write_spatial3d_report(const Spatial3dResult& r, const Spatial3dSweep* sweep,
                                                          const std::filesystem::path& dir) {
  ReportFolder folder(dir);
  const Spatial3dParams& p = r.params;
  std::string md = fmt::format(
      "# Spatial language in 3D (thesis 7.3.2), the {} simulated world, seed {}\n\n"
      "{}{} marker positions shown ({} taught), perceived by B − G and depth: RMS error {:.1f} mm against the "
      "marker's centre. Box x {:.2f}..{:.2f}, y {:.2f}..{:.2f}, z {:.2f}..{:.2f} m, thirds per axis. Each query is "
      "predicted, the arm points there, and the query is right when the pointed position lies in the region its "
      "words name.\n\n",
      p.world, p.seed,
      p.world == "ideal" ? std::string() : fmt::format("The camera calibrated hand-eye first (position error after it "
                                                       "{:.2f} mm). ", 1000 * r.calibration_error_m),
      p.samples, r.train.size(), 1000 * r.perception_rms_m, p.box_lo.x(), p.box_hi.x(), p.box_lo.y(),
      p.box_hi.y(), p.box_lo.z(), p.box_hi.z());
  if (sweep) md += fmt::format("## Over {} seeds\n\n{}\n", sweep->seeds.size(), sweep->to_markdown());
  md += fmt::format("## This seed\n\n| predictor | right | RMS to the {} test samples' own descriptions |\n|---|---|---|\n",
                    r.test.size());
  for (const auto& run : r.runs)
    md += fmt::format("| {} | {}/{} | {:.1f} mm |\n", run.predictor, run.right(), run.queries.size(), 1000 * run.test_rms_m);
  // Figures: per predictor, top view (x right, y up) and front view (x right, z up) of the box's cells with every
  // pointed position.
  const int cell = 90, pad = 30, side = 3 * cell;
  for (const auto& run : r.runs) {
    cv::Mat fig(side + 2 * pad, 2 * (side + pad) + pad, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int view = 0; view < 2; ++view) {
      const int ox = pad + view * (side + pad), oy = pad;
      const int vk = view == 0 ? 1 : 2;  // the vertical axis of the view: y (top view) or z (front view)
      for (int k = 0; k <= 3; ++k) {
        cv::line(fig, {ox + k * cell, oy}, {ox + k * cell, oy + side}, cv::Scalar(180, 180, 180), 1);
        cv::line(fig, {ox, oy + k * cell}, {ox + side, oy + k * cell}, cv::Scalar(180, 180, 180), 1);
      }
      cv::putText(fig, view == 0 ? "top view: x right, y up (robot below)" : "front view: x right, z up", {ox, oy - 10},
                  cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      for (const auto& q : run.queries) {
        if (q.pointed.status != sim::ActionStatus::done) continue;
        const Eigen::Vector3d& at = q.pointed.pointed;
        const double u = (at.x() - p.box_lo.x()) / (p.box_hi.x() - p.box_lo.x());
        const double v = (at[vk] - p.box_lo[vk]) / (p.box_hi[vk] - p.box_lo[vk]);
        const cv::Point c(ox + int(std::lround(u * side)), oy + side - int(std::lround(v * side)));
        cv::circle(fig, c, 3, q.right ? cv::Scalar(0, 150, 0) : cv::Scalar(0, 0, 220), cv::FILLED, cv::LINE_AA);
      }
    }
    cv::putText(fig, fmt::format("{} predictor: {}/{} pointed into the named region (green right, red wrong)",
                                 run.predictor, run.right(), run.queries.size()),
                {pad, side + 2 * pad - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    folder.image(fmt::format("spatial3d_{}.png", run.predictor), fig);
    md += fmt::format("\n![{0}](spatial3d_{0}.png)\n", run.predictor);
  }
  // Figure 7.10: the arm answering "your front right" (ris' predictor, else the last), seen from the side, with
  // the marker put where the arm points.
  const Spatial3dRun& shown = r.runs.back();
  const auto it = std::find_if(shown.queries.begin(), shown.queries.end(), [](const Spatial3dQuery& q) {
    return q.words == std::vector<std::string>{"your", "front", "right"};
  });
  if (it != shown.queries.end()) {
    sim::TabletopScene scene;
    scene.markers.push_back({"marker", "blue", it->predicted.x(), it->predicted.y(), it->predicted.z(), p.marker_radius_m});
    sim::SimWorld world(scene);
    world.point(it->predicted, p.point);
    sim::OffscreenCamera side_camera(world.model(), "side", 640, 480);
    vision::Frame frame;
    side_camera.render(world.model(), world.data(), frame);
    cv::putText(frame.bgr, fmt::format("\"your front right\" ({} predictor)", shown.predictor), {10, 24},
                cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    folder.image("pointing.png", frame.bgr);
    md += "\n![the arm pointing at \"your front right\"](pointing.png)\n";
  }
  md += "\n## Queries\n\n| predictor | query | predicted (m) | pointed (m) | right |\n|---|---|---|---|---|\n";
  for (const auto& run : r.runs)
    for (const auto& q : run.queries)
      md += fmt::format("| {} | {} | {:.3f}, {:.3f}, {:.3f} | {} | {} |\n", run.predictor, join_words(q.words), q.predicted.x(),
                        q.predicted.y(), q.predicted.z(),
                        q.pointed.status == sim::ActionStatus::done
                            ? fmt::format("{:.3f}, {:.3f}, {:.3f}", q.pointed.pointed.x(), q.pointed.pointed.y(), q.pointed.pointed.z())
                            : sim::to_string(q.pointed.status),
                        q.right ? "yes" : "no");
  folder.text("report.md", md);
  return folder.files();
}

}  // namespace ris::experiments
