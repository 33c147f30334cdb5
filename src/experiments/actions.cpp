#include "ris/experiments/actions.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/experiments/plot.h"
#include "ris/experiments/report_files.h"

namespace ris::experiments {

namespace ex = ris::execution;

void ActionsParams::validate() const {
  if (demonstrations < 2 || demonstrations > 200)
    throw InputError(fmt::format("actions: demonstrations = {} must be in 2..200", demonstrations));
  (void)sim::parse_world_kind(world);
  const auto& known = ex::demonstrable_actions();
  for (const auto& a : executed)
    if (a == "paint" || std::find(known.begin(), known.end(), a) == known.end())
      throw InputError(fmt::format("actions: '{}' cannot be executed; the arm executes {} but paint", a, fmt::join(known, ", ")));
  ex::DtwParams{dtw_mode, dtw_window}.validate();
  if (evaluations < 41 || evaluations > 100000)
    throw InputError(fmt::format("actions: evaluations = {} must be in 41..100000 (CMA-ES' population of 20, twice, and one)",
                                 evaluations));
  if (path_evaluations != 0 && (path_evaluations < 41 || path_evaluations > 100000))
    throw InputError(fmt::format("actions: path_evaluations = {} must be 0 (none) or in 41..100000", path_evaluations));
}

ex::Handling handling_for(const std::string& action) {
  return action == "push" || action == "push_left" ? ex::Handling::pushed : ex::Handling::suction;
}

namespace {
// The x, y, z columns of repetitions that also carry the red chromaticity.
std::vector<ex::FeatureTrajectory> positions(const std::vector<ex::FeatureTrajectory>& reps) {
  std::vector<ex::FeatureTrajectory> out;
  for (const auto& r : reps) {
    ex::FeatureTrajectory t;
    t.times = r.times;
    t.values = r.values.leftCols(3);
    out.push_back(std::move(t));
  }
  return out;
}
}  // namespace

ActionsResult run_actions(const ActionsParams& params, const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  ActionsResult r;
  r.params = params;
  const sim::WorldKind world = sim::parse_world_kind(params.world);
  ex::DemoParams demo;
  demo.sensor = params.sensor;
  demo.world = world;
  demo.color_feature = true;
  demo.seed = derive_seed(params.seed, "demonstrations");
  // The person shows every action; the robot watches (one calibration of the watching camera per action).
  // (Without the recognition, only the actions executed.)
  std::vector<std::vector<ex::FeatureTrajectory>> shown(ex::demonstrable_actions().size());
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const std::string& a = ex::demonstrable_actions()[k];
    if (!params.recognition && std::find(params.executed.begin(), params.executed.end(), a) == params.executed.end()) continue;
    shown[k] = ex::demonstrate(a, params.demonstrations, demo);
    say(fmt::format("watched {} demonstrations of {} ({}, {} world)", params.demonstrations, a, ex::to_string(params.sensor),
                    params.world));
  }
  if (params.recognition) {
    r.recognition = leave_one_out(ex::demonstrable_actions(), shown, {"x", "y", "z", "red"});
    say(fmt::format("recognition, leave-one-out: {}/{}", r.recognition.right, r.recognition.total));
  }
  // Every executed action from ris' start; each push also from the IK of the effect alone.
  std::vector<std::pair<std::string, ex::IkStart>> runs;
  for (const auto& a : params.executed) runs.emplace_back(a, ex::IkStart::contact);
  if (params.path_evaluations > 0)
    for (const auto& a : params.executed)
      if (handling_for(a) == ex::Handling::pushed) runs.emplace_back(a, ex::IkStart::path);
  for (const auto& [a, ik_start] : runs) {
    const auto k = std::size_t(std::find(ex::demonstrable_actions().begin(), ex::demonstrable_actions().end(), a) -
                               ex::demonstrable_actions().begin());
    ActionExecution e;
    e.action = a;
    e.handling = handling_for(a);
    e.ik_start = ik_start;
    e.generalized = ex::generalize(positions(shown[k]));
    const int budget = ik_start == ex::IkStart::path ? params.path_evaluations : params.evaluations;
    ex::ExecuteParams p = ex::ExecuteParams::ik_seeded(evolution::Optimizer::cmaes);
    p.ik_start = ik_start;
    p.rollout.sensor = params.sensor;
    p.rollout.handling = e.handling;
    p.rollout.world = world;
    p.rollout.world_seed = derive_seed(demo.seed, "imperfections");  // the camera that watched the person
    p.max_evaluations = budget;
    p.dtw.window = params.dtw_window;
    p.dtw.mode = params.dtw_mode;
    p.seed = derive_seed(params.seed, "search " + e.label());
    p.threads = 1;
    const std::string name = e.label();
    auto last = std::chrono::steady_clock::now();
    e.result = ex::execute_action(e.generalized, ex::demonstration_box(), p, [&](const evolution::GenerationLog& g) {
      if (std::chrono::steady_clock::now() - last > std::chrono::seconds(10)) {
        last = std::chrono::steady_clock::now();
        say(fmt::format("{}: {} of {} rollouts, best d {:.5f}", name, g.evaluations, budget, g.best_fitness));
      }
    });
    const auto& x = e.result;
    say(fmt::format("{} ({}): RMS x {:.1f}, y {:.1f}, z {:.1f} mm after {} rollouts in {:.0f} s; the IK start {:.1f}, {:.1f}, "
                    "{:.1f} mm",
                    name, ex::to_string(e.handling), 1000 * x.rms_m.x(), 1000 * x.rms_m.y(), 1000 * x.rms_m.z(), x.evaluations,
                    x.seconds, 1000 * x.ik_seed_rms_m.x(), 1000 * x.ik_seed_rms_m.y(), 1000 * x.ik_seed_rms_m.z()));
    r.executions.push_back(std::move(e));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json ActionsResult::to_json() const {
  nlohmann::json list = nlohmann::json::array();
  const auto v3 = [](const Eigen::Vector3d& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  for (const auto& e : executions)
    list.push_back({{"action", e.action},
                    {"handling", ex::to_string(e.handling)},
                    {"ik_start", ex::kIkStarts.name(e.ik_start)},
                    {"rms_m", v3(e.result.rms_m)},
                    {"ik_start_rms_m", v3(e.result.ik_seed_rms_m)},
                    {"discrepancy", e.result.discrepancy},
                    {"ik_start_discrepancy", e.result.ik_seed_discrepancy},
                    {"evaluations", e.result.evaluations},
                    {"seconds", e.result.seconds},
                    {"calibration_error_m", e.result.calibration_error_m},
                    {"grip", e.result.grip},
                    {"ik_start_grip", e.result.ik_seed_grip}});
  return {{"params", params.to_json()},
          {"executions", list},
          {"recognition", {{"right", recognition.right}, {"total", recognition.total}, {"actions", recognition.actions},
                           {"confusion", recognition.confusion}}},
          {"seconds", seconds}};
}

namespace {
// Per dimension: the generalized action (blue), the IK start's execution (grey) and the winner's (red).
cv::Mat action_figure(const ActionExecution& e) {
  const char* axes[3] = {"x", "y", "z"};
  const auto& x = e.result;
  std::vector<cv::Mat> dims;
  for (int d = 0; d < 3; ++d) {
    const auto column = [&](const ex::FeatureTrajectory& t) {
      return std::vector<double>(t.values.col(d).begin(), t.values.col(d).end());
    };
    dims.push_back(line_plot({{x.target.times, column(x.target), {200, 80, 0}, 2, "generalized"},
                              {x.ik_seed_executed.times, column(x.ik_seed_executed), {150, 150, 150}, 1, "IK start"},
                              {x.executed.times, column(x.executed), {40, 40, 220}, 2, "search"}},
                             {fmt::format("{} {} (RMS {:.1f} mm; IK start {:.1f})", e.label(), axes[d], 1000 * x.rms_m[d],
                                          1000 * x.ik_seed_rms_m[d]),
                              "normalized time", "m"}));
  }
  return hstack(dims);
}
}  // namespace

std::vector<std::filesystem::path> write_actions_report(const ActionsResult& r, const std::filesystem::path& dir) {
  ReportFolder folder(dir);
  std::string md = "# Actions by their effects, executed by the arm\n\n";
  const std::string discrepancy = r.params.dtw_mode == ex::DtwMode::rms
                                      ? std::string("the time-normalized RMS distance (no warping)")
                                      : fmt::format("{} DTW, band {}", ex::kDtwModes.name(r.params.dtw_mode), r.params.dtw_window);
  md += fmt::format("World: {}; sensor: {}; seed {}; {} demonstrations per action; {} rollouts per search (CMA-ES from "
                    "the inverse-kinematics start), minimizing {}. {:.0f} s.\n\n",
                    r.params.world, ex::to_string(r.params.sensor), r.params.seed, r.params.demonstrations,
                    r.params.evaluations, discrepancy, r.seconds);
  md += "A push's IK start puts the finger behind the box, against the face away from the push. \"From the path\": the "
        "IK of the effect alone, the finger on the box's path (its top face), where it slides over the box and "
        "leaves it: the search has to find the pushing";
  md += r.params.path_evaluations > 0 ? fmt::format(" ({} rollouts).\n\n", r.params.path_evaluations) : " (not run).\n\n";
  md += "Time-normalized RMS of the executed effect against the generalized one, per axis, as the robot measured it.\n\n";
  md += "| action | handling | RMS x | RMS y | RMS z | IK start x | IK start y | IK start z | search / IK start (worst axis) | "
        "rollouts | calibration error |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& e : r.executions) {
    const auto& x = e.result;
    md += fmt::format("| {} | {} | {:.1f} mm | {:.1f} mm | {:.1f} mm | {:.1f} mm | {:.1f} mm | {:.1f} mm | {:.2f} | {} | {:.2f} mm |\n",
                      e.label(), ex::to_string(e.handling), 1000 * x.rms_m.x(), 1000 * x.rms_m.y(), 1000 * x.rms_m.z(),
                      1000 * x.ik_seed_rms_m.x(), 1000 * x.ik_seed_rms_m.y(), 1000 * x.ik_seed_rms_m.z(),
                      x.ik_seed_rms_m.maxCoeff() > 0 ? x.rms_m.maxCoeff() / x.ik_seed_rms_m.maxCoeff() : 0.0, x.evaluations,
                      1000 * x.calibration_error_m);
    folder.image(fmt::format("actions_{}{}.png", e.action, e.ik_start == ex::IkStart::path ? "_path" : ""), action_figure(e));
  }
  for (const auto& e : r.executions) {
    if (!e.result.grip.empty()) md += fmt::format("\n{}: in the search's winner {}.\n", e.label(), e.result.grip);
    if (!e.result.ik_seed_grip.empty()) md += fmt::format("\n{}: at the IK start {}.\n", e.label(), e.result.ik_seed_grip);
  }
  if (r.recognition.total) md += recognition_markdown(r.recognition, r.params.demonstrations);
  md += "\nFigures: actions_<action>.png, actions_<push>_path.png (generalized blue, the IK start grey, the search's "
        "winner red).\n";
  folder.text("report.md", md);
  folder.text("actions.json", r.to_json().dump(2) + "\n");
  return folder.files();
}

}  // namespace ris::experiments
