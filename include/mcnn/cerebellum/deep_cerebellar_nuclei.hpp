#pragma once
/// @file
/// The deep-cerebellar-nuclei output of a unit learning machine (one per joint): it combines the
/// Purkinje, mossy-fibre and inferior-olive inputs summed over the joint's C microcircuits
/// (thesis II.2.10–14, Appendix B Eq. B.25).

#include "mcnn/cerebellum/circuit_parameters.hpp"

namespace mcnn::cerebellum {

/// x_dcn from the three summed inputs (each already 0 when its path is switched off):
/// nested_tanh: k(−k(pc) + k(mf) + k(io)) ∈ (−1, 1); plain_sum: −pc + mf + io.
inline double dcn_output(DcnKind kind, double pc, double mf, double io) {
  if (kind == DcnKind::nested_tanh)
    return dcn_activation(-dcn_activation(pc) + dcn_activation(mf) + dcn_activation(io));
  return -pc + mf + io;
}

}  // namespace mcnn::cerebellum
