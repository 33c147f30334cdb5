// MuJoCo (2.2) essentials for the simulated world: a model and its data with RAII ownership, and the warnings
// MuJoCo reports, collected so that callers (and the tests) can see them instead of losing them on stdout.
//
// Conventions: the world frame is the robot's base frame (metres, z up); MJCF models of this project carry
// <compiler autolimits="true"/>.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace ris::sim {

/// A compiled MuJoCo model. Movable, not copyable.
class Model {
 public:
  /// Compiles MJCF text. Throws InputError with MuJoCo's own message (which names the bad element or attribute).
  static Model from_xml(const std::string& xml);
  /// Loads an MJCF file; throws InputError naming the file.
  static Model from_file(const std::string& path);

  const mjModel* get() const { return m_.get(); }
  mjModel* get() { return m_.get(); }
  /// The id of a named element, or throws InputError naming it and its type.
  int id(mjtObj type, const std::string& name) const;
  /// A number unique to this compiled model in the process (addresses of freed models are reused).
  std::uint64_t serial() const { return serial_; }

 private:
  explicit Model(mjModel* m);
  std::unique_ptr<mjModel, void (*)(mjModel*)> m_;
  std::uint64_t serial_ = 0;
};

/// The simulation state of a Model. Movable, not copyable.
class Data {
 public:
  explicit Data(const Model& model);
  const mjData* get() const { return d_.get(); }
  mjData* get() { return d_.get(); }

 private:
  std::unique_ptr<mjData, void (*)(mjData*)> d_;
};

/// The simulation cannot go on: MuJoCo reported an error, or became unstable and reset itself. A motion that
/// meets it has failed, as one that is blocked would; the world is still usable after a move home.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  ~SimulationError() override;
};

/// MuJoCo's warnings and errors since the last clear(), collected from mju_user_warning / mju_user_error
/// (installed on first use; process-wide). mju_user_error is made to throw SimulationError instead of exiting.
class MujocoMessages {
 public:
  static std::vector<std::string> warnings();
  static void clear();
};

}  // namespace ris::sim
