#include "mcnn/cerebellum/granular_layer_registry.hpp"

#include "mcnn/cerebellum/lwpr_granular_layer.hpp"
#include "mcnn/cerebellum/per_joint_granular_layer.hpp"
#include "mcnn/cerebellum/rff_rls_granular_layer.hpp"
#include "mcnn/io/named_registry.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mcnn::cerebellum {

namespace {

io::NamedRegistry<GranularLayerFactory>& registry() {
  static io::NamedRegistry<GranularLayerFactory> r(
      {{kLwprGranular, [](const CircuitParameters& p) { return std::make_unique<LwprGranularLayer>(p.lwpr); }},
       {kRffRlsGranular,
        [](const CircuitParameters& p) { return std::make_unique<RffRlsGranularLayer>(rff_rls_parameters(p)); }}});
  return r;
}

}  // namespace

void register_granular_layer(const std::string& name, const std::string& /*doc*/, GranularLayerFactory factory) {
  if (name.empty() || name == kExternalGranular) {
    throw std::invalid_argument(fmt::format("granular layer name '{}' is reserved", name));
  }
  if (!factory) throw std::invalid_argument(fmt::format("granular layer '{}': the factory must not be empty", name));
  if (!registry().add(name, std::move(factory))) {
    throw std::invalid_argument(fmt::format("granular layer '{}' is already registered", name));
  }
}

bool granular_layer_registered(const std::string& name) { return registry().find(name).has_value(); }

std::vector<std::string> granular_layer_names() { return registry().names(); }

std::unique_ptr<GranularLayer> make_granular_layer(const CircuitParameters& params) {
  if (params.granular == kExternalGranular) return nullptr;
  if (params.granular_layout == GranularLayout::per_joint && params.joints > 1)
    return std::make_unique<PerJointGranularLayer>(params);
  const std::optional<GranularLayerFactory> make = registry().find(params.granular);
  if (!make) {
    std::string known = kExternalGranular;
    for (const std::string& name : granular_layer_names()) known += ", " + name;
    throw std::invalid_argument(
        fmt::format("granular layer '{}' is not registered (known: {})", params.granular, known));
  }
  std::unique_ptr<GranularLayer> layer = (*make)(params);
  if (!layer)
    throw std::invalid_argument(fmt::format("granular layer '{}': its factory returned nothing", params.granular));
  return layer;
}

namespace {
nlohmann::json settings_of(const CircuitParameters& params) {
  try {
    nlohmann::json j = nlohmann::json::parse(params.granular_settings);
    if (j.is_object()) return j;
  } catch (const nlohmann::json::exception&) {
  }
  throw std::invalid_argument(fmt::format("granular layer '{}': settings must be a JSON object (got {})",
                                          params.granular, params.granular_settings));
}
}  // namespace

nlohmann::json checked_granular_settings(const CircuitParameters& params, const std::vector<std::string>& allowed,
                                         const std::vector<RefusedGranularSetting>& refused) {
  nlohmann::json settings = settings_of(params);
  for (const auto& [key, value] : settings.items()) {
    for (const RefusedGranularSetting& r : refused) {
      if (r.key == key)
        throw std::invalid_argument(
            fmt::format("granular layer '{}': setting '{}' {} (got {})", params.granular, key, r.reason, value.dump()));
    }
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw std::invalid_argument(fmt::format("granular layer '{}': unknown setting '{}' (expected {})",
                                              params.granular, key, fmt::join(allowed, ", ")));
    }
  }
  return settings;
}

void check_granular_settings(const CircuitParameters& params, const std::vector<std::string>& allowed,
                             const std::vector<RefusedGranularSetting>& refused) {
  (void)checked_granular_settings(params, allowed, refused);
}

double granular_setting(const CircuitParameters& params, const std::string& key, double fallback) {
  const nlohmann::json j = settings_of(params);
  if (!j.contains(key)) return fallback;
  const nlohmann::json& v = j[key];
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw std::invalid_argument(fmt::format("granular layer '{}': setting '{}' must be a finite number (got {})",
                                            params.granular, key, v.dump()));
  }
  return v.get<double>();
}

}  // namespace mcnn::cerebellum
