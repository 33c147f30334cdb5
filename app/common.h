// Shared pieces of the ris command-line program.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ris/grounding/store.h"
#include "ris/inference/predictor_factory.h"

namespace ris::app {

/// Options every store-using subcommand takes.
struct StoreArgs {
  std::string db;  ///< Path of the knowledge store.
};

/// The default store: $RIS_DB, else $XDG_DATA_HOME/ris/knowledge.db, else ~/.local/share/ris/knowledge.db.
std::string default_db_path();
/// Adds --db to a subcommand.
void add_db_option(CLI::App& cmd, StoreArgs& args);

/// Options of subcommands that predict.
struct PredictArgs {
  std::string algorithm = inference::kDefaultPredictor;
  std::string config_file;  ///< Optional JSON PredictorConfig.
};
void add_predict_options(CLI::App& cmd, PredictArgs& args);
/// The predictor parameters of a --config file over `base` (`base` when `file` is "").
inference::PredictorConfig read_predictor_config(const std::string& file, const inference::PredictorConfig& base = {});
std::unique_ptr<inference::Predictor> make_predictor(const PredictArgs& args);

/// Throws InputError "<flag> '<path>' must name a .png file" unless `path` ends in .png (or .PNG).
void require_png(const std::string& path, const std::string& flag);


/// The comma-separated decimal numbers of a flag's value, strictly: no empty item ("1,,2"), no hexadecimal or
/// other trailing characters ("0x10", "1e"); nan and inf pass (the store names them). Throws InputError naming the
/// flag, the item and its position.
std::vector<double> parse_number_list(const std::string& text, const std::string& flag);

/// "A-B" or "A,B,C"; throws InputError naming the text otherwise.
std::vector<std::uint64_t> parse_seeds(const std::string& text);

// The built-in commands (each file registers its own; the modules' commands are registered by their modules).
void register_knowledge_commands(CLI::App& app);  // words, import, export, schema, forget, check
void register_inference_commands(CLI::App& app);  // predict

}  // namespace ris::app
