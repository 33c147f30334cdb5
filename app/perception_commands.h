// The perception module's commands: teach, recognize (perception_commands.cpp) and see (vision_commands.cpp).
#pragma once

#include <CLI/CLI.hpp>

namespace ris::app {

void register_perception_commands(CLI::App& app);  // teach, recognize
void register_vision_commands(CLI::App& app);      // see

}  // namespace ris::app
