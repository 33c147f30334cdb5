#include "ris/experiments/drawing.h"
#include "ris/features/names.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "ris/core/error.h"
#include "ris/core/text.h"
#include "ris/experiments/report_files.h"
#include "ris/grounding/store.h"
#include "ris/reconstruction/imagine.h"
#include "ris/vision/color.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"

namespace ris::experiments {

namespace fn = features::name;

namespace rc = reconstruction;

const std::vector<std::string>& drawing_feature_names() {
  static const std::vector<std::string> names = {fn::centroid_y, fn::centroid_x, fn::h_mean,   fn::v_mean,
                                                 fn::aspect_ratio, fn::area,    fn::rectangularity, fn::max_axis,
                                                 fn::min_axis,   fn::solidity,  fn::arc,      fn::radius};
  return names;
}

const std::vector<std::vector<std::string>>& drawing_slots() {
  static const std::vector<std::vector<std::string>> slots = {
      {"top", "middle", "bottom"}, {"left", "center", "right"}, {"dark", "medium", "bright"},
      {"red", "green", "blue"},    {"small", "mid", "large"},   {"fat", "slim", "thin"},
      {"box", "triangle", "ellipse"}};
  return slots;
}

const std::vector<std::vector<std::string>>& drawing_thesis_queries() {
  static const std::vector<std::vector<std::string>> q = {
      {"bottom", "right"}, {"bottom", "left"}, {"top", "right"}, {"top", "blue"}};
  return q;
}

void DrawingParams::validate() const {
  if (samples < 10) throw InputError(fmt::format("drawing: samples = {} must be at least 10", samples));
  if (image_size < 48) throw InputError(fmt::format("drawing: image_size = {} must be at least 48 px", image_size));
  if (!(noise >= 0.0 && noise < 0.2)) throw InputError(fmt::format("drawing: noise = {} must be in [0, 0.2)", noise));
  if (predictors.empty()) throw InputError("drawing: no predictor given");
  for (const auto& p : predictors) inference::make_predictor(p, config);  // names a bad one
  if (comparison_seeds < 0) throw InputError(fmt::format("drawing: comparison_seeds = {} must be >= 0", comparison_seeds));
  reconstruction.validate();
}

namespace {

// The generating values of each slot's three words.
constexpr double kPosition[3] = {0.2, 0.5, 0.8};    // of the image side (top/left first)
constexpr double kValue[3] = {90.0, 170.0, 250.0};  // V [0, 255]
constexpr double kHue[3] = {0.0, 120.0, 240.0};     // [deg]
constexpr double kSize[3] = {0.14, 0.22, 0.30};     // major axis, of the image side
constexpr double kAspect[3] = {1.0, 0.65, 0.35};    // minor / major
constexpr double kSaturation = 230.0;

// Corners of a figure centred at (cx, cy) with major axis `a` along a direction `rot` [rad], minor `b`.
pagmo::vector_double figure(int shape, double cx, double cy, double a, double b, double rot) {
  std::vector<std::pair<double, double>> local;
  if (shape == 0) {
    local = {{-a / 2, -b / 2}, {a / 2, -b / 2}, {a / 2, b / 2}, {-a / 2, b / 2}};
  } else if (shape == 1) {
    local = {{-a / 2, b / 2}, {a / 2, b / 2}, {0.0, -b / 2}};
  } else {
    for (int k = 0; k < 36; ++k) {
      const double t = 2.0 * std::numbers::pi * k / 36.0;
      local.emplace_back(a / 2 * std::cos(t), b / 2 * std::sin(t));
    }
  }
  pagmo::vector_double x;
  for (const auto& [u, v] : local) {
    x.push_back(cx + u * std::cos(rot) - v * std::sin(rot));
    x.push_back(cy + u * std::sin(rot) + v * std::cos(rot));
  }
  return x;
}

// Whether a word of `words` names `feature` (its slot is the one that varies it when generating).
bool names_feature(const std::vector<std::string>& words, const std::string& feature) {
  static const std::vector<std::pair<std::size_t, std::vector<std::string>>> slot_features = {
      {0, {fn::centroid_y}}, {1, {fn::centroid_x}}, {2, {fn::v_mean}}, {3, {fn::h_mean}},
      {4, {fn::area, fn::max_axis, fn::min_axis, fn::arc, fn::radius}}, {5, {fn::aspect_ratio, fn::min_axis, fn::area, fn::arc, fn::radius}},
      {6, {fn::rectangularity, fn::solidity, fn::area, fn::arc, fn::radius}}};
  for (const auto& [slot, features] : slot_features) {
    if (std::find(features.begin(), features.end(), feature) == features.end()) continue;
    for (const auto& w : words)
      if (std::find(drawing_slots()[slot].begin(), drawing_slots()[slot].end(), w) != drawing_slots()[slot].end()) return true;
  }
  return false;
}

bool named(const std::vector<std::string>& words, std::size_t slot, const std::string& w) {
  return std::find(words.begin(), words.end(), w) != words.end() &&
         std::find(drawing_slots()[slot].begin(), drawing_slots()[slot].end(), w) != drawing_slots()[slot].end();
}

}  // namespace

std::vector<DrawingSample> make_drawing_dataset(const DrawingParams& params) {
  params.validate();
  std::mt19937_64 rng(params.seed);
  std::uniform_int_distribution<int> pick(0, 2);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double s = params.image_size, n = params.noise;
  const rc::Canvas canvas{params.image_size, params.image_size};
  const features::FeatureSchema full = vision::image_feature_schema(params.image_size, params.image_size);
  std::vector<DrawingSample> out;
  for (int i = 0; i < params.samples; ++i) {
    int w[7];
    for (int& k : w) k = pick(rng);
    DrawingSample d;
    for (std::size_t slot = 0; slot < 7; ++slot) d.words.push_back(drawing_slots()[slot][static_cast<std::size_t>(w[slot])]);
    // Every generating parameter gets Gaussian noise of `noise` times its range.
    const double cy = (kPosition[w[0]] + n * gauss(rng)) * s;
    const double cx = (kPosition[w[1]] + n * gauss(rng)) * s;
    const double value = std::clamp(kValue[w[2]] + n * 255.0 * gauss(rng), 1.0, 255.0);
    const double hue = kHue[w[3]] + n * 360.0 * gauss(rng);
    const double major = (kSize[w[4]] + n * gauss(rng)) * s;
    const double minor = major * std::clamp(kAspect[w[5]] + n * gauss(rng), 0.05, 1.0);
    const double rot = n * std::numbers::pi * gauss(rng);
    const auto rgb = vision::hsv_to_rgb(hue, kSaturation, value);
    rc::render_shape(figure(w[6], cx, cy, major, minor, rot), canvas, cv::Scalar(rgb[2], rgb[1], rgb[0]), d.image);
    const Eigen::VectorXd all = rc::measure_shape(d.image, canvas);
    if (all.size() == 0) throw std::logic_error("drawing: a generated figure measured as empty");
    d.features = full.select(all, drawing_feature_names());
    out.push_back(std::move(d));
  }
  return out;
}

grounding::SemanticPointCloud drawing_cloud(const std::vector<DrawingSample>& samples, int image_size) {
  grounding::SemanticPointCloud cloud(
      vision::image_feature_schema(image_size, image_size).select(drawing_feature_names()));
  for (const auto& d : samples) cloud.push(d.words, d.features, {"experiment drawing", "", ""});
  return cloud;
}

DrawingQuery imagine_query(const grounding::SemanticPointCloud& cloud, const std::vector<std::string>& words,
                           inference::Predictor& predictor, int width, int height,
                           const rc::ReconstructionParams& params,
                           const std::function<void(const evolution::GenerationLog&)>& progress) {
  rc::Imagination imagined = rc::imagine(cloud, words, predictor, rc::CanvasPolicy::given(width, height), params, progress);
  const inference::Prediction& p = imagined.prediction;
  DrawingQuery q;
  q.words = words;
  q.predictor = p.algorithm;
  q.result = std::move(imagined.result);
  // In the named region: position words against the thirds of the canvas.
  const auto at = [&](const std::string& name) -> std::optional<double> {
    for (std::size_t i = 0; i < q.result.names.size(); ++i)
      if (q.result.names[i] == name && q.result.achieved.size()) return q.result.achieved[static_cast<Eigen::Index>(i)];
    return std::nullopt;
  };
  for (std::size_t slot : {std::size_t{0}, std::size_t{1}}) {
    const auto value = at(slot == 0 ? fn::centroid_y : fn::centroid_x);
    const double extent = slot == 0 ? height : width;
    for (std::size_t k = 0; k < 3; ++k) {
      if (!named(words, slot, drawing_slots()[slot][k])) continue;
      q.positional = true;
      q.in_region = q.in_region && value && *value >= extent * k / 3.0 && *value <= extent * (k + 1) / 3.0;
    }
  }
  // Bounded (the thesis' note under Figure 7.2): every predicted feature the words leave unnamed lies within
  // the training data's range (± 10 % of it); a hue is always a colour.
  for (std::size_t i = 0; i < q.result.names.size(); ++i) {
    if (names_feature(words, q.result.names[i])) continue;
    const auto& def = cloud.schema()[i];
    const double predicted = p.point[static_cast<Eigen::Index>(i)];
    if (def.periodic) continue;  // every hue on the circle is a colour; intermediate ones are the thesis' point
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& push : cloud.pushes()) {
      lo = std::min(lo, push.features[static_cast<Eigen::Index>(i)]);
      hi = std::max(hi, push.features[static_cast<Eigen::Index>(i)]);
    }
    const double margin = 0.1 * (hi - lo);
    q.bounded = q.bounded && predicted >= lo - margin && predicted <= hi + margin;
  }
  q.low_confidence = p.low_confidence;
  return q;
}

DrawingResult run_drawing(const DrawingParams& params, const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  DrawingResult r;
  r.params = params;
  r.cloud = drawing_cloud(make_drawing_dataset(params), params.image_size);
  const grounding::SemanticPointCloud& cloud = r.cloud;
  const int size = params.image_size;
  for (const auto& name : params.predictors) {
    const auto predictor = inference::make_predictor(name, params.config);
    for (const auto& words : drawing_thesis_queries()) {
      r.thesis_queries.push_back(imagine_query(cloud, words, *predictor, size, size, params.reconstruction));
      if (progress) progress(fmt::format("{} '{}': mean error {:.3f}", name, join_words(words), r.thesis_queries.back().result.mean_error));
    }
    if (!params.grid) continue;
    const auto& slots = drawing_slots();
    std::size_t done = 0;
    for (std::size_t a = 0; a < slots.size(); ++a)
      for (std::size_t b = a + 1; b < slots.size(); ++b)
        for (const auto& wa : slots[a])
          for (const auto& wb : slots[b]) {
            r.grid.push_back(imagine_query(cloud, {wa, wb}, *predictor, size, size, params.reconstruction));
            if (progress && ++done % 21 == 0) progress(fmt::format("{} grid: {}/189 queries", name, done));
          }
  }
  // Thesis GA against CMA-ES on the same queries, targets and seeds (the last predictor's targets).
  if (params.comparison_seeds > 0) {
    const auto predictor = inference::make_predictor(params.predictors.back(), params.config);
    for (const auto& words : drawing_thesis_queries()) {
      const rc::CanvasPolicy canvas = rc::CanvasPolicy::given(size, size);
      const rc::ShapeTarget target = rc::imagination_target(cloud.schema(), predictor->predict(cloud, words).point,
                                                            canvas.canvas, canvas);
      for (int k = 1; k <= params.comparison_seeds; ++k) {
        // Single level, so that the fitness the optimizers see is the final drawing's error on the canvas.
        rc::ReconstructionParams ga = params.reconstruction, cm = params.reconstruction;
        ga.seed = cm.seed = static_cast<std::uint64_t>(k);
        ga.two_level = cm.two_level = false;
        ga.optimizer = evolution::Optimizer::thesis_ga;
        cm.optimizer = evolution::Optimizer::cmaes;
        const rc::Reconstruction a = rc::reconstruct(target, canvas.canvas, ga);
        const rc::Reconstruction b = rc::reconstruct(target, canvas.canvas, cm);
        OptimizerComparison c;
        c.words = words;
        c.seed = static_cast<std::uint64_t>(k);
        c.ga_final = a.fitness;
        c.cmaes_final = b.fitness;
        c.threshold = std::max(c.ga_final, c.cmaes_final);
        std::tie(c.ga_evaluations, c.ga_seconds) = evolution::first_reaching(a.log, c.threshold);
        std::tie(c.cmaes_evaluations, c.cmaes_seconds) = evolution::first_reaching(b.log, c.threshold);
        r.comparison.push_back(c);
        if (progress) progress(fmt::format("GA vs CMA-ES '{}' seed {}: {} vs {} evaluations", join_words(words), k,
                                           c.ga_evaluations, c.cmaes_evaluations));
      }
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// ---- report --------------------------------------------------------------------------------------------------

namespace {

// Tiles of mental images with their query as caption, `columns` per row.
// Each image is shown `scale` times larger (nearest neighbour, so pixels stay visible).
cv::Mat tile(const std::vector<const DrawingQuery*>& queries, int columns, int image_size, int scale,
             const std::string& title) {
  const int size = image_size * scale;
  const int caption = 16, rows = (int(queries.size()) + columns - 1) / columns, header = 24;
  cv::Mat fig(header + rows * (size + caption), columns * size, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(fig, title, {6, 17}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::Mat big;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const int r = int(i) / columns, c = int(i) % columns;
    const cv::Rect cell(c * size, header + r * (size + caption), size, size);
    cv::resize(queries[i]->result.image, big, cv::Size(size, size), 0, 0, cv::INTER_NEAREST);
    big.copyTo(fig(cell));
    cv::rectangle(fig, cell, cv::Scalar(128, 128, 128), 1);
    const std::string text = join_words(queries[i]->words);
    cv::putText(fig, text, {cell.x + 2, cell.y + size + 12}, cv::FONT_HERSHEY_SIMPLEX, 0.33,
                queries[i]->in_region ? cv::Scalar(0, 0, 0) : cv::Scalar(0, 0, 200), 1, cv::LINE_AA);
  }
  return fig;
}

}  // namespace

nlohmann::json drawing_summary_json(const DrawingResult& r) {
  nlohmann::json queries = nlohmann::json::array(), comparison = nlohmann::json::array();
  for (const auto& q : r.thesis_queries)
    queries.push_back({{"words", q.words},
                       {"predictor", q.predictor},
                       {"mean_normalized_error", q.result.mean_error},
                       {"mean_shape_error", q.result.mean_shape_error},
                       {"clipped_targets", q.result.clipped},
                       {"in_region", q.in_region},
                       {"bounded", q.bounded},
                       {"evaluations", q.result.evaluations},
                       {"seconds", q.result.seconds}});
  for (const auto& c : r.comparison)
    comparison.push_back({{"words", c.words}, {"seed", c.seed}, {"threshold", c.threshold},
                          {"ga_evaluations", c.ga_evaluations}, {"ga_seconds", c.ga_seconds},
                          {"cmaes_evaluations", c.cmaes_evaluations}, {"cmaes_seconds", c.cmaes_seconds},
                          {"ga_final", c.ga_final}, {"cmaes_final", c.cmaes_final}});
  nlohmann::json grid = nlohmann::json::object();
  for (const auto& name : r.params.predictors) {
    int n = 0, positional = 0, region = 0, bounded = 0;
    double err = 0.0;
    for (const auto& q : r.grid) {
      if (q.predictor != name) continue;
      ++n;
      positional += q.positional;
      region += q.positional && q.in_region;
      bounded += q.bounded;
      err += q.result.mean_error;
    }
    if (n)
      grid[name] = {{"queries", n}, {"positional", positional}, {"in_region", region}, {"bounded", bounded},
                    {"mean_normalized_error", err / n}};
  }
  return {{"seed", r.params.seed}, {"thesis_queries", queries}, {"grid", grid}, {"comparison", comparison},
          {"seconds", r.seconds}};
}

std::vector<std::filesystem::path> write_drawing_report(const DrawingResult& r, const std::filesystem::path& dir) {
  ReportFolder folder(dir);
  const int size = r.params.image_size;
  std::string md = fmt::format("# Drawing experiment (thesis 7.2), seed {}\n\n", r.params.seed);
  md += "Mental models of the four queries of Figure 7.2, per predictor: mean normalized absolute error of the drawing's "
        "12 measured features against the prediction (target ≤ 0.05), whether the drawing lies in the named region, "
        "and whether every feature stays within the training data's range (± 10 %).\n\n"
        "| predictor | query | mean error | shape error | in region | bounded | clipped targets | evaluations | seconds |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& q : r.thesis_queries) {
    std::string clipped;
    for (const auto& c : q.result.clipped) clipped += (clipped.empty() ? "" : ", ") + c;
    md += fmt::format("| {} | {} | {:.4f} | {:.4f} | {} | {} | {} | {} | {:.2f} |\n", q.predictor, join_words(q.words),
                      q.result.mean_error, q.result.mean_shape_error, q.in_region ? "yes" : "no",
                      q.bounded ? "yes" : "no", clipped.empty() ? "-" : clipped, q.result.evaluations, q.result.seconds);
  }
  for (const auto& name : r.params.predictors) {
    std::vector<const DrawingQuery*> four, grid;
    for (const auto& q : r.thesis_queries)
      if (q.predictor == name) four.push_back(&q);
    for (const auto& q : r.grid)
      if (q.predictor == name) grid.push_back(&q);
    folder.image(fmt::format("fig7_2_{}.png", name),
                 tile(four, 4, size, 2, fmt::format("Figure 7.2 layout, {} predictor (red caption: outside the named region)", name)));
    md += fmt::format("\n![{0}](fig7_2_{0}.png)\n", name);
    for (const auto* q : four) {
      std::string stem = name;
      for (const auto& w : q->words) stem += "_" + w;
      const auto png = dir / (stem + ".png");
      rc::write_reconstruction(q->result, png.string());
      for (const char* suffix : {".png", ".svg", "_stroke.json", "_features.json"}) folder.add(dir / (stem + suffix));
    }
    if (!grid.empty()) {
      folder.image(fmt::format("grid_{}.png", name),
                   tile(grid, 14, size, 1, fmt::format("{} predictor: every valid 2-word query (red caption: outside the named region)", name)));
      int positional = 0, region = 0, bounded = 0;
      double err = 0.0;
      for (const auto* q : grid) {
        positional += q->positional;
        region += q->positional && q->in_region;
        bounded += q->bounded;
        err += q->result.mean_error;
      }
      md += fmt::format("\n{} predictor, every valid 2-word query ({}): in the named region {} of the {} that name a "
                        "position, bounded {}/{}, mean error {:.4f}.\n\n![grid](grid_{}.png)\n", name, grid.size(),
                        region, positional, bounded, grid.size(), err / grid.size(), name);
    }
  }
  if (!r.comparison.empty()) {
    md += "\n## Thesis GA vs CMA-ES\n\nSame queries, targets and seeds, single level (the fitness is the drawing's "
          "weighted feature error on the canvas); the threshold is the worse of the two final fitnesses, so both reach it.\n\n| query | seed | threshold | GA evaluations | GA s | CMA-ES evaluations | "
          "CMA-ES s | GA final | CMA-ES final |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : r.comparison)
      md += fmt::format("| {} | {} | {:.4f} | {} | {:.3f} | {} | {:.3f} | {:.4f} | {:.4f} |\n", join_words(c.words), c.seed,
                        c.threshold, c.ga_evaluations, c.ga_seconds, c.cmaes_evaluations, c.cmaes_seconds, c.ga_final,
                        c.cmaes_final);
  }
  md += fmt::format("\nTotal time {:.1f} s.\n", r.seconds);
  folder.text("report.md", md);
  const auto db = dir / "drawing.db";
  grounding::remove_store(db);
  grounding::Store(db).append(r.cloud);
  folder.add(db);
  return folder.files();
}

}  // namespace ris::experiments
