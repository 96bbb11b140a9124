#pragma once
/// @file
/// LWPR settings from YAML, with the reference library's parameter names as keys:
/// init_D, init_alpha, w_gen, w_prune, diag_only, update_D, meta, meta_rate, penalty, init_lambda,
/// tau_lambda, final_lambda, add_threshold, init_S2, kernel, norm_in, norm_out, and the mcnn additions
/// untrusted_offsets and capacity.
///
/// init_D: a number d (d·I), a list of n_in numbers (diagonal) or an n_in × n_in nested list.
/// init_alpha: a number or an n_in × n_in nested list. norm_in / norm_out: a number (all entries)
/// or a list with one entry per input / output. kernel: gaussian | bisquare.

#include "mcnn/learning/lwpr_parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

namespace mcnn::learning {

/// Applies the keys of the map `node` to `params` (which fixes n_in and n_out), then validates.
/// Keys in `allowed_extra` are skipped (the caller reads them); any other unknown key, a wrong type
/// or a wrong size throws std::invalid_argument "WHERE:LINE: key 'K': problem (got VALUE)".
void apply_lwpr_yaml(const YAML::Node& node, LwprParameters& params, const std::string& where,
                     const std::set<std::string>& allowed_extra = {});

/// An LWPR configuration file as `mcnn learn --config` reads it: the keys above plus `epochs`.
struct LwprConfigFile {
  LwprParameters params;
  int epochs = 1;  ///< passes over the training file (≥ 1)
};

/// Reads `path` for a model with n_in inputs and n_out outputs (library defaults for missing keys).
/// Throws std::invalid_argument / std::runtime_error naming the file, line and key.
LwprConfigFile load_lwpr_config_file(const std::string& path, int n_in, int n_out);

}  // namespace mcnn::learning
