#pragma once
/// @file
/// Configuration of one Modular Cerebellar Circuit (MCC, SPEC §5): N joints (unit learning machines),
/// C channels (canonical microcircuits) per joint, D mossy-fibre inputs, one granular layer.
/// Immutable once a `Circuit` is built from it; its mutable state lives in `CircuitState`.

#include "mcnn/cerebellum/io_dcn_rule.hpp"
#include "mcnn/cerebellum/mf_dcn_rule.hpp"
#include "mcnn/cerebellum/pc_dcn_rule.hpp"
#include "mcnn/cerebellum/pf_pc_rule.hpp"
#include "mcnn/cerebellum/signal_range.hpp"
#include "mcnn/learning/lwpr_parameters.hpp"

#include <limits>
#include <string>
#include <vector>

namespace mcnn::cerebellum {

/// Where the parallel-fibre signal x̂_pf comes from.
enum class GranularKind {
  lwpr,      ///< an LWPR model with D inputs and N outputs, updated and queried every tick
  external,  ///< given to every tick by the caller (tests, or a user's own regressor)
};

/// How the deep cerebellar nuclei combine their three inputs.
enum class DcnKind {
  nested_tanh,  ///< x_dcn = k(−k(Σ x_pcdcn) + k(Σ x_mfdcn) + k(Σ x_iodcn)), k = tanh (thesis II.2.10–14)
  plain_sum,    ///< x_dcn = −Σ x_pcdcn + Σ x_mfdcn + Σ x_iodcn (Appendix B, Eq. B.25)
};

/// The four synapses and the error range of one canonical microcircuit (joint n, channel c).
struct ChannelParameters {
  PfPcRule pf_pc;
  PcDcnRule pc_dcn;
  MfDcnRule mf_dcn;
  IoDcnRule io_dcn;
  SignalRange range_io{-1.0, 1.0};  ///< range of the error e[n][c] mapped to io ∈ [−1, 1]
};

/// Per-joint settings of a unit learning machine.
struct JointParameters {
  SignalRange range_signal{-1.0, 1.0};  ///< range of x_pc and x_dcn for p and d
  double output_gain = 1.0;             ///< physical output = output_gain · x_dcn
};

/// The known parameter sets of the thesis.
enum class PlasticityPreset {
  appendix_b,  ///< Appendix B footnotes: PF–PC 1e−3/1e−3/170, PC–DCN and MF–DCN 1e−4/1e−4/2, IO–DCN 1e−4/1e−5/100
  table_c1_forward,  ///< Table C.1, forward-model column (N = 3, C = 2: per joint and channel)
  table_c1_inverse,  ///< Table C.1, inverse-model column (N = 3, C = 2)
};

/// Complete configuration of one circuit. Build with `CircuitParameters::make` and adjust.
struct CircuitParameters {
  int joints = 1;    ///< N ≥ 1
  int channels = 2;  ///< C ≥ 1
  int inputs = 2;    ///< D ≥ 1 (mossy fibres)

  GranularKind granular = GranularKind::lwpr;
  /// LWPR of the granular layer (n_in = D, n_out = N). `make` sets the authors' values (SPEC §5.1).
  learning::LwprParameters lwpr;

  DcnKind dcn = DcnKind::nested_tanh;
  bool pc_on = true;           ///< include the Purkinje (PC–DCN) term in the DCN
  bool mf_on = true;           ///< include the mossy-fibre (MF–DCN) term
  bool io_on = true;           ///< include the inferior-olive (IO–DCN) term
  bool learn_granular = true;  ///< update the granular layer every tick
  bool learn_synapses = true;  ///< apply the four plasticity rules every tick

  bool clip_weights = false;  ///< clip all four weights to [weight_min, weight_max] after each change
  double weight_min = -std::numeric_limits<double>::infinity();
  double weight_max = std::numeric_limits<double>::infinity();

  std::vector<JointParameters> joint;      ///< N entries
  std::vector<ChannelParameters> channel;  ///< N·C entries, index n·C + c (use `at`)

  ChannelParameters& at(int n, int c) { return channel[static_cast<std::size_t>(n * channels + c)]; }
  const ChannelParameters& at(int n, int c) const { return channel[static_cast<std::size_t>(n * channels + c)]; }

  /// N joints, C channels, D inputs; Appendix-B plasticity, ranges [−1, 1], gain 1, and the
  /// granular LWPR of the authors: init_D = 0.5·I, init_alpha = 100, w_gen = 0.4, w_prune = 0.95,
  /// diagonal metric, no metric learning, no meta learning (SPEC §5.1).
  static CircuitParameters make(int joints, int channels, int inputs);

  /// Sets the plasticity of every microcircuit from a preset. Table C.1 presets need N = 3, C = 2
  /// (std::invalid_argument otherwise).
  void apply_preset(PlasticityPreset preset);

  /// Throws std::invalid_argument naming the member for any inconsistency: sizes, ranges with
  /// lo ≥ hi, negative α or rates, non-finite values, a non-positive gain, an empty clip interval,
  /// LWPR dimensions ≠ (D, N) or invalid LWPR settings.
  void validate() const;
};

std::string to_string(GranularKind k);
std::string to_string(DcnKind k);
std::string to_string(PlasticityPreset p);

}  // namespace mcnn::cerebellum
