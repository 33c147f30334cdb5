// Learned actions by name, recognized by their effects (thesis 6.1.2): a query is treated like the
// repetitions (rescaled, averaged in intervals, interpolated), sampled like every stored action, and ranked by
// its discrepancy d to each of them.
#pragma once

#include <filesystem>
#include <optional>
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

  /// Whether the actions carry the held box's red chromaticity as a fourth feature (x, y, z, red).
  bool has_color() const { return features_.size() == 4; }
  /// The features of a new library taught from repetitions with `count` features: x, y, z and, with a fourth,
  /// red. Throws InputError for any other count (the features must then be named).
  static std::vector<std::string> default_features(Eigen::Index count);

  /// A library keeps one way of measuring: throws InputError unless repetitions measured with `sensor` ("" for
  /// files, whose sensor is unknown) may join it (`library` names it in the message). One taught from files
  /// takes any.
  void check_sensor(const std::string& sensor, const std::string& library) const;
  /// The sensor to watch or execute with: `asked` when given, else the library's, else ground-truth. With
  /// `strict` (execution: rollouts must measure the point the actions measured), a library taught with a
  /// sensor throws InputError for any other.
  std::string sensor_for(const std::optional<std::string>& asked, bool strict) const;
  /// The action `name` as the arm executes it: x, y, z (a colour feature is not the arm's to change).
  Generalization executable(const std::string& name) const;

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

/// Teaching into a library file: the library at `path`, or a new one there, and how its repetitions must be
/// measured. The file keeps one set of features and one way of measuring.
class LibraryFile {
 public:
  /// Loads the library at `path` when the file exists. `features` (when not empty) must be its features, and
  /// repetitions measured with `sensor` ("" for files) must be allowed to join it (check_sensor); InputError
  /// naming both otherwise. A new library gets `features`, or the default features of its first repetitions.
  LibraryFile(std::filesystem::path path, std::vector<std::string> features, std::string sensor);
  bool exists() const { return exists_; }
  /// Whether demonstrations for it carry the colour feature: the library's choice, or for a new one four named
  /// features, or, with default features, when the repetitions are demonstrated rather than read from files.
  bool wants_color(bool demonstrated) const;
  /// Teaches `name` from `repetitions` and saves the file (atomically, as ActionLibrary::save). Returns the
  /// library as saved.
  const ActionLibrary& teach(const std::string& name, const std::vector<FeatureTrajectory>& repetitions);
  const ActionLibrary& library() const { return library_; }

 private:
  std::filesystem::path path_;
  std::vector<std::string> features_;
  std::string sensor_;
  bool exists_ = false;
  ActionLibrary library_;
};

}  // namespace ris::execution
