#include "ris/reconstruction/reconstruction.h"

#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/problem.hpp>

#include "ris/core/error.h"
#include "ris/vision/color.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"

namespace ris::reconstruction {

Optimizer parse_optimizer(const std::string& name) {
  if (name == "ga") return Optimizer::thesis_ga;
  if (name == "cmaes") return Optimizer::cmaes;
  throw InputError("unknown optimizer '" + name + "': expected ga (the thesis' steady-state GA) or cmaes");
}

std::string to_string(Optimizer o) { return o == Optimizer::thesis_ga ? "ga" : "cmaes"; }

void ReconstructionParams::validate() const {
  if (points < 3) throw InputError(fmt::format("reconstruction: points = {} must be at least 3", points));
  if (small_canvas_px < 8) throw InputError(fmt::format("reconstruction: small_canvas_px = {} must be at least 8", small_canvas_px));
  if (population < 5) throw InputError(fmt::format("reconstruction: population = {} must be at least 5", population));
  if (cmaes_max_generations < 1)
    throw InputError(fmt::format("reconstruction: cmaes_max_generations = {} must be at least 1", cmaes_max_generations));
  if (!(cmaes_sigma0 > 0.0 && cmaes_sigma0 <= 1.0))
    throw InputError(fmt::format("reconstruction: cmaes_sigma0 = {} must be in (0, 1]", cmaes_sigma0));
  if (threads < 0) throw InputError(fmt::format("reconstruction: threads = {} must be >= 0", threads));
  ga.validate();
  if (population < ga.tournament)
    throw InputError(fmt::format("reconstruction: population = {} is smaller than the tournament of {}", population,
                                 ga.tournament));
}

nlohmann::json ReconstructionParams::to_json() const {
  return {{"points", points},
          {"two_level", two_level},
          {"small_canvas_px", small_canvas_px},
          {"population", population},
          {"optimizer", to_string(optimizer)},
          {"ga", ga.to_json()},
          {"cmaes_max_generations", cmaes_max_generations},
          {"cmaes_sigma0", cmaes_sigma0},
          {"threads", threads},
          {"seed", seed}};
}

ReconstructionParams ReconstructionParams::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("reconstruction parameters: expected a JSON object, got " + j.dump());
  ReconstructionParams p;
  for (const auto& [k, v] : j.items()) {
    try {
      if (k == "points") p.points = v.get<int>();
      else if (k == "two_level") p.two_level = v.get<bool>();
      else if (k == "small_canvas_px") p.small_canvas_px = v.get<int>();
      else if (k == "population") p.population = v.get<int>();
      else if (k == "optimizer") p.optimizer = parse_optimizer(v.get<std::string>());
      else if (k == "ga") p.ga = SteadyStateGAParams::from_json(v);
      else if (k == "cmaes_max_generations") p.cmaes_max_generations = v.get<int>();
      else if (k == "cmaes_sigma0") p.cmaes_sigma0 = v.get<double>();
      else if (k == "threads") p.threads = v.get<int>();
      else if (k == "seed") p.seed = v.get<std::uint64_t>();
      else throw InputError("reconstruction parameters: unknown field '" + k + "'");
    } catch (const nlohmann::json::exception& e) {
      throw InputError(fmt::format("reconstruction parameters: {} = {} has the wrong type ({})", k, v.dump(), e.what()));
    }
  }
  p.validate();
  return p;
}

cv::Scalar fill_colour(const ShapeTarget& target) {
  double h = 0.0, s = 255.0, v = 255.0;
  for (std::size_t i = 0; i < target.names.size(); ++i) {
    const double x = target.values[static_cast<Eigen::Index>(i)];
    if (target.names[i] == "h_mean") h = x;
    if (target.names[i] == "s_mean") s = x;
    if (target.names[i] == "v_mean") v = x;
  }
  // A value of 0 would be invisible on the black canvas: the darkest drawable colour is 1.
  const auto rgb = vision::hsv_to_rgb(h, s, std::max(v, 1.0));
  return {std::round(rgb[2]), std::round(rgb[1]), std::round(rgb[0])};
}

namespace {

struct Evolved {
  pagmo::vector_double x;
  unsigned long long evaluations = 0;
  int generations = 0;
  std::vector<GenerationLog> log;
};

Evolved evolve(const ShapeProblem& udp, const ReconstructionParams& params,
               const std::function<void(const GenerationLog&)>& progress) {
  pagmo::problem prob{udp};
  pagmo::population pop{prob, static_cast<pagmo::population::size_type>(params.population),
                        static_cast<unsigned>(params.seed)};
  Evolved out;
  if (params.optimizer == Optimizer::thesis_ga) {
    SteadyStateGAParams gp = params.ga;
    gp.seed = params.seed;
    SteadyStateGA ga(gp);
    if (params.threads != 1) ga.set_bfe(pagmo::bfe{pagmo::thread_bfe{}});
    ga.set_progress(progress);
    pop = ga.evolve(pop);
    out.log = ga.get_log();
  } else {
    // One CMA-ES generation at a time (memory kept), stopped by the same stall rule as the GA.
    pagmo::cmaes cm(1, -1, -1, -1, -1, params.cmaes_sigma0, 1e-300, 1e-300, true, true, static_cast<unsigned>(params.seed));
    double best = pop.champion_f()[0];
    int stall = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int g = 1; g <= params.cmaes_max_generations; ++g) {
      pop = cm.evolve(pop);
      const double now = pop.champion_f()[0];
      if (now < best - params.ga.min_improvement) {
        best = now;
        stall = 0;
      } else {
        ++stall;
      }
      out.log.push_back({g, pop.get_problem().get_fevals() - static_cast<unsigned long long>(params.population), best,
                         stall, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
      if (progress) progress(out.log.back());
      if (stall >= params.ga.stall_generations) break;
      if (params.ga.target_fitness && best <= *params.ga.target_fitness) break;
    }
  }
  out.x = pop.champion_x();
  out.evaluations = pop.get_problem().get_fevals();
  out.generations = static_cast<int>(out.log.size());
  return out;
}

bool spatial(const std::string& name) { return name == "centroid_x" || name == "centroid_y"; }

// Features that scale with the drawing's size: length (1) or area (2).
int size_power(const std::string& name) {
  if (name == "area") return 2;
  if (name == "max_axis" || name == "min_axis" || name == "arc" || name == "radius") return 1;
  return 0;
}

}  // namespace

Reconstruction reconstruct(const ShapeTarget& target_in, const Canvas& canvas, const ReconstructionParams& params,
                           const std::function<void(const GenerationLog&)>& progress) {
  params.validate();
  ShapeTarget target = target_in;
  target.validate();
  if (target.weights.size() == 0) target.weights = Eigen::VectorXd::Ones(target.values.size());
  Reconstruction r;
  r.names = target.names;
  r.target = target.values;
  r.canvas = canvas;
  r.fill = fill_colour(target);
  r.optimizer = params.optimizer;
  const auto start = std::chrono::steady_clock::now();

  std::optional<double> cx, cy;
  for (std::size_t i = 0; i < target.names.size(); ++i) {
    if (target.names[i] == "centroid_x") cx = target.values[static_cast<Eigen::Index>(i)];
    if (target.names[i] == "centroid_y") cy = target.values[static_cast<Eigen::Index>(i)];
  }
  pagmo::vector_double x;
  if (params.two_level) {
    // Level 1, the visual cache: a small canvas, non-spatial features, sizes scaled down.
    const double f = double(params.small_canvas_px) / std::max(canvas.width, canvas.height);
    Canvas small{std::max(8, int(std::lround(canvas.width * f))), std::max(8, int(std::lround(canvas.height * f))),
                 canvas.background};
    ShapeTarget t;
    std::vector<double> values, weights;
    for (std::size_t i = 0; i < target.names.size(); ++i) {
      if (spatial(target.names[i])) continue;
      t.names.push_back(target.names[i]);
      values.push_back(target.values[static_cast<Eigen::Index>(i)] * std::pow(f, size_power(target.names[i])));
      weights.push_back(target.weights[static_cast<Eigen::Index>(i)]);
    }
    if (t.names.empty()) {  // only a position: any compact shape will do; a small square
      t.names = {"rectangularity"};
      values = {1.0};
      weights = {1.0};
    }
    t.values = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    t.weights = Eigen::Map<Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(weights.size()));
    const ShapeProblem udp(t, small, params.points, r.fill);
    Evolved e = evolve(udp, params, progress);
    r.evaluations = e.evaluations;
    r.generations = e.generations;
    r.log = std::move(e.log);
    // Level 2, the inner scribe: scale the shape up about its centroid and place it at the predicted one.
    const Eigen::VectorXd m = udp.measure(e.x);
    cv::Mat img;
    render_shape(e.x, small, r.fill, img);
    const Eigen::VectorXd all = measure_shape(img, small);
    const double sx = all.size() ? all[vision::kCentroidX] : 0.5 * small.width;
    const double sy = all.size() ? all[vision::kCentroidY] : 0.5 * small.height;
    const double tx = cx.value_or(sx / f), ty = cy.value_or(sy / f);
    x.resize(e.x.size());
    for (std::size_t i = 0; i < e.x.size(); i += 2) {
      x[i] = std::clamp(tx + (e.x[i] - sx) / f, 0.0, canvas.width - 1.0);
      x[i + 1] = std::clamp(ty + (e.x[i + 1] - sy) / f, 0.0, canvas.height - 1.0);
    }
  } else {
    const ShapeProblem udp(target, canvas, params.points, r.fill);
    Evolved e = evolve(udp, params, progress);
    r.evaluations = e.evaluations;
    r.generations = e.generations;
    r.log = std::move(e.log);
    x = e.x;
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The final drawing, measured with the perception code on the large canvas.
  for (std::size_t i = 0; i < x.size(); i += 2) r.points.emplace_back(x[i], x[i + 1]);
  render_shape(x, canvas, r.fill, r.image);
  const ShapeProblem large(target, canvas, params.points, r.fill);
  r.achieved = large.measure(x);
  const grounding::FeatureSchema schema =
      vision::select_schema(vision::image_feature_schema(canvas.width, canvas.height), target.names);
  if (r.achieved.size() > 0) {
    r.errors = normalized_errors(schema, target.names, r.achieved, target.values);
    r.mean_error = r.errors.mean();
  } else {
    r.errors = Eigen::VectorXd::Ones(target.values.size());
    r.mean_error = 1.0;
  }
  return r;
}

// ---- output --------------------------------------------------------------------------------------------------

std::string to_svg(const Reconstruction& r) {
  std::string pts;
  for (const auto& p : r.points) pts += fmt::format("{}{:.2f},{:.2f}", pts.empty() ? "" : " ", p.x(), p.y());
  const cv::Scalar& b = r.canvas.background;
  return fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{1}\" viewBox=\"0 0 {0} {1}\">\n"
      "  <rect width=\"{0}\" height=\"{1}\" fill=\"rgb({2},{3},{4})\"/>\n"
      "  <polygon points=\"{5}\" fill=\"rgb({6},{7},{8})\"/>\n</svg>\n",
      r.canvas.width, r.canvas.height, int(b[2]), int(b[1]), int(b[0]), pts, int(r.fill[2]), int(r.fill[1]), int(r.fill[0]));
}

nlohmann::json stroke_json(const Reconstruction& r, const DrawingSurface& s) {
  nlohmann::json px = nlohmann::json::array(), m = nlohmann::json::array();
  auto add = [&](const Eigen::Vector2d& p) {
    px.push_back({p.x(), p.y()});
    m.push_back({p.x() / r.canvas.width * s.width_m, (r.canvas.height - p.y()) / r.canvas.height * s.height_m, s.z_m});
  };
  for (const auto& p : r.points) add(p);
  if (!r.points.empty()) add(r.points.front());  // closed
  return {{"canvas", {{"width_px", r.canvas.width}, {"height_px", r.canvas.height}}},
          {"surface", {{"width_m", s.width_m}, {"height_m", s.height_m}, {"z_m", s.z_m},
                       {"frame", "x along canvas +u, y along canvas -v, origin at the canvas' bottom-left corner"}}},
          {"closed", true},
          {"pixels", px},
          {"metres", m}};
}

nlohmann::json features_json(const Reconstruction& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    rows.push_back({{"name", r.names[i]},
                    {"target", r.target[k]},
                    {"achieved", r.achieved.size() ? nlohmann::json(r.achieved[k]) : nlohmann::json(nullptr)},
                    {"normalized_error", r.errors[k]}});
  }
  return {{"features", rows},
          {"mean_normalized_error", r.mean_error},
          {"optimizer", to_string(r.optimizer)},
          {"evaluations", r.evaluations},
          {"generations", r.generations},
          {"seconds", r.seconds}};
}

void write_reconstruction(const Reconstruction& r, const std::string& png_path, const DrawingSurface& surface) {
  vision::write_image(png_path, r.image);
  const std::filesystem::path p(png_path);
  const std::filesystem::path stem = p.parent_path() / p.stem();
  auto write = [](const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
    if (!out) throw InputError("cannot write '" + path.string() + "'");
  };
  write(stem.string() + ".svg", to_svg(r));
  write(stem.string() + "_stroke.json", stroke_json(r, surface).dump(2) + "\n");
  write(stem.string() + "_features.json", features_json(r).dump(2) + "\n");
}

}  // namespace ris::reconstruction
