// Choosing a predictor by name, with its parameters from one config.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "ris/core/config.h"
#include "ris/inference/basic_predictor.h"
#include "ris/inference/contextual_gaussian_predictor.h"
#include "ris/inference/enhanced_predictor.h"

namespace ris::inference {

/// Parameters of every predictor; one JSON object {"basic": {...}, "enhanced": {...}, "contextual": {...}}.
struct PredictorConfig {
  BasicParams basic;
  EnhancedParams enhanced;
  ContextualParams contextual;
  void validate() const;

  template <class V>
  void fields(V& v) {
    v("basic", basic)("enhanced", enhanced)("contextual", contextual);
  }
  nlohmann::json to_json() const { return config::to_json(*this); }
  /// Fields missing from `j` keep their value in `base`; unknown fields or bad values throw InputError naming
  /// them ("predictor.enhanced.omega_max: ...").
  static PredictorConfig from_json(const nlohmann::json& j, const PredictorConfig& base = {}) {
    PredictorConfig c = base;
    config::read_into(j, "predictor", c);
    return c;
  }
};

/// "basic", "enhanced", "contextual" (the default, ris' own).
const std::vector<std::string>& predictor_names();
inline const char* kDefaultPredictor = "contextual";

/// Throws InputError for an unknown name, listing the known ones.
std::unique_ptr<Predictor> make_predictor(const std::string& name, const PredictorConfig& config = {});

}  // namespace ris::inference
