#include "ris/inference/predictor_factory.h"

#include "ris/core/error.h"

namespace ris::inference {

void PredictorConfig::validate() const {
  basic.validate();
  enhanced.validate();
  contextual.validate();
}

const std::vector<std::string>& predictor_names() {
  static const std::vector<std::string> names{"basic", "enhanced", "contextual"};
  return names;
}

std::unique_ptr<Predictor> make_predictor(const std::string& name, const PredictorConfig& config) {
  if (name == "basic") return std::make_unique<BasicPredictor>(config.basic);
  if (name == "enhanced") return std::make_unique<EnhancedPredictor>(config.enhanced);
  if (name == "contextual") return std::make_unique<ContextualGaussianPredictor>(config.contextual);
  throw InputError("unknown predictor '" + name + "', expected one of: basic, enhanced, contextual");
}

}  // namespace ris::inference
