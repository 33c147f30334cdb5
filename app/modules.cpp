#include "modules.h"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#include "ris/core/error.h"

#ifndef RIS_BIN_TO_MODULES
#error "RIS_BIN_TO_MODULES (the modules' folder relative to the program's) must be defined by the build"
#endif

namespace ris::app {

const std::vector<ModuleCommand>& module_commands() {
  static const std::vector<ModuleCommand> table = {
      {"teach", "perception"},  {"recognize", "perception"}, {"see", "perception"},
      {"imagine", "imagine"},   {"sim", "sim"},                {"action", "action"},
      {"experiment", "experiment"}, {"token-test", "robot"}, {"shell", "robot"},
      {"listen", "robot"}, {"enroll", "robot"},
  };
  return table;
}

std::string module_dir() {
  if (const char* env = std::getenv("RIS_MODULE_DIR"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw EnvironmentError("cannot find the ris program's own path (/proc/self/exe): " + ec.message() +
                                 "; set RIS_MODULE_DIR to the folder of its modules");
  return (exe.parent_path() / RIS_BIN_TO_MODULES).lexically_normal().string();
}

void load_module(const std::string& name, CLI::App& app) {
  static std::set<std::string> loaded;
  if (loaded.contains(name)) return;
  const std::string path = module_dir() + "/ris_cli_" + name + ".so";
  if (!std::filesystem::exists(path))
    throw EnvironmentError("the ris module '" + name + "' is not installed (" + path +
                           "): this ris was built without the component its commands need");
  // Kept loaded for the life of the program: its commands and their callbacks live there.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw EnvironmentError("cannot load the ris module '" + path + "': " + dlerror());
  using Register = void (*)(CLI::App&);
  auto reg = reinterpret_cast<Register>(dlsym(handle, "ris_cli_register"));
  if (!reg) throw EnvironmentError("'" + path + "' is not a ris module: it has no ris_cli_register");
  reg(app);
  loaded.insert(name);
}

}  // namespace ris::app
