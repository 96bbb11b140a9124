#pragma once
/// @file
/// Random-feature RLS settings from YAML: the keys of RffRlsParameters (features, length_scale — a
/// number or one per input —, noise, forgetting, calibration, median_factor, seed, solver, length_scale_rule,
/// likelihood_iterations, calibration_predictor).

#include "mcnn/learning/rff_rls_parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

namespace mcnn::learning {

/// Applies the keys of the map `node` to `params` (which fixes n_in and n_out), then validates.
/// Errors name WHERE, the line and the key.
void apply_rff_rls_yaml(const YAML::Node& node, RffRlsParameters& params, const std::string& where,
                        const std::set<std::string>& allowed_extra = {});

/// A configuration file as `mcnn learn --model rff_rls --config` reads it: the keys above plus `epochs`.
struct RffRlsConfigFile {
  RffRlsParameters params;
  int epochs = 1;  ///< passes over the training file (≥ 1)
};

/// Reads `path` for n_in inputs and n_out outputs (defaults for missing keys).
RffRlsConfigFile load_rff_rls_config_file(const std::string& path, int n_in, int n_out);

}  // namespace mcnn::learning
