#pragma once
/// @file
/// The mutable state of a circuit: the weights of every microcircuit (one N × C matrix per plasticity
/// rule) and every internal signal of the last tick (docs/model.md §3), preallocated, readable without
/// copying. The signals are declared once, in `CircuitState::signal_fields()`; the state file, the
/// replay CSV and the experiment CSV take their names and order from it and from `PlasticityRules`.

#include "mcnn/cerebellum/microcircuit.hpp"
#include "mcnn/io/field_table.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string_view>
#include <tuple>
#include <vector>

namespace mcnn::cerebellum {

/// Where a signal is written besides the state file.
enum SignalOutput : unsigned {
  in_state_only = 0,
  in_replay = 1u << 0,      ///< a column of `mcnn replay`'s CSV
  in_experiment = 1u << 1,  ///< a column of each circuit in `mcnn run`'s CSV
};

/// N × C matrices are indexed (joint n, channel c); vectors by joint. All start at 0.
struct CircuitState {
  /// Synaptic weights (state that persists across ticks), one N × C matrix per rule of
  /// `PlasticityRules`, in list order. Read one with `weight<PfPcRule>()`.
  std::array<Eigen::MatrixXd, PlasticityRules::size> weights;
  // Signals of the last tick, per microcircuit.
  Eigen::MatrixXd io, x_pc, p, d, x_pcdcn, x_mfdcn, x_iodcn;
  // Signals of the last tick, per joint.
  Eigen::VectorXd x_pf, dcn_pc, dcn_mf, dcn_io, x_dcn, output;
  // Per joint: the homeostatic Purkinje range's running mean of x_pc² (state) and λ of the last tick.
  Eigen::VectorXd x_pc_power, p_scale;
  /// io of the H ticks before the last (H = CircuitParameters::io_history_ticks()), for the IO–DCN
  /// agreement drive's lag: N × (C·H), io of tick t in column block t mod H (state; empty when H = 0).
  Eigen::MatrixXd io_history;
  /// The IO–DCN oscillation penalty's running means (IoTurnover m, v) per microcircuit: N × 2C, columns
  /// 2c and 2c + 1 (state; empty when no channel has the penalty).
  Eigen::MatrixXd io_turnover;
  Eigen::VectorXi units;   ///< units of the granular layer per joint after the tick (LWPR: receptive fields)
  std::int64_t ticks = 0;  ///< accepted ticks

  template <class R>
  Eigen::MatrixXd& weight() {
    return weights[PlasticityRules::index<R>()];
  }
  template <class R>
  const Eigen::MatrixXd& weight() const {
    return weights[PlasticityRules::index<R>()];
  }

  /// A declared signal: an N × C matrix (per microcircuit), an N vector (per joint) or per-joint
  /// integers, with its name, doc, CSV column name ("rfs" for the units), the outputs it appears in
  /// (SignalOutput flags) and the member.
  template <class T>
  struct Signal {
    std::string_view name;
    std::string_view doc;
    std::string_view column;
    unsigned outputs;
    T CircuitState::*member;
  };

  /// Every signal of the last tick, in the order of the state file.
  static constexpr auto signal_fields() {
    using S = CircuitState;
    using M = Signal<Eigen::MatrixXd>;
    using V = Signal<Eigen::VectorXd>;
    constexpr unsigned r = in_replay, x = in_experiment;
    return std::make_tuple(
        M{"io", "Nsym(e[n][c]; range_io[n][c]), the inferior-olive signal", "io", r, &S::io},
        M{"x_pc", "Purkinje output w_pfpc · x̂_pf[n]", "x_pc", r, &S::x_pc},
        M{"p", "Nsym(x_pc; p_scale[n] · range_signal[n])", "p", r | x, &S::p},
        M{"d", "Nsym(x_dcn[n](k−1); dcn_range_factor[n] · range_signal[n])", "d", r, &S::d},
        M{"x_pcdcn", "w_pcdcn · p", "x_pcdcn", r, &S::x_pcdcn},
        M{"x_mfdcn", "w_mfdcn · x_teach[n]", "x_mfdcn", r, &S::x_mfdcn},
        M{"x_iodcn", "w_iodcn · io", "x_iodcn", r, &S::x_iodcn},
        V{"x_pf", "parallel-fibre signal (granular prediction)", "x_pf", r | x, &S::x_pf},
        V{"dcn_pc", "Σ_c x_pcdcn (0 when pc_on is false)", "dcn_pc", x, &S::dcn_pc},
        V{"dcn_mf", "Σ_c x_mfdcn (0 when mf_on is false)", "dcn_mf", x, &S::dcn_mf},
        V{"dcn_io", "Σ_c x_iodcn (0 when io_on is false)", "dcn_io", x, &S::dcn_io},
        V{"x_dcn", "DCN output before the gain; d of the next tick", "x_dcn", r | x, &S::x_dcn},
        V{"output", "output_gain ⊙ x_dcn", "output", in_state_only, &S::output},
        V{"x_pc_power", "running mean of x_pc² (the homeostatic Purkinje range)", "x_pc_power", in_state_only,
          &S::x_pc_power},
        V{"p_scale", "λ: p's range is λ · range_signal (1 without the homeostatic range)", "p_scale", x, &S::p_scale},
        Signal<Eigen::VectorXi>{"units", "units of the granular layer (LWPR: receptive fields)", "rfs", r | x,
                                &S::units});
  }

  /// All matrices N × C and vectors N, io_history N × (C·history_ticks) and io_turnover N × 2C (with
  /// `turnover`, else N × 0), zero.
  void resize(int joints, int channels, int history_ticks, bool turnover);
};

/// A column of a CSV of circuit signals: its name and where its values are (per joint: `real` or
/// `integer`, an N vector; per microcircuit: `matrix`, N × C). The pointers are into the state.
struct SignalColumn {
  std::string_view name;
  const Eigen::VectorXd* real = nullptr;
  const Eigen::VectorXi* integer = nullptr;
  const Eigen::MatrixXd* matrix = nullptr;
};

/// The per-microcircuit columns for `output` (SignalOutput): the weights first when `weights`, then
/// the N × C signals marked with `output`, in table order.
std::vector<SignalColumn> channel_columns(const CircuitState& s, unsigned output, bool weights);
/// The per-joint columns marked with `output`, in table order.
std::vector<SignalColumn> joint_columns(const CircuitState& s, unsigned output);

}  // namespace mcnn::cerebellum
