// Compiled into the modules whose commands run the simulated world: MuJoCo's warnings (instability, full
// contact buffers) are collected, not printed, and are shown when the program ends.
#include <iostream>

#include "ris/sim/mujoco.h"

namespace {

struct MujocoWarnings {
  ~MujocoWarnings() {
    for (const auto& w : ris::sim::MujocoMessages::warnings()) std::cerr << "warning: MuJoCo: " << w << "\n";
    ris::sim::MujocoMessages::clear();
  }
} mujoco_warnings;

}  // namespace
