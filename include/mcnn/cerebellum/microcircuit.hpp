#pragma once
/// @file
/// One canonical cerebellar microcircuit (CCM): a Purkinje cell, its climbing-fibre (error) channel and
/// its four synapses PF–PC, PC–DCN, MF–DCN, IO–DCN (docs/model.md §3, steps 1–6).
///
/// The plasticity rules form one compile-time list, `PlasticityRules`: it fixes the parameters a
/// microcircuit carries (`ChannelParameters::rules`), the weights a circuit stores (one N × C matrix
/// per rule, in list order) and the order of the weights in files and CSV columns. Code that reads,
/// writes or checks rules iterates the list; only `microcircuit_step` names them, because the order in
/// which a tick applies them is the science and stays explicit. A new rule: its header, this list and
/// the step, the presets (circuit_parameters.cpp) and its tests (docs/extending.md).

#include "mcnn/cerebellum/io_dcn_rule.hpp"
#include "mcnn/cerebellum/mf_dcn_rule.hpp"
#include "mcnn/cerebellum/pc_dcn_rule.hpp"
#include "mcnn/cerebellum/pf_pc_rule.hpp"
#include "mcnn/cerebellum/signal_range.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace mcnn::cerebellum {

/// A compile-time list of plasticity rules. Each rule type has `name`, `weight` (the weight's name),
/// `fields()` (its parameters) and a `delta(...)`.
template <class... Rules>
struct RuleList {
  /// One parameter set per rule.
  using Parameters = std::tuple<Rules...>;
  static constexpr std::size_t size = sizeof...(Rules);

  /// Position of rule R in the list.
  template <class R>
  static constexpr std::size_t index() {
    constexpr std::array<bool, size> is{std::is_same_v<R, Rules>...};
    for (std::size_t i = 0; i < size; ++i) {
      if (is[i]) return i;
    }
    return size;
  }
  /// Calls f(std::type_identity<R>{}, index) for every rule R in order (no virtual calls: unrolled).
  template <class F>
  static constexpr void for_each(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) { (f(std::type_identity<Rules>{}, I), ...); }
    (std::index_sequence_for<Rules...>{});
  }
};

/// The synapses of every microcircuit, in the order of their weights in the state and in files.
using PlasticityRules = RuleList<PfPcRule, PcDcnRule, MfDcnRule, IoDcnRule>;

/// The plasticity and the error range of one canonical microcircuit (joint n, channel c).
struct ChannelParameters {
  PlasticityRules::Parameters rules;
  SignalRange range_io{-1.0, 1.0};  ///< range of the error e[n][c] mapped to io ∈ [−1, 1]

  template <class R>
  R& rule() {
    return std::get<R>(rules);
  }
  template <class R>
  const R& rule() const {
    return std::get<R>(rules);
  }
};

/// The weights of one microcircuit, indexed by the rule's position in `PlasticityRules`.
using MicrocircuitWeights = std::array<double, PlasticityRules::size>;

/// The signals of one microcircuit after a tick.
struct MicrocircuitSignals {
  double io = 0.0;       ///< Nsym(e; range_io)
  double x_pc = 0.0;     ///< w_pfpc · x̂_pf
  double p = 0.0;        ///< Nsym(x_pc; range_p)
  double d = 0.0;        ///< Nsym(x_dcn(k−1); range_dcn)
  double x_pcdcn = 0.0;  ///< w_pcdcn · p
  double x_mfdcn = 0.0;  ///< w_mfdcn · x_teach
  double x_iodcn = 0.0;  ///< w_iodcn · io
};

/// A leak on every weight, the σ- and e-modifications of adaptive control (docs/model.md §9.3):
/// w ← w + Δw − λ w with λ = σ (`sigma`) or λ = σ |io| (`error`, leaking only while the microcircuit
/// sees an error); `none` is the thesis's rule (λ = 0).
enum class WeightLeak { none, sigma, error };

/// Weight bounds applied after every change (no bounds: ±∞), and the leak.
struct WeightBounds {
  bool enabled = false;
  double lo = 0.0, hi = 0.0;
  WeightLeak leak = WeightLeak::none;
  double sigma = 0.0;  ///< σ per tick
  double operator()(double w) const { return enabled ? std::clamp(w, lo, hi) : w; }
  /// w + Δw − λ(io) w, then the bounds.
  double update(double w, double delta, double io) const {
    const double lambda = leak == WeightLeak::none ? 0.0 : leak == WeightLeak::sigma ? sigma : sigma * std::abs(io);
    return (*this)(w + delta - lambda * w);
  }
};

/// One tick of a microcircuit, in the order of docs/model.md §3: io; PF–PC change, x_pc; p and d;
/// PC–DCN change, x_pcdcn; MF–DCN change, x_mfdcn; IO–DCN change, x_iodcn. Each weight changes before
/// it is used; with `learn` false the weights are only read, and with `learn_pc_dcn` false the PC–DCN
/// weight is (JointParameters::pc_dcn_needs_pf). `io_past` holds the io of the earlier ticks the IO–DCN
/// rule reads (its sign-agreement drive and penalties; 0 before each tick). p = Nsym(x_pc; range_p) and
/// d = Nsym(x_dcn(k−1); range_dcn) (the joint's range_signal times its homeostatic scale λ, and
/// times its dcn_range_factor).
inline MicrocircuitSignals microcircuit_step(const ChannelParameters& ch, const SignalRange& range_p,
                                             const SignalRange& range_dcn, const WeightBounds& bound, bool learn,
                                             double error, double x_pf, double x_teach, double x_dcn_previous,
                                             const IoPast& io_past, MicrocircuitWeights& w, bool learn_pc_dcn = true) {
  double& w_pfpc = w[PlasticityRules::index<PfPcRule>()];
  double& w_pcdcn = w[PlasticityRules::index<PcDcnRule>()];
  double& w_mfdcn = w[PlasticityRules::index<MfDcnRule>()];
  double& w_iodcn = w[PlasticityRules::index<IoDcnRule>()];
  MicrocircuitSignals s;
  s.io = nsym(error, ch.range_io);
  if (learn) w_pfpc = bound.update(w_pfpc, ch.rule<PfPcRule>().delta(s.io), s.io);
  s.x_pc = w_pfpc * x_pf;
  s.p = nsym(s.x_pc, range_p);
  s.d = nsym(x_dcn_previous, range_dcn);
  if (learn && learn_pc_dcn) w_pcdcn = bound.update(w_pcdcn, ch.rule<PcDcnRule>().delta(s.p, s.d), s.io);
  s.x_pcdcn = w_pcdcn * s.p;
  if (learn) w_mfdcn = bound.update(w_mfdcn, ch.rule<MfDcnRule>().delta(s.p), s.io);
  s.x_mfdcn = w_mfdcn * x_teach;
  if (learn) w_iodcn = bound.update(w_iodcn, ch.rule<IoDcnRule>().delta(s.io, io_past), s.io);
  s.x_iodcn = w_iodcn * s.io;
  return s;
}

}  // namespace mcnn::cerebellum
