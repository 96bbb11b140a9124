#pragma once
/// @file
/// One canonical cerebellar microcircuit (CCM): a Purkinje cell, its climbing-fibre (error) channel and
/// its four synapses PF–PC, PC–DCN, MF–DCN, IO–DCN (SPEC §5.3 steps 1–6).

#include "mcnn/cerebellum/circuit_parameters.hpp"

#include <algorithm>

namespace mcnn::cerebellum {

/// The four synaptic weights of one microcircuit (references into the circuit's weight matrices).
struct MicrocircuitWeights {
  double& pf_pc;
  double& pc_dcn;
  double& mf_dcn;
  double& io_dcn;
};

/// The signals of one microcircuit after a tick.
struct MicrocircuitSignals {
  double io = 0.0;       ///< Nsym(e; range_io)
  double x_pc = 0.0;     ///< w_pfpc · x̂_pf
  double p = 0.0;        ///< Nsym(x_pc; range_signal)
  double d = 0.0;        ///< Nsym(x_dcn(k−1); range_signal)
  double x_pcdcn = 0.0;  ///< w_pcdcn · p
  double x_mfdcn = 0.0;  ///< w_mfdcn · x_teach
  double x_iodcn = 0.0;  ///< w_iodcn · io
};

/// Weight bounds applied after every change (no bounds: ±∞).
struct WeightBounds {
  bool enabled = false;
  double lo = 0.0, hi = 0.0;
  double operator()(double w) const { return enabled ? std::clamp(w, lo, hi) : w; }
};

/// One tick of a microcircuit, in the order of SPEC §5.3: io; PF–PC change, x_pc; p and d; PC–DCN
/// change, x_pcdcn; MF–DCN change, x_mfdcn; IO–DCN change, x_iodcn. Each weight changes before it is
/// used; with `learn` false the weights are only read.
inline MicrocircuitSignals microcircuit_step(const ChannelParameters& ch, const SignalRange& range_signal,
                                             const WeightBounds& bound, bool learn, double error, double x_pf,
                                             double x_teach, double x_dcn_previous, const MicrocircuitWeights& w) {
  MicrocircuitSignals s;
  s.io = nsym(error, ch.range_io);
  if (learn) w.pf_pc = bound(w.pf_pc + ch.pf_pc.delta(s.io));
  s.x_pc = w.pf_pc * x_pf;
  s.p = nsym(s.x_pc, range_signal);
  s.d = nsym(x_dcn_previous, range_signal);
  if (learn) w.pc_dcn = bound(w.pc_dcn + ch.pc_dcn.delta(s.p, s.d));
  s.x_pcdcn = w.pc_dcn * s.p;
  if (learn) w.mf_dcn = bound(w.mf_dcn + ch.mf_dcn.delta(s.p));
  s.x_mfdcn = w.mf_dcn * x_teach;
  if (learn) w.io_dcn = bound(w.io_dcn + ch.io_dcn.delta(s.io));
  s.x_iodcn = w.io_dcn * s.io;
  return s;
}

}  // namespace mcnn::cerebellum
