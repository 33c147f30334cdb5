// The ris program's command modules. `ris` itself holds the commands that need only the knowledge store and
// prediction (words, schema, import, export, predict), so that they start at once; every other command lives in
// a module (a shared object under <libdir>/ris/) loaded when it is asked for, with the libraries it needs
// (OpenCV's codecs, PCL, MuJoCo, the speech engines).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace ris::app {

/// A command that lives in a module.
struct ModuleCommand {
  const char* command;  ///< e.g. "see"
  const char* module;   ///< e.g. "perception": the file ris_cli_perception.so
};

/// Every command that lives in a module, and its module.
const std::vector<ModuleCommand>& module_commands();

/// The folder the modules are read from: $RIS_MODULE_DIR when set, else <libdir>/ris beside the program.
std::string module_dir();

/// Loads a module and has it register its commands on `app`. Throws EnvironmentError naming the file and the
/// loader's reason when the module is missing (ris was built without that component) or cannot be loaded (a
/// library it needs is not installed).
void load_module(const std::string& name, CLI::App& app);

}  // namespace ris::app

/// Defines a module's entry point: `register_fn(CLI::App&)` adds the module's commands.
#define RIS_CLI_MODULE(register_fn)                                                       \
  extern "C" __attribute__((visibility("default"))) void ris_cli_register(CLI::App& app) { \
    register_fn(app);                                                                     \
  }
