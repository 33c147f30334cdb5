// The --scene option of the commands that run the simulated world.
#pragma once

#include <string>

#include "ris/sim/tabletop_scene.h"

namespace ris::app {

constexpr const char* kSceneHelp =
    "Scene: a JSON file (ris sim render --save-scene writes one), random[:SEED] (6 tokens, the camera height and the "
    "lighting drawn from the seed) or token-test[:SEED] (the Token Test's 20 tokens)";
/// Loads a scene by kSceneHelp's spec.
sim::TabletopScene load_scene(const std::string& spec);

}  // namespace ris::app
