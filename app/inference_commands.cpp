// ris predict: the Imagination Core.
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common.h"
#include "ris/core/error.h"
#include "ris/inference/predictor_factory.h"

namespace ris::app {

namespace {

struct PredictCmd {
  StoreArgs store;
  PredictArgs predict;
  std::vector<std::string> words;
  bool json = false;
};

void print_prediction(const inference::Prediction& p, const features::FeatureSchema& schema) {
  std::cout << fmt::format("{} prediction", p.algorithm);
  if (p.m_dimension >= 0) std::cout << fmt::format(" (dim M = {})", p.m_dimension);
  std::cout << (p.low_confidence ? "  [LOW CONFIDENCE]" : "") << "\n";
  for (std::size_t i = 0; i < schema.size(); ++i) {
    std::cout << fmt::format("  {:<20} {:>12.4f} {}\n", schema[i].name, p.point[static_cast<Eigen::Index>(i)],
                             schema[i].unit);
  }
  std::cout << "  words:\n";
  for (const auto& w : p.words) {
    std::cout << fmt::format("    {:<14} {:<8} {} of {} point(s)", w.word, w.model, w.points_used, w.points_total);
    if (w.clusters > 1) std::cout << fmt::format(", cluster {} of {}", w.cluster, w.clusters);
    if (w.normal_ambiguous) std::cout << fmt::format(", normal not unique (eigenspace dim {})", w.null_dimension);
    std::cout << fmt::format(", residual {:.4g}\n", w.residual);
  }
  for (const std::string& d : p.duplicates) std::cout << "  note: '" << d << "' was given more than once\n";
  for (const std::string& w : p.warnings) std::cout << "  warning: " << w << "\n";
}

}  // namespace

void register_inference_commands(CLI::App& app) {
  auto pa = std::make_shared<PredictCmd>();
  CLI::App* predict = app.add_subcommand("predict", "Predict the features of an object described by words (I_1)");
  add_db_option(*predict, pa->store);
  add_predict_options(*predict, pa->predict);
  predict->add_option("words", pa->words, "Query words, e.g. small black circle")->required();
  predict->add_flag("--json", pa->json, "Print the prediction and its diagnostics as JSON");
  predict->callback([pa] {
    grounding::Store store(pa->store.db, {.create_if_missing = false, .read_only = true});
    auto predictor = make_predictor(pa->predict);
    const inference::Prediction p = predictor->predict(store.cloud_of(pa->words), pa->words);
    if (pa->json) {
      std::cout << p.to_json(store.schema()).dump(2) << "\n";
    } else {
      print_prediction(p, store.schema());
    }
  });

}

}  // namespace ris::app
