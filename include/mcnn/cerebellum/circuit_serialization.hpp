#pragma once
/// @file
/// The configuration of a circuit as a canonical JSON text (every parameter, fully resolved): used
/// in saved circuit states to check that a state is loaded into the circuit it belongs to, and by
/// result files that record the configuration as run.

#include "mcnn/cerebellum/circuit_parameters.hpp"

#include <string>

namespace mcnn::cerebellum {

/// Every member of `p` (including the LWPR settings) as a JSON object text with sorted keys;
/// doubles printed so that they round-trip exactly.
std::string circuit_parameters_json(const CircuitParameters& p);

/// "" if the two JSON texts are equal, else the path of the first difference and both values,
/// e.g. "joint[1].output_gain: 5 vs 3".
std::string first_json_difference(const std::string& a, const std::string& b);

}  // namespace mcnn::cerebellum
