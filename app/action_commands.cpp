// ris action: the Execution Core (CGDA, thesis 6.1). teach (generalize repetitions into a library), recognize
// (rank a demonstration against the library) and execute (evolve a joint trajectory that reproduces an action).
#include <filesystem>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "ris/core/config.h"
#include "modules.h"
#include "ris/core/error.h"
#include "ris/execution/action_library.h"
#include "ris/execution/demonstrations.h"
#include "ris/execution/execution.h"
#include "ris/experiments/plot.h"
#include "ris/experiments/report_files.h"
#include "ris/experiments/waxing.h"

namespace ris::app {

namespace {

namespace ex = ris::execution;

// Trajectories from JSON files ({"times": [...], "values": [[...], ...]}) or shown in the simulated world.
std::vector<ex::FeatureTrajectory> repetitions(const std::vector<std::string>& files, const std::string& shown, int count,
                                               std::uint64_t seed, const std::string& sensor, bool color,
                                               const std::string& world) {
  if (files.empty() == shown.empty())
    throw InputError("give the repetitions either as JSON files or with --demonstrate ACTION, exactly one of them");
  std::vector<ex::FeatureTrajectory> out;
  for (const auto& f : files) {
    try {
      out.push_back(ex::FeatureTrajectory::from_json(config::read_json_file(f)));
    } catch (const InputError& e) {
      throw InputError(fmt::format("'{}': {}", f, e.what()));
    }
  }
  if (!shown.empty()) {
    ex::DemoParams p;
    p.seed = seed;
    p.sensor = ex::parse_sensor(sensor);
    p.color_feature = color;
    p.world = sim::parse_world_kind(world);
    out = ex::demonstrate(shown, count, p);
  }
  return out;
}

// The defaults are a real robot's: the camera watches, in the realistic world (issue 15).
struct TeachCmd {
  std::string name, library = "actions.json", demonstrate, sensor = "camera", world = "realistic";
  std::vector<std::string> files, features;
  int count = 10;
  std::uint64_t seed = 1;
};

struct RecognizeCmd {
  std::string library = "actions.json", demonstrate, sensor = "camera", mode = "per-dimension", world = "realistic";
  std::vector<std::string> files;
  std::uint64_t seed = 1000;
  double window = 1.0;
  bool json = false;
};

struct ExecuteCmd {
  std::string name, library = "actions.json", optimizer = "cmaes", sensor = "camera", out = "out/execute", record,
      handling = "suction", world = "realistic", ik_start = "contact";
  int evaluations = 0, threads = 0;  // evaluations 0: kDefaultRollouts from the IK seed, kThesisRollouts from random
  std::uint64_t seed = 1;
  bool from_random = false, json = false;
};

// Rollout budgets of `ris action execute`: from the IK seed CMA-ES settles within ~200 rollouts (a camera rollout
// takes ~0.25 s here: under a minute); the thesis' GA from random genomes ran 3000.
constexpr int kDefaultRollouts = 200, kThesisRollouts = 3000;

void add_world_option(CLI::App* c, std::string& world, const char* what) {
  c->add_option("--world", world, std::string("The world ") + what + ": ideal or realistic (its camera calibrated first)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
}

void add_demo_options(CLI::App* c, std::string& demonstrate, int* count, std::uint64_t& seed, std::string& sensor) {
  c->add_option("--demonstrate", demonstrate, "Show the action in the simulated world instead: wax, wax_cw, push, push_left, lift, lift_low, place or paint");
  if (count) c->add_option("--count", *count, "Repetitions shown")->check(CLI::Range(1, 1000))->capture_default_str();
  c->add_option("--seed", seed, "Seed of the shown repetitions")->capture_default_str();
  c->add_option("--sensor", sensor, "How the robot watches: ground-truth or camera")
      ->check(CLI::IsMember({"ground-truth", "camera"}))
      ->capture_default_str();
}

}  // namespace

void register_action_commands(CLI::App& app) {
  CLI::App* action = app.add_subcommand("action", "Actions by their effects on objects (CGDA, thesis 6.1)");
  action->require_subcommand(1);

  auto t = std::make_shared<TeachCmd>();
  CLI::App* teach = action->add_subcommand("teach", "Generalize repetitions of an action and keep it in a library");
  teach->add_option("name", t->name, "The action's name")->required();
  teach->add_option("files", t->files, "Repetitions: JSON feature trajectories");
  teach->add_option("--library", t->library, "The library (JSON), created when missing")->capture_default_str();
  teach->add_option("--features", t->features, "Feature names of a new library (default x,y,z[,red])")->delimiter(',');
  add_demo_options(teach, t->demonstrate, &t->count, t->seed, t->sensor);
  add_world_option(teach, t->world, "the demonstrations are watched in");
  teach->callback([t, teach] {
    if (t->demonstrate.empty() && teach->count("--sensor"))
      throw InputError("ris action teach: --sensor applies to --demonstrate");
    if (teach->count("--world") && (t->demonstrate.empty() || t->sensor != "camera"))
      throw InputError("ris action teach: --world applies to demonstrations the camera watches (--demonstrate ACTION "
                       "--sensor camera)");
    // How the repetitions were measured: the library keeps one way, so execution measures the same point.
    ex::LibraryFile file(t->library, t->features, t->demonstrate.empty() ? "" : t->sensor);
    const auto reps = repetitions(t->files, t->demonstrate, t->count, t->seed, t->sensor,
                                  file.wants_color(!t->demonstrate.empty()), t->world);
    const ex::ActionLibrary& lib = file.teach(t->name, reps);
    const auto& g = lib.get(t->name);
    std::cout << fmt::format("'{}' taught from {} repetitions ({:.1f} s on average, {} intervals) into {} ({} actions: {})\n",
                             t->name, reps.size(), g.mean_duration_s(), g.centres().size(), t->library, lib.size(),
                             fmt::join(lib.names(), ", "));
  });

  auto r = std::make_shared<RecognizeCmd>();
  CLI::App* recognize = action->add_subcommand("recognize", "Rank the library's actions by discrepancy to a demonstration");
  recognize->add_option("files", r->files, "The demonstration: one JSON feature trajectory");
  recognize->add_option("--library", r->library, "The library (JSON)")->capture_default_str();
  recognize->add_option("--dtw", r->mode, "per-dimension (the thesis' Eq. 6.9) or joint")
      ->check(CLI::IsMember({"per-dimension", "joint"}))
      ->capture_default_str();
  recognize->add_option("--window", r->window, "Sakoe-Chiba band, a fraction of the sequence (1: none)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  recognize->add_flag("--json", r->json, "Print the ranking as JSON");
  add_demo_options(recognize, r->demonstrate, nullptr, r->seed, r->sensor);
  add_world_option(recognize, r->world, "the demonstration is watched in");
  recognize->callback([r, recognize] {
    if (r->files.size() > 1) throw InputError("ris action recognize: one demonstration at a time");
    const ex::ActionLibrary lib = ex::ActionLibrary::load(r->library);
    // Watch as the library was taught, unless told otherwise.
    const std::string sensor = lib.sensor_for(recognize->count("--sensor") ? std::optional(r->sensor) : std::nullopt, false);
    if (recognize->count("--world") && (r->demonstrate.empty() || sensor != "camera"))
      throw InputError("ris action recognize: --world applies to a demonstration the camera watches (--demonstrate "
                       "ACTION, with a camera-taught library or --sensor camera)");
    const auto query = repetitions(r->files, r->demonstrate, 1, r->seed, sensor, lib.has_color(), r->world).front();
    ex::RecognizeParams p;
    p.dtw.mode = r->mode == "joint" ? ex::DtwMode::joint : ex::DtwMode::per_dimension;
    p.dtw.window = r->window;
    const auto ranking = lib.recognize(query, p);
    if (r->json) {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& m : ranking) j.push_back({{"action", m.name}, {"discrepancy", m.discrepancy}});
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("recognized: {}\n", ranking.front().name);
    for (std::size_t i = 0; i < ranking.size(); ++i)
      std::cout << fmt::format("  {}. {:<12} d = {:.5f}\n", i + 1, ranking[i].name, ranking[i].discrepancy);
  });

  auto e = std::make_shared<ExecuteCmd>();
  CLI::App* execute = action->add_subcommand("execute", "Evolve a joint trajectory whose execution moves the held box as the action does");
  execute->add_option("name", e->name, "The action (its x, y, z)")->required();
  execute->add_option("--library", e->library, "The library (JSON)")->capture_default_str();
  execute->add_option("--optimizer", e->optimizer, "cmaes or ga (the thesis' steady-state GA)")
      ->check(CLI::IsMember({"cmaes", "ga"}))
      ->capture_default_str();
  execute->add_option("--evaluations", e->evaluations,
                      fmt::format("Rollout budget (default {} from the IK seed, {} with --from-random)", kDefaultRollouts,
                                  kThesisRollouts))
      ->check(CLI::Range(10, 1000000));
  execute->add_option("--sensor", e->sensor, "How rollouts are measured: ground-truth or camera")
      ->check(CLI::IsMember({"ground-truth", "camera"}))
      ->capture_default_str();
  execute->add_option("--handling", e->handling,
                      "How the arm moves the box: suction (held by the cup, can slip), pushed (a free box the finger "
                      "pushes), welded (a body of the finger, as earlier versions)")
      ->check(CLI::IsMember({"suction", "pushed", "welded"}))
      ->capture_default_str();
  add_world_option(execute, e->world, "the rollouts run in");
  execute->add_option("--ik-start", e->ik_start,
                      "Where the IK seed puts the fingertip: contact (on the box's top holding it, behind it pushing) or "
                      "path (on the box's path whatever the handling: the IK of the effect alone)")
      ->check(CLI::IsMember({"contact", "path"}))
      ->capture_default_str();
  execute->add_flag("--from-random", e->from_random, "Start from random genomes over the joint limits (the thesis) instead of the IK seed");
  execute->add_option("--threads", e->threads, "Parallel rollouts for the GA: 0 all cores, 1 none")->check(CLI::Range(0, 64));
  execute->add_option("--seed", e->seed, "Seed of the evolution")->capture_default_str();
  execute->add_option("--out", e->out, "Folder for the plots and the winner")->capture_default_str();
  execute->add_option("--record", e->record, "Record the winner's replay: a .mp4/.avi video or a folder of PNG frames");
  execute->add_flag("--json", e->json, "Print the result as JSON");
  execute->callback([e, execute] {
    const ex::ActionLibrary lib = ex::ActionLibrary::load(e->library);
    // Measure what the library's actions measured: the box's centre (ground truth) or the face the camera sees.
    e->sensor = lib.sensor_for(execute->count("--sensor") ? std::optional(e->sensor) : std::nullopt, true);
    const ex::Generalization target = lib.executable(e->name);
    // The thesis' search from random genomes, or ris' around the IK seed (as the waxing experiment).
    const evolution::Optimizer optimizer = evolution::parse_optimizer(e->optimizer);
    ex::ExecuteParams p = e->from_random ? ex::ExecuteParams::from_random(optimizer) : ex::ExecuteParams::ik_seeded(optimizer);
    p.max_evaluations = e->evaluations ? e->evaluations : e->from_random ? kThesisRollouts : kDefaultRollouts;
    p.ik_start = ex::kIkStarts.parse(e->ik_start, "--ik-start");
    p.rollout.sensor = ex::parse_sensor(e->sensor);
    p.rollout.handling = ex::parse_handling(e->handling);
    p.rollout.world = sim::parse_world_kind(e->world);
    p.rollout.world_seed = e->seed;
    p.seed = e->seed;
    p.threads = e->threads;
    auto last = std::chrono::steady_clock::now();
    const auto res = ex::execute_action(target, ex::demonstration_box(), p, [&](const evolution::GenerationLog& g) {
      if (!e->json && std::chrono::steady_clock::now() - last > std::chrono::seconds(3)) {
        last = std::chrono::steady_clock::now();
        std::cerr << fmt::format("execute: {} rollouts, best d {:.5f}\n", g.evaluations, g.best_fitness);
      }
    });
    experiments::ReportFolder folder(e->out);
    folder.image("execution.png", experiments::execution_figure(res, ""));
    experiments::Series fit{{}, {}, {200, 80, 0}, 2, e->optimizer};
    for (const auto& l : res.log) fit.x.push_back(double(l.evaluations)), fit.y.push_back(l.best_fitness);
    folder.image("fitness.png", experiments::line_plot({fit}, {"fitness through evolution", "rollouts", "d"}));
    folder.text("result.json", res.to_json().dump(2) + "\n");
    if (!e->record.empty()) ex::record_replay(res, p.rollout, target.mean_duration_s(), e->record);
    if (e->json) {
      std::cout << nlohmann::json{{"discrepancy", res.discrepancy}, {"rms_m", {res.rms_m.x(), res.rms_m.y(), res.rms_m.z()}},
                                  {"ik_seed_rms_m", {res.ik_seed_rms_m.x(), res.ik_seed_rms_m.y(), res.ik_seed_rms_m.z()}},
                                  {"evaluations", res.evaluations}, {"seconds", res.seconds}, {"grip", res.grip},
                                  {"out", e->out}}
                       .dump(2)
                << "\n";
      return;
    }
    std::cout << fmt::format("'{}' executed: d {:.5f} after {} rollouts in {:.1f} s (IK seed {:.5f}); RMS x {:.1f}, y {:.1f}, "
                             "z {:.1f} mm (IK seed {:.1f}, {:.1f}, {:.1f} mm)\nplots and the winner: {}/execution.png, "
                             "fitness.png, result.json\n",
                             e->name, res.discrepancy, res.evaluations, res.seconds, res.ik_seed_discrepancy, 1000 * res.rms_m.x(),
                             1000 * res.rms_m.y(), 1000 * res.rms_m.z(), 1000 * res.ik_seed_rms_m.x(),
                             1000 * res.ik_seed_rms_m.y(), 1000 * res.ik_seed_rms_m.z(), e->out);
    if (!res.grip.empty()) std::cout << fmt::format("warning: in the winner's replay {}\n", res.grip);
  });
}

}  // namespace ris::app

RIS_CLI_MODULE(ris::app::register_action_commands)
