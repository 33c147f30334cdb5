#include "ris/reconstruction/reconstruction.h"
#include "ris/features/names.h"

#include <array>
#include <chrono>
#include <random>
#include <filesystem>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pagmo/problem.hpp>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/vision/color.h"
#include "ris/vision/image_features.h"
#include "ris/vision/overlay.h"

namespace ris::reconstruction {

namespace fn = features::name;

void ReconstructionParams::validate() const {
  if (points < 3) throw InputError(fmt::format("reconstruction: points = {} must be at least 3", points));
  if (small_canvas_px < 8) throw InputError(fmt::format("reconstruction: small_canvas_px = {} must be at least 8", small_canvas_px));
  if (population < 5) throw InputError(fmt::format("reconstruction: population = {} must be at least 5", population));
  if (cmaes_max_generations < 1)
    throw InputError(fmt::format("reconstruction: cmaes_max_generations = {} must be at least 1", cmaes_max_generations));
  if (!(cmaes_sigma0 > 0.0 && cmaes_sigma0 <= 1.0))
    throw InputError(fmt::format("reconstruction: cmaes_sigma0 = {} must be in (0, 1]", cmaes_sigma0));
  if (threads < 0) throw InputError(fmt::format("reconstruction: threads = {} must be >= 0", threads));
  if (refine_stall_generations < 0)
    throw InputError(fmt::format("reconstruction: refine_stall_generations = {} must be >= 0", refine_stall_generations));
  ga.validate();
  if (population < ga.tournament)
    throw InputError(fmt::format("reconstruction: population = {} is smaller than the tournament of {}", population,
                                 ga.tournament));
}

cv::Scalar fill_color(const ShapeTarget& target) {
  double h = 0.0, s = 255.0, v = 255.0;
  for (std::size_t i = 0; i < target.names.size(); ++i) {
    const double x = target.values[static_cast<Eigen::Index>(i)];
    if (target.names[i] == fn::h_mean) h = x;
    if (target.names[i] == fn::s_mean) s = x;
    if (target.names[i] == fn::v_mean) v = x;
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
  std::vector<evolution::GenerationLog> log;
};

// Evolves `udp` from a random population, or, with `start`, from `start` and copies of it moved by Gaussian
// steps of `step` pixels (the refinement of the two-level scheme), until `stall` generations bring no improvement.
Evolved evolve(const ShapeProblem& udp, const ReconstructionParams& params, int stall_generations,
               const std::function<void(const evolution::GenerationLog&)>& progress, const pagmo::vector_double* start = nullptr,
               double step = 0.0) {
  pagmo::problem prob{udp};
  const auto population_seed = static_cast<unsigned>(derive_seed(params.seed, "population"));
  pagmo::population pop{prob, 0u, population_seed};
  if (start) {
    const auto [lb, ub] = prob.get_bounds();
    std::mt19937_64 rng(derive_seed(params.seed, "refinement"));
    std::normal_distribution<double> gauss(0.0, step);
    pop.push_back(*start);
    for (int i = 1; i < params.population; ++i) {
      pagmo::vector_double x = *start;
      for (std::size_t g = 0; g < x.size(); ++g) x[g] = std::clamp(x[g] + gauss(rng), lb[g], ub[g]);
      pop.push_back(x);
    }
  } else {
    pop = pagmo::population{prob, static_cast<pagmo::population::size_type>(params.population),
                            population_seed};
  }
  evolution::EvolveParams ep;
  ep.optimizer = params.optimizer;
  ep.ga = params.ga;
  ep.ga.stall_generations = stall_generations;
  ep.cmaes_sigma0 = params.cmaes_sigma0;
  ep.cmaes_max_generations = params.cmaes_max_generations;
  ep.threads = params.threads;
  ep.seed = params.seed;
  if (start) {  // the refinement moves in steps of `step` pixels
    const double relative = step / std::max(1.0, prob.get_bounds().second[0]);
    ep.ga.mutation_sigma = std::min(ep.ga.mutation_sigma, relative);
    ep.cmaes_sigma0 = std::min(ep.cmaes_sigma0, relative);
  }
  evolution::Evolution e = evolution::evolve(std::move(pop), ep, progress);
  Evolved out;
  out.log = std::move(e.log);
  pop = std::move(e.population);
  out.x = pop.champion_x();
  out.evaluations = pop.get_problem().get_fevals();
  out.generations = static_cast<int>(out.log.size());
  return out;
}

bool spatial(const std::string& name) { return name == fn::centroid_x || name == fn::centroid_y; }

// Features that scale with the drawing's size: length (1) or area (2).
int size_power(const std::string& name) {
  if (name == fn::area) return 2;
  if (name == fn::max_axis || name == fn::min_axis || name == fn::arc || name == fn::radius) return 1;
  return 0;
}

bool color(const std::string& name) {
  return name.size() > 5 && (name[0] == 'r' || name[0] == 'g' || name[0] == 'b' || name[0] == 'h' || name[0] == 's' ||
                             name[0] == 'v') && name[1] == '_';
}

// How far the points `x` (canvas pixels) must move, per axis, to lie inside the canvas (as far as they fit).
std::array<double, 2> inside_shift(const pagmo::vector_double& x, const Canvas& canvas) {
  std::array<double, 2> shift{0.0, 0.0};
  for (int axis = 0; axis < 2; ++axis) {
    const double extent = (axis == 0 ? canvas.width : canvas.height) - 1.0;
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = axis; i < x.size(); i += 2) lo = std::min(lo, x[i]), hi = std::max(hi, x[i]);
    shift[axis] = lo < 0.0 ? -lo : hi > extent ? extent - hi : 0.0;
  }
  return shift;
}

// Moves `x` by `shift` and clamps what is still outside the canvas (a shape larger than it).
void move_inside(pagmo::vector_double& x, const std::array<double, 2>& shift, const Canvas& canvas) {
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::clamp(x[i] + shift[i % 2], 0.0, (i % 2 == 0 ? canvas.width : canvas.height) - 1.0);
}

// Moves the shape `x` as a whole so that it lies inside the canvas, then clamps what is still outside.
void fit_inside(pagmo::vector_double& x, const Canvas& canvas) { move_inside(x, inside_shift(x, canvas), canvas); }

void append_log(std::vector<evolution::GenerationLog>& log, const std::vector<evolution::GenerationLog>& more, unsigned long long evaluations,
                double seconds) {
  const int g0 = log.empty() ? 0 : log.back().generation;
  for (evolution::GenerationLog g : more) {
    g.generation += g0;
    g.evaluations += evaluations;
    g.seconds += seconds;
    log.push_back(g);
  }
}

}  // namespace

Reconstruction reconstruct(const ShapeTarget& target_in, const Canvas& canvas, const ReconstructionParams& params,
                           const std::function<void(const evolution::GenerationLog&)>& progress) {
  params.validate();
  ShapeTarget target = target_in;
  target.validate();
  if (target.weights.size() == 0) target.weights = Eigen::VectorXd::Ones(target.values.size());
  if (params.two_level && params.small_canvas_px > std::max(canvas.width, canvas.height))
    throw InputError(fmt::format("reconstruction: small_canvas_px = {} exceeds the canvas {}x{}", params.small_canvas_px,
                                 canvas.width, canvas.height));
  Reconstruction r;
  r.names = target.names;
  r.canvas = canvas;
  r.optimizer = params.optimizer;
  // A prediction can leave the space of drawable values (a negative area): such targets are clipped to the
  // schema's range, and named.
  const features::FeatureSchema schema =
      vision::image_feature_schema(canvas.width, canvas.height).select(target.names);
  for (std::size_t i = 0; i < target.names.size(); ++i) {
    const auto& d = schema[i];
    double& v = target.values[static_cast<Eigen::Index>(i)];
    if (!d.periodic && (v < d.lo || v > d.hi)) {
      r.clipped.push_back(d.name);
      v = std::clamp(v, d.lo, d.hi);
    }
  }
  r.target = target.values;
  r.fill = fill_color(target);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  std::optional<double> cx, cy;
  for (std::size_t i = 0; i < target.names.size(); ++i) {
    if (target.names[i] == fn::centroid_x) cx = target.values[static_cast<Eigen::Index>(i)];
    if (target.names[i] == fn::centroid_y) cy = target.values[static_cast<Eigen::Index>(i)];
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
    if (t.names.empty()) {  // only a position: a compact square covering 2 % of the canvas
      t.names = {fn::rectangularity, fn::area};
      values = {1.0, 0.02 * small.width * small.height};
      weights = {1.0, 1.0};
    }
    t.values = Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
    t.weights = Eigen::Map<Eigen::VectorXd>(weights.data(), static_cast<Eigen::Index>(weights.size()));
    const ShapeProblem udp(t, small, params.points, r.fill, params.outline);
    Evolved e = evolve(udp, params, params.ga.stall_generations, progress);
    r.evaluations = e.evaluations;
    r.log = e.log;
    r.cache_fitness = e.log.empty() ? udp.fitness(e.x)[0] : e.log.back().best_fitness;
    // Level 2, the inner scribe: scale the shape up about its centroid and place it at the predicted one...
    cv::Mat img;
    render_shape(e.x, small, r.fill, img, params.outline);
    const Eigen::VectorXd all = measure_shape(img, small);
    const double sx = all.size() ? all[vision::kCentroidX] : 0.5 * small.width;
    const double sy = all.size() ? all[vision::kCentroidY] : 0.5 * small.height;
    const double tx = cx.value_or(sx / f), ty = cy.value_or(sy / f);
    x.resize(e.x.size());
    for (std::size_t i = 0; i < e.x.size(); i += 2) {
      x[i] = tx + (e.x[i] - sx) / f;
      x[i + 1] = ty + (e.x[i + 1] - sy) / f;
    }
    fit_inside(x, canvas);
    // ... then refine it there against every feature: scaling up changes what pixels made of the small drawing.
    if (params.refine_stall_generations > 0) {
      const ShapeProblem large(target, canvas, params.points, r.fill, params.outline);
      Evolved g = evolve(large, params, params.refine_stall_generations, progress, &x, 0.5 / f);
      append_log(r.log, g.log, r.evaluations, r.log.empty() ? 0.0 : r.log.back().seconds);
      r.evaluations += g.evaluations;
      if (large.fitness(g.x)[0] <= large.fitness(x)[0]) x = g.x;
    }
  } else {
    const ShapeProblem udp(target, canvas, params.points, r.fill, params.outline);
    Evolved e = evolve(udp, params, params.ga.stall_generations, progress);
    r.evaluations = e.evaluations;
    r.log = std::move(e.log);
    x = e.x;
  }
  r.generations = static_cast<int>(r.log.size());
  r.seconds = elapsed();

  // The final drawing, measured with the perception code on the large canvas.
  r.outline = params.outline;
  // A spline bulges past its points: the shape is moved as a whole so that its outline, the stroke the arm
  // draws, lies on the canvas as the corners do (clamped there when it is larger than the canvas).
  pagmo::vector_double outline = outline_points(x, params.outline);
  const std::array<double, 2> shift = inside_shift(outline, canvas);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += shift[i % 2];
  move_inside(outline, shift, canvas);
  const pagmo::vector_double corners = simple_polygon(x);
  for (std::size_t i = 0; i < corners.size(); i += 2) r.corners.emplace_back(corners[i], corners[i + 1]);
  for (std::size_t i = 0; i < outline.size(); i += 2) r.points.emplace_back(outline[i], outline[i + 1]);
  render_shape(x, canvas, r.fill, r.image, params.outline);
  const Eigen::VectorXd all = measure_shape(r.image, canvas);
  if (all.size() > 0) {
    r.achieved = vision::image_feature_schema(canvas.width, canvas.height).select(all, target.names);
    r.errors = normalized_errors(schema, target.names, r.achieved, target.values);
  } else {
    r.errors = Eigen::VectorXd::Ones(target.values.size());  // nothing drawn: every feature off by its range
  }
  r.fitness = target.weights.dot(r.errors);  // ShapeProblem::fitness of the drawing, without rendering it again
  r.mean_error = r.errors.mean();
  // The shape alone: without the centroid (placed directly) and the colour (the fill).
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < target.names.size(); ++i) {
    if (spatial(target.names[i]) || color(target.names[i])) continue;
    sum += r.errors[static_cast<Eigen::Index>(i)];
    ++n;
  }
  r.mean_shape_error = n ? sum / n : 0.0;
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

void DrawingSurface::validate(const std::string& what) const {
  if (!(width_m > 0.0 && height_m > 0.0 && std::isfinite(width_m) && std::isfinite(height_m) && std::isfinite(z_m)))
    throw InputError(fmt::format("{} {},{},{}: width and height must be positive and z finite [m]", what, width_m,
                                 height_m, z_m));
}

nlohmann::json stroke_json(const Reconstruction& r, const DrawingSurface& s) {
  s.validate();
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
          {"mean_shape_error", r.mean_shape_error},
          {"fitness", r.fitness},
          {"cache_fitness", r.cache_fitness},
          {"clipped_targets", r.clipped},
          {"optimizer", evolution::to_string(r.optimizer)},
          {"evaluations", r.evaluations},
          {"generations", r.generations},
          {"seconds", r.seconds}};
}

void write_reconstruction(const Reconstruction& r, const std::string& png_path, const DrawingSurface& surface) {
  surface.validate();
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
