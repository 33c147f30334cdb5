#include "ris/execution/action_library.h"

#include <algorithm>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ris/core/error.h"

namespace ris::execution {

ActionLibrary::ActionLibrary(std::vector<std::string> features, std::string sensor)
    : features_(std::move(features)), sensor_(std::move(sensor)) {}

std::vector<std::string> ActionLibrary::default_features(Eigen::Index count) {
  if (count == 3) return {"x", "y", "z"};
  if (count == 4) return {"x", "y", "z", "red"};
  throw InputError(fmt::format("action library: the repetitions have {} features; name them", count));
}

void ActionLibrary::check_sensor(const std::string& sensor, const std::string& library) const {
  if (!sensor_.empty() && sensor_ != sensor)
    throw InputError(fmt::format("the library '{}' was taught with the {} sensor, these repetitions {}", library, sensor_,
                                 sensor.empty() ? "come from files" : "with the " + sensor));
}

std::string ActionLibrary::sensor_for(const std::optional<std::string>& asked, bool strict) const {
  if (!asked) return sensor_.empty() ? "ground-truth" : sensor_;
  if (strict && !sensor_.empty() && *asked != sensor_)
    throw InputError(fmt::format("the library was taught with the {} sensor; execute with --sensor {}", sensor_, sensor_));
  return *asked;
}

Generalization ActionLibrary::executable(const std::string& name) const {
  const Generalization& g = get(name);
  if (g.features() <= 3) return g;
  return Generalization(g.centres(), g.means().leftCols(3), g.mean_duration_s(), g.ends());
}

void ActionLibrary::add(const std::string& name, Generalization action) {
  if (name.empty()) throw InputError("action library: an action needs a name");
  if (action.empty()) throw InputError(fmt::format("action library: action '{}' is empty", name));
  if (!features_.empty() && action.features() != Eigen::Index(features_.size()))
    throw InputError(fmt::format("action library: action '{}' has {} features, the library {} ({})", name,
                                 action.features(), features_.size(), fmt::join(features_, ", ")));
  for (auto& [n, a] : actions_)
    if (n == name) {
      a = std::move(action);
      return;
    }
  actions_.emplace_back(name, std::move(action));
}

void ActionLibrary::teach(const std::string& name, const std::vector<FeatureTrajectory>& repetitions,
                          const GeneralizeParams& params) {
  add(name, generalize(repetitions, params));
}

bool ActionLibrary::contains(const std::string& name) const {
  return std::any_of(actions_.begin(), actions_.end(), [&](const auto& a) { return a.first == name; });
}

const Generalization& ActionLibrary::get(const std::string& name) const {
  for (const auto& [n, a] : actions_)
    if (n == name) return a;
  throw InputError(fmt::format("action library: no action '{}'; known: {}", name,
                               actions_.empty() ? std::string("none") : fmt::format("{}", fmt::join(names(), ", "))));
}

std::vector<std::string> ActionLibrary::names() const {
  std::vector<std::string> n;
  for (const auto& a : actions_) n.push_back(a.first);
  return n;
}

std::vector<ActionMatch> ActionLibrary::recognize(const FeatureTrajectory& query, const RecognizeParams& params) const {
  if (actions_.empty()) throw InputError("action library: empty; teach an action first");
  query.validate("query");
  if (!features_.empty() && query.features() != Eigen::Index(features_.size()))
    throw InputError(fmt::format("action library: the query has {} features, the library {} ({})", query.features(),
                                 features_.size(), fmt::join(features_, ", ")));
  const FeatureTrajectory q = generalize({query}, params.generalize).sample(params.samples);
  std::vector<ActionMatch> out;
  for (const auto& [name, action] : actions_) out.push_back({name, discrepancy(q, action.sample(params.samples), params.dtw)});
  std::sort(out.begin(), out.end(), [](const ActionMatch& a, const ActionMatch& b) { return a.discrepancy < b.discrepancy; });
  return out;
}

void ActionLibrary::save(const std::filesystem::path& path) const {
  nlohmann::json actions = nlohmann::json::array();  // in teaching order
  for (const auto& [name, a] : actions_) actions.push_back({{"name", name}, {"action", a.to_json()}});
  // Write next to the target, then rename: a failed save never leaves a half-written library.
  const std::filesystem::path tmp = path.string() + ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp);
    out << nlohmann::json{{"features", features_}, {"sensor", sensor_}, {"actions", actions}}.dump(2) << "\n";
    out.close();
    if (!out) {
      std::filesystem::remove(tmp, ec);
      throw InputError("action library: cannot write '" + tmp.string() + "'");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(fmt::format("action library: cannot replace '{}': {}", path.string(), ec.message()));
}

ActionLibrary ActionLibrary::load(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError("action library: cannot read '" + path.string() + "'");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("action library '{}': not JSON ({})", path.string(), e.what()));
  }
  try {
    ActionLibrary lib(j.at("features").get<std::vector<std::string>>(), j.value("sensor", std::string()));
    for (const auto& a : j.at("actions")) lib.add(a.at("name").get<std::string>(), Generalization::from_json(a.at("action")));
    return lib;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(fmt::format("action library '{}': {}", path.string(), e.what()));
  } catch (const InputError& e) {
    throw InputError(fmt::format("action library '{}': {}", path.string(), e.what()));
  }
}

LibraryFile::LibraryFile(std::filesystem::path path, std::vector<std::string> features, std::string sensor)
    : path_(std::move(path)), features_(std::move(features)), sensor_(std::move(sensor)),
      exists_(std::filesystem::exists(path_)) {
  if (!exists_) return;
  library_ = ActionLibrary::load(path_);
  if (!features_.empty() && features_ != library_.features())
    throw InputError(fmt::format("action library '{}': features {} differ from the library's {}", path_.string(),
                                 fmt::join(features_, ","), fmt::join(library_.features(), ",")));
  library_.check_sensor(sensor_, path_.string());
}

bool LibraryFile::wants_color(bool demonstrated) const {
  if (exists_) return library_.has_color();
  return features_.empty() ? demonstrated : features_.size() == 4;
}

const ActionLibrary& LibraryFile::teach(const std::string& name, const std::vector<FeatureTrajectory>& repetitions) {
  if (!exists_) {
    if (repetitions.empty())
      throw InputError(fmt::format("action library '{}': no repetitions to teach '{}' from", path_.string(), name));
    library_ = ActionLibrary(features_.empty() ? ActionLibrary::default_features(repetitions.front().features()) : features_,
                             sensor_);
  }
  library_.teach(name, repetitions);
  library_.save(path_);
  exists_ = true;
  return library_;
}

}  // namespace ris::execution
