#include "common.h"

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"

namespace ris::app {

std::string default_db_path() {
  if (const char* env = std::getenv("RIS_DB"); env && *env) return env;
  if (const char* xdg = std::getenv("XDG_DATA_HOME"); xdg && *xdg) return std::string(xdg) + "/ris/knowledge.db";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.local/share/ris/knowledge.db";
  return "ris-knowledge.db";
}

void add_db_option(CLI::App& cmd, StoreArgs& args) {
  args.db = default_db_path();
  cmd.add_option("--db", args.db, "Knowledge store (SQLite); default $RIS_DB or ~/.local/share/ris/knowledge.db")
      ->capture_default_str();
}

void add_predict_options(CLI::App& cmd, PredictArgs& args) {
  cmd.add_option("-a,--algorithm", args.algorithm, "Predictor: basic, enhanced or contextual (ris' own)")
      ->capture_default_str()
      ->check(CLI::IsMember(inference::predictor_names()));
  cmd.add_option("--config", args.config_file, "JSON file with predictor parameters {\"enhanced\": {...}, ...}");
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path.string() + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

std::unique_ptr<inference::Predictor> make_predictor(const PredictArgs& args) {
  inference::PredictorConfig config;
  if (!args.config_file.empty()) config = inference::PredictorConfig::from_json(read_json_file(args.config_file));
  return inference::make_predictor(args.algorithm, config);
}

void require_png(const std::string& path, const std::string& flag) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".PNG") throw InputError(flag + " '" + path + "' must name a .png file");
}

}  // namespace ris::app
