// ris: the Robot Imagination System's command-line program.
//
// The commands on the knowledge store and prediction are built in; the others are loaded from their modules
// when asked for (modules.h), so that `ris words` does not load a 3D pipeline, a physics engine and two speech
// engines first.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "common.h"
#include "modules.h"
#include "ris/core/error.h"

namespace {

// The modules the command line needs: none for --version and the built-in commands, the command's module for
// one of theirs, and all of them otherwise (--help, no command, an unknown one: the listing is then complete).
std::vector<std::string> modules_for(int argc, char** argv, const CLI::App& app) {
  const std::string first = argc > 1 ? argv[1] : "";
  std::vector<std::string> all;
  for (const auto& c : ris::app::module_commands()) {
    if (first == c.command) return {c.module};
    if (std::find(all.begin(), all.end(), c.module) == all.end()) all.push_back(c.module);
  }
  if (first == "--version") return {};
  for (const CLI::App* sub : app.get_subcommands({}))
    if (sub->get_name() == first) return {};
  return all;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ris: teach a robot your words for objects, ask it for combinations it was never taught, and see "
               "what it imagines"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ris 0.1.0");
  app.footer("Exit codes: 0 success, 1 bad input (the message names the bad value), 2 usage, 3 store error, "
             "4 internal error (a bug in ris), 5 the machine lacks something (a display, a sound card, EGL, a model "
             "file, a module).");
  ris::app::register_knowledge_commands(app);
  ris::app::register_inference_commands(app);
  try {
    const std::vector<std::string> modules = modules_for(argc, argv, app);
    for (const std::string& m : modules) {
      try {
        ris::app::load_module(m, app);
      } catch (const ris::EnvironmentError& e) {
        if (modules.size() == 1) throw;
        // Listing every command: one this build lacks is left out, and said.
        std::cerr << "note: " << e.what() << "\n";
      }
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2.
    return app.exit(e) == 0 ? ris::kExitOk : ris::kExitUsage;
  } catch (const ris::StoreError& e) {
    std::cerr << "ris: store error: " << e.what() << "\n";
    return ris::kExitStore;
  } catch (const ris::InputError& e) {
    std::cerr << "ris: " << e.what() << "\n";
    return ris::kExitInput;
  } catch (const ris::EnvironmentError& e) {
    std::cerr << "ris: this machine cannot do that: " << e.what() << "\n";
    return ris::kExitEnvironment;
  } catch (const std::exception& e) {
    std::cerr << "ris: internal error: " << e.what() << "\n";
    return ris::kExitInternal;
  }
  return ris::kExitOk;
}
