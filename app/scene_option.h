// The --scene option of the commands that run the simulated world.
#pragma once

namespace ris::app {

/// What sim::scene_from_spec reads.
constexpr const char* kSceneHelp =
    "Scene: a JSON file (ris sim render --save-scene writes one), random[:SEED] (6 tokens, the camera height and the "
    "lighting drawn from the seed) or token-test[:SEED] (the Token Test's 20 tokens)";

}  // namespace ris::app
