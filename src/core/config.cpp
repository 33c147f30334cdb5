#include "ris/core/config.h"

#include <algorithm>
#include <fstream>

namespace ris::config {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path.string() + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {  // a syntax error, or a number beyond a double (1e400)
    throw InputError("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

std::string describe(const nlohmann::json* value) {
  if (!value) return "missing";
  if (value->is_string()) return "'" + value->get<std::string>() + "'";
  std::string text = value->dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

void fail(std::string_view path, std::string_view expected, std::string_view got) {
  throw InputError(std::string(path) + ": expected " + std::string(expected) + ", got " + std::string(got));
}

std::string either(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
    out += names[i];
  }
  return out;
}

Reader::Reader(const nlohmann::json& j, std::string path) : j_(j), path_(std::move(path)) {
  if (!j.is_object()) fail(path_, "an object", describe(&j));
}

const nlohmann::json* Reader::find(const char* key) {
  known_.emplace_back(key);
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

std::string Reader::at(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

void Reader::finish() const {
  for (const auto& [k, v] : j_.items())
    if (std::find(known_.begin(), known_.end(), k) == known_.end())
      fail(at(k), "one of the fields " + either(known_), "an unknown field '" + k + "'");
}

}  // namespace ris::config
