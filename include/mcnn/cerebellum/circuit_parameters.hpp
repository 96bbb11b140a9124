#pragma once
/// @file
/// Configuration of one Modular Cerebellar Circuit (MCC, docs/model.md §3): N joints (unit learning machines),
/// C channels (canonical microcircuits) per joint, D mossy-fibre inputs, one granular layer.
/// Immutable once a `Circuit` is built from it; its mutable state lives in `CircuitState`.

#include "mcnn/cerebellum/microcircuit.hpp"
#include "mcnn/cerebellum/signal_range.hpp"
#include "mcnn/learning/lwpr_parameters.hpp"

#include <limits>
#include <string>
#include <vector>

namespace mcnn::cerebellum {

/// The granular layer that ignores the mossy fibres: x̂_pf is given to every tick by the caller.
inline constexpr const char* kExternalGranular = "external";
/// The LWPR granular layer (the thesis's), configured by `CircuitParameters::lwpr`.
inline constexpr const char* kLwprGranular = "lwpr";

/// How the deep cerebellar nuclei combine their three inputs.
enum class DcnKind {
  nested_tanh,  ///< x_dcn = k(−k(Σ x_pcdcn) + k(Σ x_mfdcn) + k(Σ x_iodcn)), k = tanh (thesis II.2.10–14)
  plain_sum,    ///< x_dcn = −Σ x_pcdcn + Σ x_mfdcn + Σ x_iodcn (Appendix B, Eq. B.25)
};

/// Per-joint settings of a unit learning machine.
struct JointParameters {
  SignalRange range_signal{-1.0, 1.0};
  double output_gain = 1.0;
  /// κ: d = Nsym(x_dcn(k−1); κ · range_signal). 1 (the thesis's): one range for p and d.
  double dcn_range_factor = 1.0;
  /// The homeostatic Purkinje range (docs/model.md §3.2): p = Nsym(x_pc; λ_n · range_signal) with
  /// λ_n = clamp(γ √m_n / h, λ_min, 1), where m_n is a running mean of x_pc² over the joint's channels
  /// (m_n ← m_n + (mean_c x_pc² − m_n) / τ while learning, x_pc of the last tick) and h the half-width
  /// of range_signal. γ = `purkinje_range_gain`; 0 (the thesis's) keeps λ_n = 1.
  double purkinje_range_gain = 0.0;
  double purkinje_range_floor = 0.1;    ///< λ_min ∈ (0, 1]
  double purkinje_range_ticks = 1.0e4;  ///< τ ≥ 1, the running mean's time constant in ticks
  /// Bounds on the nuclear weights (docs/model.md §9.3), 0 = none (the thesis's): after the joint's
  /// microcircuits have learned, its MF–DCN weights are scaled so that |Σ_c w_mfdcn| ≤ β_mf (the
  /// one-tick efference-copy loop x_mfdcn = Σ_c w_mfdcn · x_teach stays a contraction) and its
  /// PC–DCN weights so that Σ_c |w_pcdcn| ≤ β_pc (a saturated p moves x_dcn's input by at most β_pc);
  /// with `io_dcn_nonnegative` its IO–DCN weights are floored at 0.
  double mf_dcn_loop_gain_max = 0.0;
  double pc_dcn_gain_max = 0.0;  ///< β_pc (0: none)
  /// w_iodcn ≥ 0 on every channel (false: the thesis's unbounded weight): the IO–DCN path is feedback
  /// on the error, and a negative weight would turn it into positive feedback.
  bool io_dcn_nonnegative = false;
  /// The PC–DCN rule learns only on ticks whose parallel-fibre signal x̂_pf[n] is not exactly 0 (false:
  /// every tick, the thesis's). A granular layer with no prediction (empty, or no field covering the
  /// input) gives exactly 0, so p = 0 and x_pcdcn = w_pcdcn · p = 0: the rule would move a weight whose
  /// effect nobody sees (LTD at p = 0, to its bound) until the layer predicts and it acts at once
  /// (docs/model.md §9.3, "The PC–DCN gate").
  bool pc_dcn_needs_pf = false;

  static constexpr auto fields() {
    using J = JointParameters;
    return std::make_tuple(
        io::field("range_signal", &J::range_signal, "range of x_pc and x_dcn mapped to p and d"),
        io::field("output_gain", &J::output_gain,
                  "physical output = output_gain · x_dcn (e.g. N·m for an inverse model)", "", io::positive),
        io::field("dcn_range_factor", &J::dcn_range_factor,
                  "the range of x_dcn mapped to d, as a multiple of range_signal", "", io::positive),
        io::field("purkinje_range_gain", &J::purkinje_range_gain,
                  "gamma: the range of x_pc mapped to p follows gamma x the RMS of x_pc (0: range_signal)", "",
                  io::non_negative),
        io::field("purkinje_range_floor", &J::purkinje_range_floor,
                  "the smallest range of x_pc mapped to p, as a fraction of range_signal", "",
                  io::Bounds{0.0, 1.0, true}),
        io::field("purkinje_range_ticks", &J::purkinje_range_ticks,
                  "time constant of the RMS of x_pc that sets p's range", "ticks", io::at_least_one),
        io::field("mf_dcn_loop_gain_max", &J::mf_dcn_loop_gain_max,
                  "bound on |sum over channels of w_mfdcn|, the efference-copy loop gain (0: none)", "",
                  io::non_negative),
        io::field("io_dcn_nonnegative", &J::io_dcn_nonnegative,
                  "keep every w_iodcn at or above 0 (the IO-DCN path stays negative feedback)"),
        io::field("pc_dcn_gain_max", &J::pc_dcn_gain_max, "bound on the sum over channels of |w_pcdcn| (0: none)", "",
                  io::non_negative),
        io::field("pc_dcn_needs_pf", &J::pc_dcn_needs_pf,
                  "PC-DCN learns only on ticks whose parallel-fibre signal is not exactly 0 (a granular layer "
                  "with no prediction)"));
  }
};

/// Which mossy fibres the granular layer's outputs see (docs/model.md §2.4).
enum class GranularLayout {
  all_inputs,  ///< one layer: every output sees all D inputs (the thesis's)
  per_joint,   ///< one layer per joint n, seeing inputs n, N + n, 2N + n, ... (and its neighbours'); cost linear in N
};

/// The known parameter sets of the thesis.
enum class PlasticityPreset {
  appendix_b,  ///< Appendix B footnotes: PF–PC 1e−3/1e−3/170, PC–DCN and MF–DCN 1e−4/1e−4/2, IO–DCN 1e−4/1e−5/100
  table_c1_forward,  ///< Table C.1, forward-model column (N = 3, C = 2: per joint and channel)
  table_c1_inverse,  ///< Table C.1, inverse-model column (N = 3, C = 2)
};

/// Complete configuration of one circuit. Build with `CircuitParameters::make` and adjust.
struct CircuitParameters {
  int joints = 1;
  int channels = 2;
  int inputs = 2;

  /// The granular layer: kLwprGranular, kExternalGranular or the name of a registered layer
  /// (granular_layer_registry.hpp), whose settings are `granular_settings`.
  std::string granular = kLwprGranular;
  /// Settings of a registered granular layer other than LWPR, as canonical JSON ("{}": none).
  std::string granular_settings = "{}";
  /// LWPR of the granular layer (n_in = D, n_out = N). `make` sets the authors' values (docs/model.md §2).
  learning::LwprParameters lwpr;

  DcnKind dcn = DcnKind::nested_tanh;
  bool pc_on = true;
  bool mf_on = true;
  bool io_on = true;
  bool learn_granular = true;
  bool learn_synapses = true;
  GranularLayout granular_layout = GranularLayout::all_inputs;
  int granular_neighbours = 0;  ///< per_joint: joints n − k … n + k feed joint n's layer

  bool clip_weights = false;  ///< clip all four weights to [weight_min, weight_max] after each change (`clip`)
  double weight_min = -std::numeric_limits<double>::infinity();
  double weight_max = std::numeric_limits<double>::infinity();
  WeightLeak leak = WeightLeak::none;  ///< docs/model.md §9.3 (`leak`, `leak_rate`)
  double leak_rate = 0.0;              ///< σ per tick

  /// The scalar settings of a circuit. The structured ones are read and written beside the table:
  /// `lwpr` (LwprParameters' table), `clip` ([lo, hi]), `preset`, the per-joint fields of
  /// JointParameters (a value or a list of N), the per-channel `range_io` and `plasticity.<rule>`
  /// (a value, or N lists of C).
  static constexpr auto fields() {
    using P = CircuitParameters;
    using io::field;
    constexpr io::Bounds dims{1.0, 100000.0};
    return std::make_tuple(field("joints", &P::joints, "N, joints (unit learning machines)", "", dims),
                           field("channels", &P::channels, "C, channels (canonical microcircuits) per joint", "", dims),
                           field("inputs", &P::inputs, "D, mossy-fibre inputs", "", dims),
                           field("dcn", &P::dcn, "how the deep cerebellar nuclei combine their three inputs"),
                           field("pc_on", &P::pc_on, "include the Purkinje (PC–DCN) term in the DCN"),
                           field("mf_on", &P::mf_on, "include the mossy-fibre (MF–DCN) term"),
                           field("io_on", &P::io_on, "include the inferior-olive (IO–DCN) term"),
                           field("learn_granular", &P::learn_granular, "update the granular layer every tick"),
                           field("learn_synapses", &P::learn_synapses, "apply the plasticity rules every tick"),
                           field("granular_layout", &P::granular_layout,
                                 "all_inputs: one granular layer sees every mossy fibre; per_joint: joint n's own "
                                 "layer sees inputs n, N + n, 2N + n, ... (docs/model.md §2.4)"),
                           field("granular_neighbours", &P::granular_neighbours,
                                 "per_joint layout: joint n's layer also sees the inputs of joints n − k … n + k",
                                 "joints", io::Bounds{0.0, 100000.0}),
                           field("leak", &P::leak,
                                 "none (the thesis), sigma (w leaks at σ per tick) or error (at σ |io|): "
                                 "docs/model.md §9.3"),
                           field("leak_rate", &P::leak_rate, "σ of the leak", "1/tick", io::Bounds{0.0, 1.0}));
  }

  std::vector<JointParameters> joint;      ///< N entries
  std::vector<ChannelParameters> channel;  ///< N·C entries, index n·C + c (use `at`)

  ChannelParameters& at(int n, int c) { return channel[static_cast<std::size_t>(n * channels + c)]; }
  const ChannelParameters& at(int n, int c) const { return channel[static_cast<std::size_t>(n * channels + c)]; }
  /// The ticks of io before the last one that the IO–DCN rule reads: max over the microcircuits of
  /// plasticity.io_dcn.agreement_lag and (with an oscillation penalty) 3, minus 1 (0: only the last tick's).
  int io_history_ticks() const;
  /// Whether a microcircuit's IO–DCN rule has an oscillation penalty (then the state keeps its running means).
  bool io_turnover_used() const;

  /// N joints, C channels, D inputs; Appendix-B plasticity, ranges [−1, 1], gain 1, and the
  /// granular LWPR of the authors: init_D = 0.5·I, init_alpha = 100, w_gen = 0.4, w_prune = 0.95,
  /// diagonal metric, no metric learning, no meta learning (docs/model.md §2).
  static CircuitParameters make(int joints, int channels, int inputs);

  /// Sets the plasticity of every microcircuit from a preset. Table C.1 presets need N = 3, C = 2
  /// (std::invalid_argument otherwise).
  void apply_preset(PlasticityPreset preset);

  /// Throws std::invalid_argument naming the member for any inconsistency: sizes, ranges with
  /// lo ≥ hi, negative α or rates, non-finite values, a non-positive gain, an empty clip interval,
  /// LWPR dimensions ≠ (D, N) or invalid LWPR settings.
  void validate() const;
};

std::string to_string(DcnKind k);
std::string to_string(PlasticityPreset p);

}  // namespace mcnn::cerebellum

template <>
struct mcnn::io::EnumNames<mcnn::cerebellum::DcnKind> {
  static constexpr std::array<std::pair<std::string_view, cerebellum::DcnKind>, 2> values{
      {{"nested_tanh", cerebellum::DcnKind::nested_tanh}, {"plain_sum", cerebellum::DcnKind::plain_sum}}};
};
template <>
struct mcnn::io::EnumNames<mcnn::cerebellum::WeightLeak> {
  static constexpr std::array<std::pair<std::string_view, cerebellum::WeightLeak>, 3> values{
      {{"none", cerebellum::WeightLeak::none},
       {"sigma", cerebellum::WeightLeak::sigma},
       {"error", cerebellum::WeightLeak::error}}};
};
template <>
struct mcnn::io::EnumNames<mcnn::cerebellum::GranularLayout> {
  static constexpr std::array<std::pair<std::string_view, cerebellum::GranularLayout>, 2> values{
      {{"all_inputs", cerebellum::GranularLayout::all_inputs}, {"per_joint", cerebellum::GranularLayout::per_joint}}};
};
template <>
struct mcnn::io::EnumNames<mcnn::cerebellum::PlasticityPreset> {
  static constexpr std::array<std::pair<std::string_view, cerebellum::PlasticityPreset>, 3> values{
      {{"appendix_b", cerebellum::PlasticityPreset::appendix_b},
       {"table_c1_forward", cerebellum::PlasticityPreset::table_c1_forward},
       {"table_c1_inverse", cerebellum::PlasticityPreset::table_c1_inverse}}};
};
