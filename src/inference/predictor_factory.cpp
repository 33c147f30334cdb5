#include "ris/inference/predictor_factory.h"

#include <nlohmann/json.hpp>

#include "ris/core/error.h"

namespace ris::inference {

namespace {

void check_keys(const nlohmann::json& j, const std::string& section, const std::vector<std::string>& known) {
  if (!j.is_object()) throw InputError("predictor config '" + section + "' must be a JSON object");
  for (const auto& [key, value] : j.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      throw InputError("predictor config '" + section + "' has an unknown field '" + key + "'");
    }
  }
}

template <typename T>
void read(const nlohmann::json& j, const std::string& section, const char* key, T& out) {
  if (!j.contains(key)) return;
  try {
    out = j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw InputError("predictor config '" + section + "." + key + "' has the wrong type: " + j.at(key).dump());
  }
}

}  // namespace

void PredictorConfig::validate() const {
  basic.validate();
  enhanced.validate();
  contextual.validate();
}

nlohmann::json PredictorConfig::to_json() const {
  return {{"basic", {{"cache_models", basic.cache_models}}},
          {"enhanced",
           {{"omega_max", enhanced.omega_max},
            {"theta_min", enhanced.theta_min},
            {"linkage", to_string(enhanced.linkage)},
            {"cache_models", enhanced.cache_models}}},
          {"contextual",
           {{"min_support", contextual.min_support},
            {"prior_weight", contextual.prior_weight},
            {"prior_scale", contextual.prior_scale},
            {"covariance", to_string(contextual.covariance)},
            {"cache_models", contextual.cache_models}}}};
}

PredictorConfig PredictorConfig::from_json(const nlohmann::json& j, const PredictorConfig& base) {
  PredictorConfig c = base;
  check_keys(j, "root", {"basic", "enhanced", "contextual"});
  if (j.contains("basic")) {
    const auto& b = j["basic"];
    check_keys(b, "basic", {"cache_models"});
    read(b, "basic", "cache_models", c.basic.cache_models);
  }
  if (j.contains("enhanced")) {
    const auto& e = j["enhanced"];
    check_keys(e, "enhanced", {"omega_max", "theta_min", "linkage", "cache_models"});
    read(e, "enhanced", "omega_max", c.enhanced.omega_max);
    read(e, "enhanced", "theta_min", c.enhanced.theta_min);
    std::string linkage = to_string(c.enhanced.linkage);
    read(e, "enhanced", "linkage", linkage);
    c.enhanced.linkage = parse_linkage(linkage);
    read(e, "enhanced", "cache_models", c.enhanced.cache_models);
  }
  if (j.contains("contextual")) {
    const auto& x = j["contextual"];
    check_keys(x, "contextual", {"min_support", "prior_weight", "prior_scale", "covariance", "cache_models"});
    if (x.contains("min_support")) {
      const auto& v = x["min_support"];
      if (!v.is_number_integer() || v.get<long long>() < 1) {
        throw InputError("predictor config 'contextual.min_support' must be a whole number of points >= 1, got " +
                         v.dump());
      }
      c.contextual.min_support = v.get<std::size_t>();
    }
    read(x, "contextual", "prior_weight", c.contextual.prior_weight);
    read(x, "contextual", "prior_scale", c.contextual.prior_scale);
    std::string covariance = to_string(c.contextual.covariance);
    read(x, "contextual", "covariance", covariance);
    c.contextual.covariance = parse_covariance_model(covariance);
    read(x, "contextual", "cache_models", c.contextual.cache_models);
  }
  c.validate();
  return c;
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
