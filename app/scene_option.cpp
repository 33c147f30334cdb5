#include "scene_option.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common.h"
#include "ris/core/config.h"
#include "ris/core/error.h"
#include "ris/experiments/token_test.h"

namespace ris::app {

// "random[:SEED]", "token-test[:SEED]" or a JSON file.
sim::TabletopScene load_scene(const std::string& spec) {
  for (const std::string kind : {"random", "token-test"}) {
    if (spec != kind && spec.rfind(kind + ":", 0) != 0) continue;  // "token-test-scene.json" is a file
    std::uint64_t seed = 1;
    if (spec.size() > kind.size()) {
      const auto s = spec[kind.size()] == ':' ? whole_number(spec.substr(kind.size() + 1)) : std::nullopt;
      if (!s) throw InputError(fmt::format("scene '{}': expected {} or {}:SEED with a non-negative integer seed", spec, kind, kind));
      seed = *s;
    }
    if (kind == "token-test") return experiments::token_test_scene(seed);
    return sim::random_token_layout(seed, 6, sim::randomize_view(sim::TabletopScene{}, seed));
  }
  return sim::TabletopScene::from_json(config::read_json_file(spec));
}

}  // namespace ris::app
