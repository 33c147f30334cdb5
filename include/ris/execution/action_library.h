// Learned actions by name, recognized by their effects (thesis 6.1.2): a query is treated like the
// repetitions (rescaled, averaged in intervals, interpolated), sampled like every stored action, and ranked by
// its discrepancy d to each of them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ris/execution/dtw.h"
#include "ris/execution/generalization.h"

namespace ris::execution {

struct ActionMatch {
  std::string name;
  double discrepancy = 0.0;  ///< d of Eq. 6.9 [the features' units]
};

struct RecognizeParams {
  DtwParams dtw;
  int samples = 50;             ///< Both trajectories are compared at this many uniform samples.
  GeneralizeParams generalize;  ///< How the query is treated.
};

class ActionLibrary {
 public:
  /// The features every action of this library describes (names, e.g. {"x", "y", "z"}).
  /// `sensor` says how the robot measured the actions ("ground-truth": the object's centre; "camera": the
  /// face the camera sees; "" when unknown, e.g. taught from files), so execution measures the same point.
  explicit ActionLibrary(std::vector<std::string> features = {}, std::string sensor = "");
  const std::vector<std::string>& features() const { return features_; }
  const std::string& sensor() const { return sensor_; }

  /// Adds or replaces an action. Throws InputError when its features do not match the library's.
  void add(const std::string& name, Generalization action);
  /// Generalizes `repetitions` and adds them as `name`.
  void teach(const std::string& name, const std::vector<FeatureTrajectory>& repetitions, const GeneralizeParams& params = {});
  bool contains(const std::string& name) const;
  /// Throws InputError naming the unknown action and the known ones.
  const Generalization& get(const std::string& name) const;
  std::vector<std::string> names() const;
  std::size_t size() const { return actions_.size(); }

  /// Every action ranked by discrepancy to `query`, best first. Throws InputError on an empty library or a
  /// query with other features.
  std::vector<ActionMatch> recognize(const FeatureTrajectory& query, const RecognizeParams& params = {}) const;

  /// JSON file: {"features": [...], "sensor", "actions": [{"name", "action": generalization}, ...]}, written to a
  /// temporary file and renamed over the old one only once complete. load throws InputError naming the file.
  void save(const std::filesystem::path& path) const;
  static ActionLibrary load(const std::filesystem::path& path);

 private:
  std::vector<std::string> features_;
  std::string sensor_;
  std::vector<std::pair<std::string, Generalization>> actions_;
};

}  // namespace ris::execution
