#include "common.h"

#include <charconv>
#include <cstdlib>
#include <string_view>
#include <system_error>
#include <fmt/format.h>
#include <optional>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ris/core/config.h"
#include "ris/core/error.h"
#include "ris/core/text.h"

namespace ris::app {

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  const InputError bad("--seeds '" + text + "' is not a range A-B (A <= B, at most 100000 seeds) or a list A,B,C of seeds");
  std::vector<std::uint64_t> seeds;
  if (const auto dash = text.find('-'); dash != std::string::npos) {
    const auto a = whole_number(text.substr(0, dash)), b = whole_number(text.substr(dash + 1));
    if (!a || !b || *b < *a || *b - *a >= 100000) throw bad;
    for (std::uint64_t s = *a; s <= *b; ++s) seeds.push_back(s);
    return seeds;
  }
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const auto s = whole_number(text.substr(start, end - start));
    if (!s) throw bad;
    seeds.push_back(*s);
    start = end + 1;
  }
  return seeds;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    std::string_view item(text.data() + start, end - start);
    while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
    while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
    if (!item.empty() && item.front() == '+') item.remove_prefix(1);
    double x = 0.0;
    const auto [at, ec] = std::from_chars(item.data(), item.data() + item.size(), x);
    if (item.empty())
      throw InputError(fmt::format("{} '{}': value {} is empty", flag, text, out.size()));
    if (ec != std::errc() || at != item.data() + item.size())
      throw InputError(fmt::format("{} '{}': value {} '{}' is not a decimal number", flag, text, out.size(), item));
    out.push_back(x);
    start = end + 1;
  }
  return out;
}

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

inference::PredictorConfig read_predictor_config(const std::string& file, const inference::PredictorConfig& base) {
  if (file.empty()) return base;
  return inference::PredictorConfig::from_json(config::read_json_file(file), base);
}

std::unique_ptr<inference::Predictor> make_predictor(const PredictArgs& args) {
  return inference::make_predictor(args.algorithm, read_predictor_config(args.config_file));
}

void require_png(const std::string& path, const std::string& flag) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".PNG") throw InputError(flag + " '" + path + "' must name a .png file");
}

}  // namespace ris::app
