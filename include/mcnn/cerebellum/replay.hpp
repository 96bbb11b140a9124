#pragma once
/// @file
/// Drives one circuit from a recorded stream and writes every internal signal, so that the network
/// can be compared with other implementations without writing C++ (`mcnn replay`).
///
/// Input CSV (header + one row per tick): mf1..mfD, teach1..teachN, e1_1..eN_C (error of joint n,
/// channel c) and, for an external granular layer, pf1..pfN; other columns are ignored.
/// Output CSV (one row per tick, 17 significant digits): dcn1..dcnN (the outputs, gain applied), then
/// for each joint n and channel c the weights (w_pfpc, w_pcdcn, w_mfdcn, w_iodcn: PlasticityRules) and
/// the signals io, x_pc, p, d, x_pcdcn, x_mfdcn, x_iodcn as `<signal>_<n>_<c>`, then per joint x_pf_<n>,
/// x_dcn_<n>, rfs_<n> (the granular layer's units). The names come from CircuitState::signal_fields().

#include "mcnn/cerebellum/circuit_parameters.hpp"

#include <string>

namespace mcnn::cerebellum {

/// Runs the stream through a fresh circuit built from `params` and writes `output_csv` atomically.
/// Throws std::runtime_error naming the file, line and column for a malformed stream, or the tick
/// and the reason for a rejected tick. Returns the number of ticks.
long replay_stream(const CircuitParameters& params, const std::string& input_csv, const std::string& output_csv);

}  // namespace mcnn::cerebellum
