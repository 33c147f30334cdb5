#include "ris/experiments/waxing.h"

#include <chrono>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"
#include "ris/core/seed.h"
#include "ris/experiments/plot.h"
#include "ris/experiments/report_files.h"
#include "ris/vision/frame_recorder.h"
#include "ris/vision/overlay.h"

namespace ris::experiments {

namespace ex = ris::execution;

WaxingParams::WaxingParams()
    : ours(ex::ExecuteParams::ik_seeded(evolution::Optimizer::cmaes)),
      thesis(ex::ExecuteParams::from_random(evolution::Optimizer::thesis_ga)) {}

void WaxingParams::validate() const {
  if (demonstrations < 2 || demonstrations > 200)
    throw InputError(fmt::format("waxing: demonstrations = {} must be in 2..200", demonstrations));
  demo.validate();
  ours.validate();
  thesis.validate();
}

RecognitionResult leave_one_out(const std::vector<std::string>& actions,
                                const std::vector<std::vector<ex::FeatureTrajectory>>& demos,
                                const std::vector<std::string>& features) {
  RecognitionResult r;
  r.actions = actions;
  r.confusion.assign(actions.size(), std::vector<int>(actions.size(), 0));
  for (std::size_t a = 0; a < actions.size(); ++a)
    for (std::size_t out = 0; out < demos[a].size(); ++out) {
      ex::ActionLibrary lib(features);
      for (std::size_t b = 0; b < actions.size(); ++b) {
        std::vector<ex::FeatureTrajectory> reps = demos[b];
        if (b == a) reps.erase(reps.begin() + std::ptrdiff_t(out));
        lib.teach(actions[b], reps);
      }
      const std::string got = lib.recognize(demos[a][out])[0].name;
      const auto k = std::size_t(std::find(actions.begin(), actions.end(), got) - actions.begin());
      ++r.confusion[a][k];
      r.right += k == a;
      ++r.total;
    }
  return r;
}

WaxingResult run_waxing(const WaxingParams& params, const std::function<void(const std::string&)>& progress) {
  params.validate();
  const auto start = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  WaxingResult r;
  r.params = params;
  ex::DemoParams demo = params.demo;
  demo.seed = params.seed;
  r.demos = ex::demonstrate("wax", params.demonstrations, demo);
  r.action = ex::generalize(r.demos);
  say(fmt::format("{} waxing demonstrations watched ({}), generalized in {} intervals", r.demos.size(),
                  ex::to_string(demo.sensor), r.action.centres().size()));
  auto run = [&](const ex::ExecuteParams& p, const char* name) {
    ex::ExecuteParams q = p;
    q.seed = params.seed;
    q.rollout.world_seed = derive_seed(params.seed, "imperfections");  // the world the person was watched in
    auto last = std::chrono::steady_clock::now();
    const ex::ExecuteResult e = ex::execute_action(r.action, ex::demonstration_box(), q, [&](const evolution::GenerationLog& g) {
      if (std::chrono::steady_clock::now() - last > std::chrono::seconds(5)) {
        last = std::chrono::steady_clock::now();
        say(fmt::format("{}: {} rollouts, best d {:.5f}", name, g.evaluations, g.best_fitness));
      }
    });
    say(fmt::format("{}: d {:.5f} after {} rollouts in {:.1f} s; RMS x {:.1f}, y {:.1f}, z {:.1f} mm", name, e.discrepancy,
                    e.evaluations, e.seconds, 1000 * e.rms_m.x(), 1000 * e.rms_m.y(), 1000 * e.rms_m.z()));
    return e;
  };
  r.ours = run(params.ours, "ris (CMA-ES from the IK seed)");
  if (params.compare) {
    // The GA on ris' very problem and start: `ours` (ik_seeded, with whatever the caller changed in it), the
    // optimizer swapped (its cmaes_sigma0 is CMA-ES' own and unused by the GA).
    ex::ExecuteParams ga = params.ours;
    ga.optimizer = evolution::Optimizer::thesis_ga;
    r.ga_same_start = run(ga, "GA from the same start");
    r.race.threshold = std::max(r.ours.discrepancy, r.ga_same_start.discrepancy);
    std::tie(r.race.cmaes_evaluations, r.race.cmaes_seconds) = evolution::first_reaching(r.ours.log, r.race.threshold);
    std::tie(r.race.ga_evaluations, r.race.ga_seconds) = evolution::first_reaching(r.ga_same_start.log, r.race.threshold);
  }
  r.thesis = run(params.thesis, "thesis (GA from random genomes)");
  // Recognition of the eight actions (three pairs of near twins, place and paint), and the library of all of them.
  demo.color_feature = true;
  std::vector<std::vector<ex::FeatureTrajectory>> all;
  for (const auto& a : ex::demonstrable_actions()) all.push_back(ex::demonstrate(a, params.demonstrations, demo));
  const std::vector<std::string> features = {"x", "y", "z", "red"};
  r.library = ex::ActionLibrary(features, ex::to_string(demo.sensor));
  for (std::size_t a = 0; a < all.size(); ++a) r.library.teach(ex::demonstrable_actions()[a], all[a]);
  if (params.recognition) {
    r.recognition = leave_one_out(ex::demonstrable_actions(), all, features);
    say(fmt::format("recognition, leave-one-out: {}/{}", r.recognition.right, r.recognition.total));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

nlohmann::json WaxingResult::to_json() const {
  auto summary = [](const ex::ExecuteResult& e) {
    return nlohmann::json{{"discrepancy", e.discrepancy}, {"rms_m", {e.rms_m.x(), e.rms_m.y(), e.rms_m.z()}},
                          {"evaluations", e.evaluations}, {"seconds", e.seconds}, {"ik_seed_discrepancy", e.ik_seed_discrepancy}};
  };
  return {{"seed", params.seed},
          {"demonstrations", demos.size()},
          {"sensor", ex::to_string(params.demo.sensor)},
          {"world", sim::kWorldKinds.name(params.ours.rollout.world)},
          {"intervals", action.centres().size()},
          {"ours", summary(ours)},
          {"ga_same_start", summary(ga_same_start)},
          {"thesis", summary(thesis)},
          {"race", {{"threshold", race.threshold}, {"ga_evaluations", race.ga_evaluations}, {"cmaes_evaluations", race.cmaes_evaluations},
                    {"ga_seconds", race.ga_seconds}, {"cmaes_seconds", race.cmaes_seconds}}},
          {"recognition", {{"right", recognition.right}, {"total", recognition.total}, {"confusion", recognition.confusion},
                           {"actions", recognition.actions}}},
          {"seconds", seconds}};
}

std::string recognition_markdown(const RecognitionResult& r, int demonstrations) {
  std::string md = fmt::format(
      "\n## Recognition\n\n{} actions × {} demonstrations, features x, y, z and the red chromaticity, leave-one-out: "
      "**{}/{}**.\n\n| shown ↓ recognized → | {} |\n|---|",
      r.actions.size(), demonstrations, r.right, r.total, fmt::join(r.actions, " | "));
  for (std::size_t i = 0; i < r.actions.size(); ++i) md += "---|";
  md += "\n";
  for (std::size_t i = 0; i < r.actions.size(); ++i)
    md += fmt::format("| {} | {} |\n", r.actions[i], fmt::join(r.confusion[i], " | "));
  return md;
}

cv::Mat execution_figure(const ex::ExecuteResult& e, const std::string& label) {
  const char* axes[3] = {"x", "y", "z"};
  std::vector<cv::Mat> dims;
  for (int d = 0; d < 3; ++d) {
    auto column = [&](const ex::FeatureTrajectory& t) { return std::vector<double>(t.values.col(d).begin(), t.values.col(d).end()); };
    dims.push_back(line_plot({{e.target.times, column(e.target), {200, 80, 0}, 2, "generalized"},
                              {e.executed.times, column(e.executed), {40, 40, 220}, 2, "executed"}},
                             {fmt::format("{}{} (RMS {:.1f} mm)", label, axes[d], 1000 * e.rms_m[d]), "normalized time", "m"}));
  }
  return hstack(dims);
}

std::vector<std::filesystem::path> write_waxing_report(const WaxingResult& r, const std::filesystem::path& dir) {
  ReportFolder folder(dir);
  auto save = [&](const std::string& name, const cv::Mat& img) { folder.image(name, img); };
  const char* axes[3] = {"x", "y", "z"};
  const cv::Scalar black(0, 0, 0), blue(200, 80, 0), red(40, 40, 220), green(0, 150, 0), grey(150, 150, 150);
  // Figure 6.1: the repetitions (black) and their generalization (blue), per dimension.
  std::vector<cv::Mat> panels;
  const ex::FeatureTrajectory g = r.action.sample(100);
  for (int d = 0; d < 3; ++d) {
    std::vector<Series> s;
    for (const auto& demo : r.demos) {
      const ex::FeatureTrajectory t = demo.rescaled();
      s.push_back({t.times, std::vector<double>(t.values.col(d).begin(), t.values.col(d).end()), black, 1, ""});
    }
    s.push_back({g.times, std::vector<double>(g.values.col(d).begin(), g.values.col(d).end()), blue, 2, "generalization"});
    s.push_back({r.action.centres(), std::vector<double>(r.action.means().col(d).begin(), r.action.means().col(d).end()), blue, 1,
                 "interval means", true});
    panels.push_back(line_plot(s, {fmt::format("Figure 6.1: {} of the box, {} repetitions", axes[d], r.demos.size()),
                                   "normalized time", "m"}));
  }
  save("fig6_1_generalization.png", hstack(panels));
  // Figure 6.3: best discrepancy through evolution, per search, the minimum marked.
  std::vector<Series> fit;
  auto curve = [&](const ex::ExecuteResult& e, const cv::Scalar& c, const std::string& label) {
    if (e.log.empty()) return;
    Series s{{}, {}, c, 2, label};
    for (const auto& l : e.log) s.x.push_back(double(l.evaluations)), s.y.push_back(l.best_fitness);
    fit.push_back(s);
    fit.push_back({{s.x.back()}, {s.y.back()}, red, 1, "", true});
  };
  curve(r.ours, blue, "CMA-ES from IK (ris)");
  curve(r.ga_same_start, green, "GA from IK");
  curve(r.thesis, grey, "GA from random (thesis)");
  save("fig6_3_fitness.png", line_plot(fit, {"Figure 6.3: fitness (discrepancy d) through evolution", "rollouts", "d"}, 640, 340));
  // Figure 7.12: per dimension, the generalized action (blue) and the winner's executed trajectory (red).
  std::vector<cv::Mat> rows;
  for (const auto* e : {&r.ours, &r.thesis})
    if (e->executed.samples() > 0) rows.push_back(execution_figure(*e, e == &r.ours ? "ris: " : "thesis: "));
  save("fig7_12_execution.png", vstack(rows));
  // The library and the winner's replay on camera.
  const auto lib = dir / "actions.json";
  r.library.save(lib);
  folder.add(lib);
  ex::record_replay(r.ours, r.params.ours.rollout, r.action.mean_duration_s(), dir / "winner.avi");
  folder.add(dir / "winner.avi");
  std::string md = fmt::format(
      "# Waxing (thesis 7.4) and action recognition, simulated {} world, seed {}\n\n"
      "{} waxing demonstrations of the green box (watched by the {}), generalized in {} one-second intervals "
      "(Figure 6.1). The arm, holding the box ({}), executes {} joints × {} time steps; the fitness is the discrepancy "
      "d (Eq. 6.9) of the box's trajectory to the generalization.\n\n"
      "| search | d | RMS x | RMS y | RMS z | rollouts | seconds |\n|---|---|---|---|---|---|---|\n",
      sim::kWorldKinds.name(r.params.ours.rollout.world), r.params.seed, r.demos.size(),
      ex::to_string(r.params.demo.sensor) == "camera" ? "camera" : "simulator's ground truth",
      r.action.centres().size(),
      r.params.ours.rollout.handling == ex::Handling::welded ? "welded to the finger" : "a free box on the suction cup",
      r.params.ours.rollout.joints.size(), r.params.ours.rollout.steps);
  auto row = [&](const char* name, const ex::ExecuteResult& e) {
    if (e.evaluations == 0) return;
    md += fmt::format("| {} | {:.5f} | {:.1f} mm | {:.1f} mm | {:.1f} mm | {} | {:.1f} |\n", name, e.discrepancy,
                      1000 * e.rms_m.x(), 1000 * e.rms_m.y(), 1000 * e.rms_m.z(), e.evaluations, e.seconds);
  };
  row("ris: CMA-ES from the IK seed", r.ours);
  row("GA from the same seed", r.ga_same_start);
  row("thesis: GA from random genomes", r.thesis);
  md += fmt::format("\nThe IK seed alone: d {:.5f}, RMS x {:.1f}, y {:.1f}, z {:.1f} mm. Target: RMS within 20 mm on each axis.",
                    r.ours.ik_seed_discrepancy, 1000 * r.ours.ik_seed_rms_m.x(), 1000 * r.ours.ik_seed_rms_m.y(),
                    1000 * r.ours.ik_seed_rms_m.z());
  if (r.params.ours.rollout.handling == ex::Handling::welded && !r.params.ours.rollout.contacts)
    md += fmt::format(" Rollouts ran without contact dynamics; the winners replayed with them differ by at most {:.2f} mm "
                      "(ris) and {:.2f} mm (thesis), and the RMS above is of those replays.",
                      1000 * r.ours.contact_replay_difference_m, 1000 * r.thesis.contact_replay_difference_m);
  else
    md += " Rollouts ran with contact dynamics (the free box rests on and collides with the table).";
  md += "\n";
  if (r.params.compare)
    md += fmt::format("\nTo the same discrepancy ({:.5f}): CMA-ES {} rollouts in {:.1f} s, GA {} rollouts in {:.1f} s.\n",
                      r.race.threshold, r.race.cmaes_evaluations, r.race.cmaes_seconds, r.race.ga_evaluations, r.race.ga_seconds);
  if (r.recognition.total) md += recognition_markdown(r.recognition, r.params.demonstrations);
  md += "\n![Figure 6.1](fig6_1_generalization.png)\n\n![Figure 6.3](fig6_3_fitness.png)\n\n![Figure 7.12](fig7_12_execution.png)\n\n"
        "The winner replayed on the robot's camera: winner.avi. The eight actions: actions.json (`ris action recognize`).\n";
  folder.text("report.md", md);
  return folder.files();
}

}  // namespace ris::experiments
