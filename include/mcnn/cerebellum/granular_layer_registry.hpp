#pragma once
/// @file
/// Granular layers by name. A circuit or experiment file selects one with `granular: {type: NAME, ...}`
/// (shorthands: `granular: lwpr`, `granular: external`); the keys besides `type` are the layer's
/// settings, handed to its factory as canonical JSON. "lwpr" is built in (its settings are the LWPR
/// keys, stored typed in CircuitParameters::lwpr); users register their own at start-up.

#include "mcnn/cerebellum/circuit_parameters.hpp"
#include "mcnn/cerebellum/granular_layer.hpp"

#include <nlohmann/json_fwd.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mcnn::cerebellum {

/// Builds a layer for a circuit: D = params.inputs inputs, N = params.joints outputs, settings in
/// params.granular_settings (a JSON object). Throws std::invalid_argument naming a bad setting.
using GranularLayerFactory = std::function<std::unique_ptr<GranularLayer>(const CircuitParameters& params)>;

/// Registers `factory` under `name` (set-up time; thread-safe). `doc` is a one-line description
/// for the caller's own listings; the registry keeps only the factory. Throws std::invalid_argument if the
/// name is taken or is "external".
void register_granular_layer(const std::string& name, const std::string& doc, GranularLayerFactory factory);

/// Whether `name` is registered.
bool granular_layer_registered(const std::string& name);

/// The registered names, sorted ("lwpr" and the users').
std::vector<std::string> granular_layer_names();

/// The layer `params.granular` names, built by its factory; nullptr for "external". Throws
/// std::invalid_argument for an unknown name (listing the known ones) or bad settings.
std::unique_ptr<GranularLayer> make_granular_layer(const CircuitParameters& params);

/// A setting a layer knows elsewhere but refuses in a circuit, with the reason the error gives.
struct RefusedGranularSetting {
  std::string key;
  std::string reason;  ///< completes "setting 'KEY' ...", e.g. "is for offline learning (mcnn learn)"
};

/// For factories: params.granular_settings parsed once and checked. Throws std::invalid_argument when the
/// text is not a JSON object, when a key is in `refused` ("granular layer 'rff_rls': setting 'k' REASON
/// (got v)"), or when a key is not in `allowed` ("granular layer 'rls': unknown setting 'x' (expected
/// forgetting, delta)").
nlohmann::json checked_granular_settings(const CircuitParameters& params, const std::vector<std::string>& allowed,
                                         const std::vector<RefusedGranularSetting>& refused = {});

/// checked_granular_settings, for factories that read their values with granular_setting.
void check_granular_settings(const CircuitParameters& params, const std::vector<std::string>& allowed,
                             const std::vector<RefusedGranularSetting>& refused = {});

/// For factories: the number `key` of params.granular_settings, or `fallback` when it is absent.
/// Throws std::invalid_argument when it is not a finite number.
double granular_setting(const CircuitParameters& params, const std::string& key, double fallback);

}  // namespace mcnn::cerebellum
