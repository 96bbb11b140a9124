#pragma once
/// @file
/// The mutable state of a circuit: the four synaptic weights of every microcircuit and every
/// internal signal of the last tick (SPEC §5.3), preallocated, readable without copying.

#include <Eigen/Core>

#include <cstdint>

namespace mcnn::cerebellum {

/// N × C matrices are indexed (joint n, channel c); vectors by joint. All start at 0.
struct CircuitState {
  // Synaptic weights (state that persists across ticks).
  Eigen::MatrixXd w_pfpc, w_pcdcn, w_mfdcn, w_iodcn;
  // Signals of the last tick, per microcircuit.
  Eigen::MatrixXd io;       ///< Nsym(e[n][c]; range_io[n][c]), the inferior-olive signal
  Eigen::MatrixXd x_pc;     ///< Purkinje output w_pfpc · x̂_pf[n]
  Eigen::MatrixXd p;        ///< Nsym(x_pc; range_signal[n])
  Eigen::MatrixXd d;        ///< Nsym(x_dcn[n](k−1); range_signal[n])
  Eigen::MatrixXd x_pcdcn;  ///< w_pcdcn · p
  Eigen::MatrixXd x_mfdcn;  ///< w_mfdcn · x_teach[n]
  Eigen::MatrixXd x_iodcn;  ///< w_iodcn · io
  // Signals of the last tick, per joint.
  Eigen::VectorXd x_pf;    ///< parallel-fibre signal (granular prediction)
  Eigen::VectorXd dcn_pc;  ///< Σ_c x_pcdcn (0 when pc_on is false)
  Eigen::VectorXd dcn_mf;  ///< Σ_c x_mfdcn (0 when mf_on is false)
  Eigen::VectorXd dcn_io;  ///< Σ_c x_iodcn (0 when io_on is false)
  Eigen::VectorXd x_dcn;   ///< DCN output before the gain, in (−1, 1) for the nested-tanh DCN; d of the next tick
  Eigen::VectorXd output;  ///< output_gain ⊙ x_dcn
  Eigen::VectorXi receptive_fields;  ///< granule cells per joint after the tick (0 for an external layer)
  std::int64_t ticks = 0;            ///< accepted ticks

  /// All matrices N × C and vectors N, zero.
  void resize(int joints, int channels);
};

}  // namespace mcnn::cerebellum
