#pragma once
/// @file
/// A circuit configuration from YAML. Keys (joints, channels, inputs are required):
///
///     joints: 3            # N
///     channels: 2          # C
///     inputs: 6            # D
///     granular: lwpr       # or external, or a registered layer: {type: NAME, its settings...}
///     lwpr: {init_D: 0.5, init_alpha: 100, w_gen: 0.4, ...}   # LWPR keys (reference names)
///                          # (the same as granular: {type: lwpr, init_D: 0.5, ...})
///     dcn: nested_tanh     # or plain_sum
///     pc_on: true
///     mf_on: true
///     io_on: true
///     learn_granular: true
///     learn_synapses: true
///     clip: [-10, 10]      # optional weight clipping
///     output_gain: 5       # number, or one per joint
///     range_signal: [-10, 10]                      # [lo, hi] for all joints, or one [lo, hi] per joint
///     range_io: [[[-0.2, 0.2], [-0.8, 0.8]], ...]  # [lo, hi] for all, or joint → channel → [lo, hi]
///     preset: appendix_b   # or table_c1_forward, table_c1_inverse: plasticity before the overrides below
///     plasticity:          # the rules of PlasticityRules (microcircuit.hpp) by name, their fields()
///       pf_pc:  {ltp: 1.0e-3, ltd: 1.0e-3, alpha: 170}   # each a number, or joint → channel nested list
///       pc_dcn: {ltp: 1.0e-4, ltd: 1.0e-4, alpha: 2}
///       mf_dcn: {ltp: 1.0e-4, ltd: 1.0e-4, alpha: 2}
///       io_dcn: {mtp: 1.0e-4, mtd: 1.0e-5, alpha: 100}
///
/// Every error names the file, the line, the key and what was expected.

#include "mcnn/cerebellum/circuit_parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

namespace mcnn::cerebellum {

/// Parses the map `node`; `where` (the file name) prefixes messages and `key_prefix` (e.g.
/// "controller.inverse.") the keys they name. Throws std::invalid_argument.
CircuitParameters circuit_parameters_from_yaml(const YAML::Node& node, const std::string& where,
                                               const std::string& key_prefix = "");

/// Reads a circuit file. Throws std::invalid_argument / std::runtime_error naming the file.
CircuitParameters load_circuit_config(const std::string& path);

}  // namespace mcnn::cerebellum
