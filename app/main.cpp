// ris: the Robot Imagination System's command-line program.
#include <CLI/CLI.hpp>
#include <iostream>

#include "common.h"
#include "ris/core/error.h"
#include "ris/sim/mujoco.h"

int main(int argc, char** argv) {
  CLI::App app{"ris: teach a robot your words for objects, ask it for combinations it was never taught, and see "
               "what it imagines"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ris 0.1.0");
  ris::app::register_knowledge_commands(app);
  ris::app::register_vision_commands(app);
  ris::app::register_inference_commands(app);
  ris::app::register_reconstruction_commands(app);
  ris::app::register_sim_commands(app);
  ris::app::register_action_commands(app);
  ris::app::register_experiment_commands(app);
  ris::app::register_robot_commands(app);
  // MuJoCo's warnings (instability, full contact buffers) are collected, not printed: show them at the end.
  struct MujocoWarnings {
    ~MujocoWarnings() {
      for (const auto& w : ris::sim::MujocoMessages::warnings()) std::cerr << "warning: MuJoCo: " << w << "\n";
    }
  } mujoco_warnings;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const ris::StoreError& e) {
    std::cerr << "ris: store error: " << e.what() << "\n";
    return 3;
  } catch (const ris::InputError& e) {
    std::cerr << "ris: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "ris: internal error: " << e.what() << "\n";
    return 4;
  }
  return 0;
}
