// ris imagine: Object Reconstruction (I_2B), the robot's mental image of an object described by words.
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common.h"
#include "modules.h"
#include "ris/core/error.h"
#include "ris/experiments/drawing.h"
#include "ris/reconstruction/reconstruction.h"
#include "ris/vision/image_features.h"
#include "vision_options.h"

namespace ris::app {

namespace {

struct ImagineCmd {
  StoreArgs store;
  PredictArgs predict;
  std::vector<std::string> words;
  std::string out = "imagined.png";
  std::string optimizer = "ga";
  std::uint64_t seed = 1;
  int points = 8;
  bool single_level = false;
  int threads = 1;
  std::vector<double> surface = {0.2, 0.2, 0.0};
  bool json = false;
};

}  // namespace

void register_reconstruction_commands(CLI::App& app) {
  auto ia = std::make_shared<ImagineCmd>();
  CLI::App* imagine = app.add_subcommand("imagine", "Draw the mental image of an object described by words (I_2B)");
  add_db_option(*imagine, ia->store);
  add_predict_options(*imagine, ia->predict);
  imagine->add_option("words", ia->words, "Query words, e.g. top blue")->required();
  imagine->add_option("-o,--out", ia->out, "The mental image (PNG); .svg, _stroke.json and _features.json go next to it")
      ->capture_default_str();
  imagine->add_option("--optimizer", ia->optimizer, "ga (the thesis' steady-state GA) or cmaes")
      ->check(CLI::IsMember({"ga", "cmaes"}))
      ->capture_default_str();
  imagine->add_option("--seed", ia->seed, "Seed of the evolution")->capture_default_str();
  imagine->add_option("--points", ia->points, "Corners of the shape")->check(CLI::Range(3, 64))->capture_default_str();
  imagine->add_flag("--single-level", ia->single_level, "Evolve on the full canvas, without the two-level scheme");
  imagine->add_option("--threads", ia->threads, "Fitness evaluations in parallel: 1 (default) or 0 for all cores")
      ->check(CLI::Range(0, 1));
  imagine->add_option("--surface", ia->surface, "Drawing surface width,height,z [m] for the stroke in metres")
      ->delimiter(',')
      ->expected(3);
  imagine->add_flag("--json", ia->json, "Print target and achieved features as JSON");
  imagine->callback([ia] {
    const ImagineCmd& a = *ia;
    grounding::Store store(a.store.db, {.create_if_missing = false, .read_only = true});
    if (store.empty()) throw InputError("ris imagine: the store '" + a.store.db + "' is empty");
    const auto [width, height] = vision::image_canvas(store.schema(), "ris imagine");
    require_png(a.out, "ris imagine: -o");
    reconstruction::ReconstructionParams params;
    params.optimizer = evolution::parse_optimizer(a.optimizer);
    params.seed = a.seed;
    params.points = a.points;
    params.two_level = !a.single_level;
    params.threads = a.threads;
    const reconstruction::DrawingSurface surface{a.surface[0], a.surface[1], a.surface[2]};
    surface.validate("--surface");
    auto predictor = make_predictor(a.predict);
    // Progress on stderr every 25 generations.
    const bool quiet = a.json;  // --json keeps stderr clean too: warnings go into the JSON
    const auto progress = [quiet](const evolution::GenerationLog& g) {
      if (!quiet && g.generation % 25 == 0)
        std::cerr << fmt::format("imagine: generation {}, {} evaluations, best {:.4f}, stall {}\n", g.generation,
                                 g.evaluations, g.best_fitness, g.stall);
    };
    const auto q = experiments::imagine_query(store.cloud_of(a.words), a.words, *predictor, width, height, params, progress);
    if (!quiet && q.low_confidence) std::cerr << "warning: the prediction has low confidence (contradictory words?)\n";
    for (const auto& c : q.result.clipped)
      if (!quiet) std::cerr << "warning: the predicted " << c << " lies outside what can be drawn; it was clipped to its range\n";
    reconstruction::write_reconstruction(q.result, a.out, surface);
    if (a.json) {
      nlohmann::json j = reconstruction::features_json(q.result);
      j["in_region"] = q.in_region;
      j["low_confidence"] = q.low_confidence;
      j["bounded"] = q.bounded;
      j["image"] = a.out;
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << fmt::format("{} prediction, {} optimizer: {} evaluations, {} generations, {:.2f} s\n", q.predictor,
                             a.optimizer, q.result.evaluations, q.result.generations, q.result.seconds);
    std::cout << fmt::format("  {:<16} {:>10} {:>10} {:>8}\n", "feature", "target", "drawn", "error");
    for (std::size_t i = 0; i < q.result.names.size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      std::cout << fmt::format("  {:<16} {:>10.2f} {:>10.2f} {:>8.4f}\n", q.result.names[i], q.result.target[k],
                               q.result.achieved.size() ? q.result.achieved[k] : NAN, q.result.errors[k]);
    }
    std::cout << fmt::format("mean normalized error {:.4f}; mental image {}\n", q.result.mean_error, a.out);
  });
}

}  // namespace ris::app

RIS_CLI_MODULE(ris::app::register_reconstruction_commands)
