// ris experiment spatial: the thesis' experiments.
#include <fmt/format.h>
#include <algorithm>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>

#include "common.h"
#include "modules.h"
#include "ris/core/error.h"
#include "ris/grounding/store.h"
#include "ris/experiments/drawing.h"
#include "ris/experiments/report.h"
#include "ris/experiments/imagination_loop.h"
#include "ris/experiments/report_files.h"
#include "ris/experiments/new_words.h"
#include "ris/experiments/speech_eval.h"
#include "ris/experiments/robot_drawing.h"
#include "ris/experiments/touch_layouts.h"
#include "ris/experiments/actions.h"
#include "ris/experiments/spatial.h"
#include "ris/experiments/spatial3d.h"
#include "ris/experiments/waxing.h"

namespace ris::app {

namespace {

struct SpatialCmd {
  std::uint64_t seed = 1;
  std::string seeds;  // "A-B" or "A,B,C"
  bool json = false;
  std::string out = "out/spatial";
  std::vector<std::string> predictors;
  std::string config_file;
};

struct DrawingCmd {
  std::uint64_t seed = 1;
  bool json = false;
  bool no_grid = false;
  int comparison_seeds = 3;
  std::string out = "out/drawing";
  std::vector<std::string> predictors;
  int threads = 1;
};

void register_drawing(CLI::App& experiment) {
  auto da = std::make_shared<DrawingCmd>();
  CLI::App* drawing = experiment.add_subcommand("drawing", "Thesis 7.2: imagine and draw objects never seen (Figure 7.2)");
  drawing->add_option("--seed", da->seed, "Seed of the dataset")->capture_default_str();
  drawing->add_option("--out", da->out, "Folder of the report, figures, mental models and drawing.db")->capture_default_str();
  drawing->add_option("--predictors", da->predictors, "Predictors to compare (default: basic, contextual)")->delimiter(',');
  drawing->add_flag("--no-grid", da->no_grid, "Skip the grid of every valid 2-word query");
  drawing->add_option("--comparison-seeds", da->comparison_seeds, "Seeds of the GA vs CMA-ES table (0 skips it)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  drawing->add_option("--threads", da->threads, "Fitness evaluations in parallel: 1 (default) or 0 for all cores")
      ->check(CLI::Range(0, 1));
  drawing->add_flag("--json", da->json, "Print a JSON summary");
  drawing->callback([da] {
    experiments::DrawingParams params;
    params.seed = da->seed;
    if (!da->predictors.empty()) params.predictors = da->predictors;
    params.grid = !da->no_grid;
    params.comparison_seeds = da->comparison_seeds;
    params.reconstruction.threads = da->threads;
    const experiments::DrawingResult result =
        experiments::run_drawing(params, [](const std::string& line) { std::cerr << "drawing: " << line << "\n"; });
    const auto files = experiments::write_drawing_report(result, da->out);
    if (da->json) {
      nlohmann::json j = experiments::drawing_summary_json(result);
      j["report"] = (std::filesystem::path(da->out) / "report.md").string();
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("{:<12} {:<16} {:>10} {:>9} {:>8}\n", "predictor", "query", "mean error", "in region", "bounded");
    for (const auto& q : result.thesis_queries) {
      std::string words;
      for (const auto& w : q.words) words += (words.empty() ? "" : " ") + w;
      std::cout << fmt::format("{:<12} {:<16} {:>10.4f} {:>9} {:>8}\n", q.predictor, words, q.result.mean_error,
                               q.in_region ? "yes" : "no", q.bounded ? "yes" : "no");
    }
    std::cout << fmt::format("\nReport and figures: {}/report.md ({} files, {:.1f} s)\n", da->out, files.size(), result.seconds);
    std::cout << fmt::format("Taught knowledge: {0}/drawing.db, e.g. ris imagine --db {0}/drawing.db top blue -o blue.png\n",
                             da->out);
  });
}

struct Spatial3dCmd {
  std::uint64_t seed = 1;
  std::string seeds;
  std::string out = "out/spatial3d";
  std::vector<std::string> predictors;
  std::string config_file;
  std::string world = "realistic";
  bool json = false;
};

void register_spatial3d(CLI::App& experiment) {
  auto a = std::make_shared<Spatial3dCmd>();
  CLI::App* c = experiment.add_subcommand("spatial3d", "Spatial language in 3D (thesis 7.3.2): show a marker, then point "
                                                       "where the words say, in the simulated world");
  c->add_option("--seed", a->seed, "Seed of the marker positions and coin flips")->capture_default_str();
  c->add_option("--seeds", a->seeds, "Run several seeds (A-B or A,B,C); the report shows the first");
  c->add_option("--out", a->out, "Folder for report.md, the figures (PNG) and spatial3d.db")->capture_default_str();
  c->add_option("--predictors", a->predictors, "Predictors to run (default: all)")->delimiter(',');
  c->add_option("--config", a->config_file, "JSON predictor parameters; default: the spatial experiment's documented values");
  c->add_option("--world", a->world, "ideal or realistic (the camera calibrated hand-eye first)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  c->add_flag("--json", a->json, "Print a JSON summary");
  c->callback([a, c] {
    if (c->count("--seed") && !a->seeds.empty()) throw InputError("ris experiment spatial3d: give --seed or --seeds, not both");
    experiments::Spatial3dParams params;
    params.seed = a->seed;
    params.world = a->world;
    params.config = read_predictor_config(a->config_file, params.config);
    if (!a->predictors.empty()) params.predictors = a->predictors;
    params.validate();
    const std::vector<std::uint64_t> seeds = a->seeds.empty() ? std::vector<std::uint64_t>{a->seed} : parse_seeds(a->seeds);
    experiments::Spatial3dResult first;
    const auto sweep = experiments::run_spatial3d_sweep(params, seeds, [](std::size_t done, std::size_t total) {
      std::cerr << fmt::format("spatial3d: seed {}/{} done\n", done, total);
    }, &first);
    const auto files = experiments::write_spatial3d_report(first, &sweep, a->out);
    const std::filesystem::path db = std::filesystem::path(a->out) / "spatial3d.db";
    grounding::remove_store(db);
    grounding::Store(db).append(first.cloud);
    if (a->json) {
      nlohmann::json j = sweep.to_json();
      j["report"] = (std::filesystem::path(a->out) / "report.md").string();
      j["perception_rms_m"] = first.perception_rms_m;
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << sweep.to_markdown();
    std::cout << fmt::format("\nPerception (B - G and depth): {:.1f} mm RMS from the marker's centre.\n", 1000 * first.perception_rms_m);
    std::cout << fmt::format("Report and figures: {}/report.md ({} files, {:.1f} s); taught knowledge: {}\n", a->out,
                             files.size(), sweep.seconds, db.string());
  });
}

struct RobotDrawingCmd {
  std::uint64_t seed = 1;
  std::string out = "out/robot_drawing";
  std::string predictor = "contextual";
  std::string world = "realistic";
  bool json = false;
};

void register_robot_drawing(CLI::App& experiment) {
  auto a = std::make_shared<RobotDrawingCmd>();
  CLI::App* c = experiment.add_subcommand("robot-drawing", "Thesis 7.2 in the simulated world: the arm draws the four "
                                                           "mental models of Figure 7.2");
  c->add_option("--seed", a->seed, "Seed of the dataset and the imagination")->capture_default_str();
  c->add_option("--predictor", a->predictor, "Who imagines")->capture_default_str();
  c->add_option("--out", a->out, "Folder for report.md and the figures (PNG)")->capture_default_str();
  c->add_option("--world", a->world, "ideal or realistic (the arm calibrated hand-eye first)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  c->add_flag("--json", a->json, "Print a JSON summary");
  c->callback([a] {
    experiments::RobotDrawingParams params;
    params.world = a->world;
    params.drawing.seed = a->seed;
    params.drawing.reconstruction.seed = a->seed;
    params.predictor = a->predictor;
    const auto r = experiments::run_robot_drawing(params, [](const std::string& line) { std::cerr << "robot-drawing: " << line << "\n"; });
    const auto files = experiments::write_robot_drawing_report(r, a->out);
    if (a->json) {
      nlohmann::json j = r.to_json();
      j["report"] = (std::filesystem::path(a->out) / "report.md").string();
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("{:<14} {:>22} {:>22} {:>22}\n", "query", "aspect (mental/drawn)", "rectangularity", "solidity");
    for (const auto& q : r.queries)
      std::cout << fmt::format("{:<14} {:>13.3f} / {:<6.3f} {:>13.3f} / {:<6.3f} {:>13.3f} / {:<6.3f} {}\n",
                               q.words[0] + " " + q.words[1], q.mental_shape[0], q.drawn_shape[0], q.mental_shape[1],
                               q.drawn_shape[1], q.mental_shape[2], q.drawn_shape[2], q.within ? "within" : "OUTSIDE");
    std::cout << fmt::format("{} of {} within {:.0f} %. Report and figures: {}/report.md ({} files, {:.1f} s)\n", r.within(),
                             r.queries.size(), 100 * params.tolerance, a->out, files.size(), r.seconds);
  });
}

struct ImaginationLoopCmd {
  std::uint64_t seed = 1;
  std::string out = "out/imagination_loop";
  std::string world = "realistic";
  std::string outline = "spline";
  std::vector<std::string> tokens;
  bool json = false;
};

void register_imagination_loop(CLI::App& experiment) {
  auto a = std::make_shared<ImaginationLoopCmd>();
  CLI::App* c = experiment.add_subcommand(
      "imagination-loop", "Each Token Test token left out of training in turn: imagined, drawn by the arm, seen by the "
                          "camera and ranked against the 20 descriptions");
  c->add_option("--seed", a->seed, "Seed of the layout, the training and the imagination")->capture_default_str();
  c->add_option("--world", a->world, "ideal or realistic (the arm calibrated hand-eye first)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  c->add_option("--outline", a->outline, "The mental image's outline: spline (ris) or polygon (the thesis)")
      ->check(CLI::IsMember({"spline", "polygon"}))
      ->capture_default_str();
  c->add_option("--token", a->tokens, "Leave out only these tokens (sim names, e.g. black_small_disc); default all 20");
  c->add_option("--out", a->out, "Folder for report.md, imagination_loop.png and the knowledge store")->capture_default_str();
  c->add_flag("--json", a->json, "Print a JSON summary");
  c->callback([a] {
    experiments::ImaginationLoopParams params;
    params.seed = a->seed;
    params.world = a->world;
    params.left_out = a->tokens;
    params.robot.imagination.seed = a->seed;
    params.robot.imagination.outline = reconstruction::kOutlines.parse(a->outline, "outline");
    std::filesystem::create_directories(a->out);
    const auto r = experiments::run_imagination_loop(params, std::filesystem::path(a->out) / "knowledge.db",
                                                     [](const std::string& line) { std::cerr << "imagination-loop: " << line << "\n"; });
    const auto files = experiments::write_imagination_loop_report(r, a->out);
    if (a->json) {
      nlohmann::json j = r.to_json();
      j["report"] = (std::filesystem::path(a->out) / "report.md").string();
      std::cout << j.dump(2) << "\n";
      return;
    }
    for (const auto& t : r.tokens)
      std::cout << fmt::format("{:<20} rank {:>2}  circularity {:.3f}  first: {}\n", t.token, t.rank, t.circularity,
                               t.ranking.empty() ? "(not seen)" : t.ranking.front().first);
    std::cout << fmt::format("own description first for {} of {}; lowest circularity of a circle {:.3f}. Report: {}/report.md "
                             "({} files, {:.0f} s)\n",
                             r.ranked_first(), r.tokens.size(), r.lowest_circle_circularity(), a->out, files.size(), r.seconds);
  });
}

struct TouchLayoutsCmd {
  std::uint64_t seed = 1;
  std::string seeds;
  std::string world = "realistic";
  std::string predictor = "contextual";
  int teach = 5, ask = 5;
  std::string out = "out/touch_layouts";
  bool json = false;
};

void register_touch_layouts(CLI::App& experiment) {
  auto a = std::make_shared<TouchLayoutsCmd>();
  CLI::App* c = experiment.add_subcommand(
      "touch-layouts", "Teach every token of some random layouts from the camera, then touch every token of other "
                       "layouts by its words");
  c->add_option("--seed", a->seed, "Seed of the layouts, views and worlds")->capture_default_str();
  c->add_option("--seeds", a->seeds, "Run these seeds (e.g. 1-10) and print each and the total");
  c->add_option("--world", a->world, "ideal or realistic")->check(CLI::IsMember({"ideal", "realistic"}))->capture_default_str();
  c->add_option("--predictor", a->predictor, "Who predicts what the words describe")->capture_default_str();
  c->add_option("--teach", a->teach, "Layouts taught")->capture_default_str();
  c->add_option("--ask", a->ask, "Other layouts asked")->capture_default_str();
  c->add_option("--out", a->out, "Folder for report.md and the store")->capture_default_str();
  c->add_flag("--json", a->json, "Print a JSON summary");
  c->callback([a] {
    std::vector<std::uint64_t> seeds = a->seeds.empty() ? std::vector<std::uint64_t>{a->seed} : parse_seeds(a->seeds);
    int right = 0, asked = 0;
    nlohmann::json all = nlohmann::json::array();
    for (const std::uint64_t seed : seeds) {
      experiments::TouchLayoutsParams p;
      p.seed = seed;
      p.world = a->world;
      p.predictor = a->predictor;
      p.teach_layouts = a->teach;
      p.ask_layouts = a->ask;
      const std::filesystem::path out = seeds.size() == 1 ? std::filesystem::path(a->out)
                                                          : std::filesystem::path(a->out) / fmt::format("seed_{}", seed);
      const auto r = experiments::run_touch_layouts(
          p, out, [&](const std::string& line) { std::cerr << "touch-layouts (seed " << seed << "): " << line << "\n"; });
      experiments::write_touch_layouts_report(r, out);
      right += r.right();
      asked += int(r.answers.size());
      nlohmann::json j = r.to_json();
      j.erase("answers");
      j["report"] = (out / "report.md").string();
      all.push_back(j);
      if (!a->json)
        std::cout << fmt::format("seed {}: {}/{} right ({} world, {:.0f} s); {}\n", seed, r.right(), r.answers.size(),
                                 a->world, r.seconds, (out / "report.md").string())
                  << std::flush;
    }
    if (a->json) std::cout << nlohmann::json{{"runs", all}, {"right", right}, {"asked", asked}}.dump(2) << "\n";
    else if (seeds.size() > 1)
      std::cout << fmt::format("total: {}/{} right ({:.1f} %)\n", right, asked, asked ? 100.0 * right / asked : 0.0);
  });
}

struct ActionsCmd {
  std::uint64_t seed = 1;
  std::string world = "realistic", sensor = "camera", out = "out/actions";
  std::vector<std::string> executed = {"wax", "push", "lift", "place"};
  int evaluations = 200, demonstrations = 10;
  double window = 0.03;
  std::string dtw = "rms";
  int path_evaluations = 1000;
  bool no_recognition = false, json = false;
};

void register_actions(CLI::App& experiment) {
  auto a = std::make_shared<ActionsCmd>();
  CLI::App* c = experiment.add_subcommand(
      "actions", "Watch a person wax, push, lift and place a box, execute each with the arm (suction cup, or pushing a "
                 "free box), and recognize eight actions in near twins");
  c->add_option("--seed", a->seed, "Seed of the demonstrations, the worlds and the searches")->capture_default_str();
  c->add_option("--world", a->world, "ideal or realistic")->check(CLI::IsMember({"ideal", "realistic"}))->capture_default_str();
  c->add_option("--sensor", a->sensor, "How demonstrations and rollouts are watched: camera or ground-truth")
      ->check(CLI::IsMember({"camera", "ground-truth"}))
      ->capture_default_str();
  c->add_option("--execute", a->executed, "The actions executed")->delimiter(',')->capture_default_str();
  c->add_option("--evaluations", a->evaluations, "Rollouts per search")->capture_default_str();
  c->add_option("--demonstrations", a->demonstrations, "Repetitions shown of each action")->capture_default_str();
  c->add_option("--window", a->window, "The searches' DTW band, a fraction of the sequence (1: none, the thesis)")
      ->capture_default_str();
  c->add_option("--dtw", a->dtw,
                "The searches' discrepancy: per-dimension DTW (the thesis' Eq. 6.9), joint DTW (one path for x, y, z) or "
                "rms (no warping: the time-normalized RMS the figures report)")
      ->check(CLI::IsMember({"joint", "per-dimension", "rms"}))
      ->capture_default_str();
  c->add_option("--path-evaluations", a->path_evaluations,
                "Rollouts of each push's second search, from the IK of the effect alone (the finger on the box's path, "
                "sliding over it: the search finds the pushing); 0 skips it")
      ->capture_default_str();
  c->add_flag("--no-recognition", a->no_recognition, "Skip the leave-one-out recognition");
  c->add_option("--out", a->out, "Folder for report.md, the figures and actions.json")->capture_default_str();
  c->add_flag("--json", a->json, "Print the result as JSON");
  c->callback([a] {
    experiments::ActionsParams p;
    p.seed = a->seed;
    p.world = a->world;
    p.sensor = execution::parse_sensor(a->sensor);
    p.executed = a->executed;
    p.evaluations = a->evaluations;
    p.demonstrations = a->demonstrations;
    p.dtw_window = a->window;
    p.dtw_mode = execution::kDtwModes.parse(a->dtw, "--dtw");
    p.path_evaluations = a->path_evaluations;
    p.recognition = !a->no_recognition;
    const auto r = experiments::run_actions(p, [&](const std::string& line) { std::cerr << "actions: " << line << "\n"; });
    const auto files = experiments::write_actions_report(r, a->out);
    if (a->json) {
      std::cout << r.to_json().dump(2) << "\n";
      return;
    }
    for (const auto& e : r.executions)
      std::cout << fmt::format("{:<19} RMS x {:5.1f}  y {:5.1f}  z {:5.1f} mm   (IK start {:5.1f} {:5.1f} {:5.1f} mm)\n", e.label(),
                               1000 * e.result.rms_m.x(), 1000 * e.result.rms_m.y(), 1000 * e.result.rms_m.z(),
                               1000 * e.result.ik_seed_rms_m.x(), 1000 * e.result.ik_seed_rms_m.y(),
                               1000 * e.result.ik_seed_rms_m.z());
    if (r.recognition.total)
      std::cout << fmt::format("recognition (leave-one-out, {} actions): {}/{}\n", r.recognition.actions.size(),
                               r.recognition.right, r.recognition.total);
    std::cout << fmt::format("Report and figures: {}/report.md ({} files, {:.0f} s)\n", a->out, files.size(), r.seconds);
  });
}

// The thesis' experiment, in the realistic world and watched by the camera by default (issue 15). A camera rollout
// takes ~0.25 s here, so its default budget is a tenth of the thesis' 3000 (about 8 min in all, the recognition's
// 80 watched demonstrations included).
constexpr int kWaxingGroundTruthRollouts = 3000, kWaxingCameraRollouts = 300;

struct WaxingCmd {
  std::uint64_t seed = 1;
  std::string out = "out/waxing";
  std::string sensor = "camera", world = "realistic";
  int evaluations = 0;  // 0: by sensor, kWaxingGroundTruthRollouts or kWaxingCameraRollouts
  bool no_compare = false, json = false;
};

void register_waxing(CLI::App& experiment) {
  auto a = std::make_shared<WaxingCmd>();
  CLI::App* c = experiment.add_subcommand("waxing", "Thesis 7.4: learn waxing from ten demonstrations, execute it with the arm; "
                                                    "and recognize eight actions");
  c->add_option("--seed", a->seed, "Seed of the demonstrations and the evolutions")->capture_default_str();
  c->add_option("--out", a->out, "Folder for report.md, the figures, actions.json and winner.avi")->capture_default_str();
  c->add_option("--sensor", a->sensor,
                 "How the robot watches the demonstrations and its rollouts: ground-truth or camera")
      ->check(CLI::IsMember({"ground-truth", "camera"}))
      ->capture_default_str();
  c->add_option("--world", a->world, "ideal or realistic (the camera and the arm calibrated hand-eye first)")
      ->check(CLI::IsMember({"ideal", "realistic"}))
      ->capture_default_str();
  c->add_option("--evaluations", a->evaluations,
                fmt::format("Rollout budget of each search (default {} with the camera, {} with the ground truth)",
                            kWaxingCameraRollouts, kWaxingGroundTruthRollouts))
      ->check(CLI::Range(20, 1000000));
  c->add_flag("--no-compare", a->no_compare, "Skip the GA run on ris' problem (the GA vs CMA-ES comparison)");
  c->add_flag("--json", a->json, "Print a JSON summary");
  c->callback([a] {
    experiments::WaxingParams params;
    params.seed = a->seed;
    // The robot watches the demonstrations and its own rollouts with the same sensor, so both measure the same
    // point of the box (the camera sees its top face, the ground truth is its centre).
    params.demo.sensor = params.ours.rollout.sensor = params.thesis.rollout.sensor = execution::parse_sensor(a->sensor);
    params.demo.world = params.ours.rollout.world = params.thesis.rollout.world = sim::parse_world_kind(a->world);
    params.ours.max_evaluations = params.thesis.max_evaluations =
        a->evaluations                   ? a->evaluations
        : a->sensor == "camera" ? kWaxingCameraRollouts
                                         : kWaxingGroundTruthRollouts;
    params.compare = !a->no_compare;
    const auto r = experiments::run_waxing(params, [](const std::string& line) { std::cerr << "waxing: " << line << "\n"; });
    const auto files = experiments::write_waxing_report(r, a->out);
    if (a->json) {
      nlohmann::json j = r.to_json();
      j["report"] = (std::filesystem::path(a->out) / "report.md").string();
      std::cout << j.dump(2) << "\n";
      return;
    }
    auto line = [](const char* name, const execution::ExecuteResult& e) {
      if (e.evaluations == 0) return;
      std::cout << fmt::format("{:<34} d {:.5f}  RMS x {:5.1f}  y {:5.1f}  z {:5.1f} mm  {:>5} rollouts {:6.1f} s\n", name, e.discrepancy,
                               1000 * e.rms_m.x(), 1000 * e.rms_m.y(), 1000 * e.rms_m.z(), e.evaluations, e.seconds);
    };
    line("ris: CMA-ES from the IK seed", r.ours);
    line("GA from the same seed", r.ga_same_start);
    line("thesis: GA from random genomes", r.thesis);
    if (params.compare)
      std::cout << fmt::format("to d {:.5f}: CMA-ES {} rollouts / {:.1f} s, GA {} rollouts / {:.1f} s\n", r.race.threshold,
                               r.race.cmaes_evaluations, r.race.cmaes_seconds, r.race.ga_evaluations, r.race.ga_seconds);
    std::cout << fmt::format("recognition (leave-one-out, {} actions): {}/{}\n", r.recognition.actions.size(), r.recognition.right, r.recognition.total);
    std::cout << fmt::format("Report and figures: {}/report.md ({} files, {:.1f} s)\n", a->out, files.size(), r.seconds);
  });
}

struct SpeechCmd {
  std::vector<std::string> voices;
  std::string grammar = "full";
  int items = experiments::SpeechEvalParams{}.items;
  speech::RecognizerParams recognizer;
  dialogue::NewWordParams new_words;
  std::string out = "out/speech";
  std::string recordings;
  std::vector<std::string> noises;
  std::vector<double> snrs;
  std::vector<double> garbage_sweep;
  experiments::EnrollmentParams enrollment;
  bool cross_check_sweep = false;
  bool json = false;
};

void register_speech(CLI::App& experiment) {
  auto a = std::make_shared<SpeechCmd>();
  CLI::App* c = experiment.add_subcommand(
      "speech", "Hearing per voice: the Token Test's utterances said by espeak-ng, flite and festival voices, "
                "recognized by the robot's grammar; word error rate per voice");
  c->add_option("--voice", a->voices, "A voice, NAME or NAME@WPM, repeated for several (default: ten, "
                                      "experiments::held_out_voices)");
  c->add_option("--grammar", a->grammar, "full (ris listen's) or test (only the test's words)")
      ->check(CLI::IsMember({"full", "test"}))
      ->capture_default_str();
  c->add_option("--items", a->items, "Items 1..N of the Token Test")->check(CLI::Range(1, 36))->capture_default_str();
  c->add_option("--lw", a->recognizer.language_weight, "The decoder's language weight")->capture_default_str();
  c->add_option("--wip", a->recognizer.word_insertion_penalty, "The decoder's word insertion penalty")->capture_default_str();
  c->add_option("--beam", a->recognizer.beam, "The search's beam (PocketSphinx's -beam)")->capture_default_str();
  c->add_option("--word-beam", a->recognizer.word_beam, "The search's word beam (-wbeam)")->capture_default_str();
  c->add_option("--max-hmms", a->recognizer.max_hmms_per_frame, "At most this many HMMs a frame (-maxhmmpf; -1: no limit)")
      ->capture_default_str();
  c->add_option("--top-n", a->recognizer.top_n, "Gaussians scored per codebook (-topn)")->capture_default_str();
  c->add_option("--vtln", a->recognizer.vtln_warp, "Warp the frequency axis by this factor (1: none)")->capture_default_str();
  c->add_option("--acoustic-model", a->recognizer.model_dir, "The acoustic model's folder (PocketSphinx's -hmm; ris enroll's)");
  c->add_option("--enroll", a->enrollment.prompts, "Each voice first reads this many prompts and is heard by a model adapted to it (0: none)")
      ->check(CLI::Range(0, 10000));
  c->add_option("--enroll-words", a->enrollment.words, "The prompts' words: commands (the robot's words) or other (none the test says)")
      ->check(CLI::IsMember({"commands", "other"}));
  c->add_option("--adaptation", a->enrollment.adaptation.method, "How the model is adapted: map or mllr")
      ->check(CLI::IsMember({"map", "mllr"}));
  c->add_flag("!--keep-noise", a->recognizer.remove_noise, "Leave PocketSphinx's noise removal off");
  c->add_option("--garbage", a->recognizer.garbage_probability,
                "The garbage model's probability per phone (0: none); audio it fits better than a command is rejected")
      ->capture_default_str();
  c->add_flag("--denoise", a->recognizer.denoise.enabled, "ris' speech enhancement (a Wiener filter) before PocketSphinx");
  c->add_flag("--cross-check", a->recognizer.cross_check,
              "Reject what three front ends (as set, enhancement switched, noise removal switched) do not hear alike");
  c->add_option("--background-db", a->recognizer.background_db,
                "Reject an utterance whose last word is this many dB below its loudest: background speech (0: off)")
      ->capture_default_str();
  c->add_flag("--cross-check-sweep", a->cross_check_sweep,
              "Also decode everything with the cross-check switched the other way, at each garbage probability");
  c->add_option("--noise-quantile", a->recognizer.denoise.noise_quantile, "The enhancement's noise estimate: this quantile")
      ->capture_default_str();
  c->add_option("--gain-floor", a->recognizer.denoise.gain_floor, "The enhancement's lowest gain")->capture_default_str();
  c->add_flag("!--no-new-words", a->new_words.enabled, "Leave the new-word path off (ris listen --no-new-words)");
  c->add_option("--new-word-penalty", a->new_words.penalty, "Each new word's prior multiplied by this")
      ->check(CLI::Range(1e-12, 1.0))
      ->capture_default_str();
  c->add_option("--garbage-sweep", a->garbage_sweep,
                "Also decode everything again with each of these garbage probabilities: the rejection curve");
  c->add_option("--out", a->out, "Folder of report.md and speech.json")->capture_default_str();
  c->add_option("--recordings", a->recordings, "Instead of the voices: recorded speech with its grammar and "
                                               "transcripts, e.g. /usr/share/pocketsphinx/test/data/cards");
  c->add_option("--noise", a->noises, "Also in noise: white, babble (repeat for both)")
      ->check(CLI::IsMember({"white", "babble"}));
  c->add_option("--snr", a->snrs, "Signal-to-noise ratios of the noise [dB] (default 20, 10, 5)");
  c->add_flag("--json", a->json, "Print the JSON result");
  c->callback([a] {
    if (!a->recordings.empty()) {
      const experiments::RecordedScore r = experiments::recognize_recordings(a->recordings, a->recognizer);
      std::string md = fmt::format("# Recorded speech: {}\n\nWER {:.2f} % ({} of {} words, {} recordings)\n\n| said | heard |\n|---|---|\n",
                                   r.corpus, 100.0 * r.wer(), r.word_errors, r.words, r.utterances);
      for (const auto& [said, heard] : r.heard) md += fmt::format("| {} | {} |\n", said, heard);
      experiments::ReportFolder out(a->out);
      out.text("recordings.md", md);
      std::cout << md;
      return;
    }
    experiments::SpeechEvalParams p;
    if (!a->voices.empty()) {
      p.voices.clear();
      for (const auto& v : a->voices) p.voices.push_back(speech::Voice::parse(v));
    }
    p.grammar = a->grammar;
    p.items = a->items;
    p.noises = a->noises;
    if (!a->snrs.empty()) p.snrs_db = a->snrs;
    p.recognizer = a->recognizer;
    p.new_words = a->new_words;
    if (!a->garbage_sweep.empty()) p.garbage_sweep = a->garbage_sweep;
    p.cross_check_sweep = a->cross_check_sweep;
    p.enrollment = a->enrollment;
    p.enrollment.adaptation.base_model = a->recognizer.model_dir;  // --acoustic-model is what enrollment adapts
    const experiments::SpeechEvalResult r =
        experiments::run_speech_eval(p, [](const std::string& line) { std::cerr << line << "\n"; });
    experiments::ReportFolder out(a->out);
    const bool curve = r.rejection_curve().size() > 1;
    out.text("report.md", "# Hearing per voice\n\n" + r.to_markdown() +
                              (curve ? "\n![The rejection curve](rejection.png)\n" : ""));
    out.text("speech.json", r.to_json().dump(2) + "\n");
    if (curve) out.image("rejection.png", r.rejection_figure());
    if (a->json) {
      std::cout << r.to_json().dump(2) << "\n";
      return;
    }
    std::cout << r.to_markdown() << fmt::format("\nReport: {}/report.md ({:.1f} s)\n", a->out, r.seconds);
  });
}

struct NewWordsCmd {
  std::vector<std::string> voices, words;
  experiments::NewWordsParams params;
  std::string out = "out/new_words";
  bool json = false;
};

void register_new_words(CLI::App& experiment) {
  auto a = std::make_shared<NewWordsCmd>();
  CLI::App* c = experiment.add_subcommand(
      "new-words", "New words by voice: a person teaches each of the 60 published words (\"this is a crimson one\"), "
                   "answers the robot's questions, says the word alone and spells it when asked; then commands with them");
  c->add_option("--voice", a->voices, "A voice, NAME or NAME@WPM, repeated for several (default: ten, "
                                      "experiments::held_out_voices)");
  c->add_option("--word", a->words, "A word to teach, repeated (default: the 60 published)");
  c->add_option("--proposals", a->params.session.new_words.proposals, "Sentences proposed from the teaching as first heard")
      ->check(CLI::Range(1, 10))
      ->capture_default_str();
  c->add_option("--repeat-proposals", a->params.session.new_words.repeat_proposals,
                "Sentences proposed after the person says the new word alone (0: ask to spell at once)")
      ->check(CLI::Range(0, 10))
      ->capture_default_str();
  c->add_flag("!--no-frequent-adjectives", a->params.session.new_words.frequent_adjectives,
             "Offer only the domain's words in a teaching, not English's frequent adjectives too");
  c->add_option("--frequent-words", a->params.session.new_words.frequent_words,
                "English's most frequent words a word said alone may be, beside the domain's")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  c->add_option("--prior-exponent", a->params.session.new_words.prior.exponent,
                "The new words' prior: their unigram share to this power (0: all alike)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--penalty", a->params.session.new_words.penalty, "Each new word's prior multiplied by this")
      ->check(CLI::Range(1e-12, 1.0))
      ->capture_default_str();
  c->add_option("--enroll", a->params.enrollment.prompts, "Each voice first reads this many prompts of the robot's words "
                                                        "(never a word taught) and is heard by its adapted model (0: none)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  c->add_option("--enroll-other-share", a->params.enrollment.other_share,
                "The share of the prompts' descriptions that hold a word of the domain")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--out", a->out, "Folder of report.md, new_words.json and new_words.png")->capture_default_str();
  c->add_flag("--json", a->json, "Print the JSON result");
  c->callback([a] {
    experiments::NewWordsParams p = a->params;
    for (const auto& v : a->voices) p.voices.push_back(speech::Voice::parse(v));
    if (!a->words.empty()) p.words = a->words;
    const experiments::NewWordsResult r =
        experiments::run_new_words(p, [](const std::string& line) { std::cerr << line << "\n"; });
    experiments::ReportFolder out(a->out);
    out.text("report.md", "# New words by voice\n\n" + r.to_markdown() + "\n![Learned per voice](new_words.png)\n");
    out.text("new_words.json", r.to_json().dump(2) + "\n");
    out.image("new_words.png", r.figure());
    if (a->json) {
      std::cout << r.to_json().dump(2) << "\n";
      return;
    }
    std::cout << r.to_markdown() << fmt::format("\nReport: {}/report.md ({:.1f} s)\n", a->out, r.seconds);
  });
}

}  // namespace

void register_experiment_commands(CLI::App& app) {
  CLI::App* experiment = app.add_subcommand("experiment", "Run one of the thesis' experiments");
  experiment->require_subcommand(1);
  register_drawing(*experiment);
  register_spatial3d(*experiment);
  register_robot_drawing(*experiment);
  register_imagination_loop(*experiment);
  register_touch_layouts(*experiment);
  register_actions(*experiment);
  register_waxing(*experiment);
  register_speech(*experiment);
  register_new_words(*experiment);

  auto sa = std::make_shared<SpatialCmd>();
  CLI::App* spatial = experiment->add_subcommand("spatial", "Spatial language, synthetic test (thesis 7.3.1)");
  spatial->add_option("--seed", sa->seed, "Seed of the generated images and coin flips")->capture_default_str();
  spatial->add_option("--seeds", sa->seeds, "Run several seeds (A-B or A,B,C) and report the cell scores' summary");
  spatial->add_flag("--json", sa->json, "Print one JSON summary object instead of the tables");
  spatial->add_option("--out", sa->out, "Folder for report.md and the figures (PNG)")->capture_default_str();
  spatial->add_option("--predictors", sa->predictors, "Predictors to run (default: all)");
  spatial->add_option("--config", sa->config_file,
                      "JSON predictor parameters; default: the values documented for this experiment");
  spatial->callback([sa] {
    experiments::SpatialParams params;
    params.seed = sa->seed;
    params.config = read_predictor_config(sa->config_file, params.config);
    if (!sa->predictors.empty()) params.predictors = sa->predictors;
    if (!sa->seeds.empty()) {
      const auto seeds = parse_seeds(sa->seeds);
      const auto sweep = experiments::run_spatial_sweep(params, seeds, [&](std::size_t done, std::size_t total) {
        std::cerr << fmt::format("\rspatial: seed {}/{}", done, total) << (done == total ? "\n" : "") << std::flush;
      });
      if (sa->json) {
        std::cout << sweep.to_json().dump(2) << "\n";
      } else {
        std::cout << sweep.to_markdown();
      }
      return;
    }
    const experiments::SpatialResult result = experiments::run_spatial(params);
    const auto files = experiments::write_spatial_report(result, sa->out);
    // What the robot was taught, kept in knowledge stores that `ris predict --db` can query afterwards.
    for (const auto& [name, cloud] : {std::pair{"two_word.db", &result.two_word_cloud},
                                      std::pair{"possessive.db", &result.possessive_cloud}}) {
      const std::filesystem::path db = std::filesystem::path(sa->out) / name;
      grounding::remove_store(db);
      grounding::Store(db).append(*cloud);
    }
    if (sa->json) {
      nlohmann::json j = result.to_json();
      j["report"] = (std::filesystem::path(sa->out) / "report.md").string();
      std::cout << j.dump(2) << "\n";
      return;
    }
    for (std::size_t i = 0; i < result.two_word.size(); ++i) {
      for (const auto* v : {&result.two_word[i], &result.possessive[i]}) {
        for (const auto& t : v->tables) {
          std::cout << fmt::format("\n{} predictor, {} queries: predicted (x, y) [px]\n", v->predictor,
                                   t.possessive.empty() ? "word-word" : t.possessive + "-word-word")
                    << experiments::format_prediction_table(t);
          if (!v->possessive) std::cout << "RSS (x, y) against the test set:\n" << experiments::format_rss_table(t);
        }
      }
    }
    std::cout << "\n" << experiments::format_cell_scores(result);
    std::cout << fmt::format("\nReport and figures: {}/report.md ({} files, {:.2f} s)\n", sa->out, files.size(),
                             result.seconds);
    std::cout << fmt::format("Taught knowledge: {0}/two_word.db and {0}/possessive.db, e.g. "
                             "ris predict --db {0}/possessive.db your top left\n",
                             sa->out);
  });
}

}  // namespace ris::app

RIS_CLI_MODULE(ris::app::register_experiment_commands)
