#pragma once
/// @file
/// Automatic settings (`mode: auto`, docs/model.md §9.2): the scales a user would otherwise write by
/// hand per joint (error ranges, signal ranges, output gains, granular input scaling) derived from
/// what a real robot reports: its effort limits, where it has them, the reference it is asked to
/// follow, and the errors and PID torques of the PID-only phase before learn_start.
///
/// During [0, learn_start) it observes, per joint n: the reference's range (A_n = half of
/// max q_r − min q_r) and peak speed V_n = max |q̇_r|, the RMS of ε and e_fb, and max |τ_fb|.
/// At the first tick at or after learn_start it fixes the scales (each floored at a small positive
/// value so that a flat reference cannot make one zero):
///   a_n   = A_n                                        position scale of the mossy fibre q_r (inverse_position)
///   s_ε,n = f · A_n      (or RMS ε_n when A_n = 0)     position-error range
///   s_e,n = f · V_n      (or RMS e_fb,n when V_n = 0)  velocity-error range
///   v_n   = V_n          (or max |q̇_n| when V_n = 0)   velocity scale of mossy fibres and teaching signal
///   T_n   = effort limit (or g · max |τ_fb,n| without one)  torque scale and inverse output gain
///   G_n   = k · v_n                                      forward output gain [rad/s]
/// The controller then feeds its circuits signals divided by these scales (mossy fibres, teaching
/// signal, errors: every circuit works on unit-scale signals with range_io = [−1, 1]) and multiplies
/// their outputs by T_n (inverse) or G_n (forward). Nsym(x / s; [−1, 1]) = Nsym(x; [−s, s]): the
/// error ranges are exactly ±s. The Purkinje and nuclear activities that the PC–DCN and MF–DCN rules
/// see, p = Nsym(x_pc; [−ρ_p, ρ_p]) and d = Nsym(x_dcn; [−ρ_d, ρ_d]), saturate at fractions ρ_p
/// (`purkinje_range`) and ρ_d (`nuclear_range`) of the unit scale (configure_circuit()); p's range
/// starts at ρ_p,min and follows γ × the RMS of x_pc up to ρ_p. Real-time safe after construction.

#include "mcnn/cerebellum/circuit_parameters.hpp"
#include "mcnn/control/architecture.hpp"
#include "mcnn/io/field_table.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace mcnn::control {

struct AutoScalingParameters {
  /// |τ_n| limits the robot reports (N entries > 0), or empty when it reports none.
  Eigen::VectorXd effort_limit;
  double error_fraction = 0.5;   ///< f: error ranges as a fraction of the reference's amplitude and speed
  double forward_gain = 2.0;     ///< k: the forward output gain in units of the reference's peak speed
  double torque_from_pid = 3.0;  ///< g: torque scale from the PID-only torques when no effort limit is known
  double min_scale = 1e-3;       ///< floor of every scale (rad, rad/s or N·m)
  double teach_factor = 1.0;     ///< c: the teaching signal is divided by c·T (inverse) or c·v (forward)
  double purkinje_range = 1.0;   ///< ρ_p: range_signal = [−ρ_p, ρ_p] of every joint (p saturates at ρ_p)
  double nuclear_range = 0.1;    ///< ρ_d: d saturates at ρ_d (dcn_range_factor = ρ_d / ρ_p)
  /// γ: p's range follows γ × the RMS of x_pc, between ρ_p,min and ρ_p (0: fixed at ρ_p).
  double purkinje_range_gain = 3.0;
  double purkinje_range_min = 0.1;     ///< ρ_p,min ≤ ρ_p: the smallest range of p (where it starts)
  double purkinje_range_time = 200.0;  ///< τ_h [s]: time constant of the RMS of x_pc
  /// The bounds against the learned circuit's oscillation (docs/model.md §9.3): the IO–DCN rule's
  /// crossing penalty b on the position-error channel, b_v on the velocity-error channel (channel 2 of
  /// every joint), and the nuclear-weight bounds β_mf and β_pc of every joint.
  double io_crossing_penalty = 1.0;
  double io_crossing_penalty_velocity = 0.0;
  /// κ: the IO–DCN rule's fast penalty on every channel, depression by MTP·κ·|io(k) − io(k−1)| (0: none;
  /// docs/model.md §9.3 "The fast penalty").
  double io_fast_penalty = 0.0;
  /// κ_o: the IO–DCN rule's oscillation penalty on every channel, depression by MTP·κ_o·r(k), the
  /// turnover ratio of the error's change over two ticks (0: none; docs/model.md §9.3 "The oscillation
  /// penalty").
  double io_oscillation_penalty = 2.0;
  double io_oscillation_time = 1.0;  ///< [s] the oscillation penalty's averaging time T·dt
  double mf_dcn_loop_gain = 0.5;     ///< β_mf: |Σ_c w_mfdcn| ≤ β_mf (< 1: the efference-copy loop a contraction)
  double pc_dcn_gain = 0.5;          ///< β_pc: Σ_c |w_pcdcn| ≤ β_pc
  bool io_dcn_nonnegative = true;    ///< w_iodcn ≥ 0 (the IO–DCN path stays negative feedback on the error)
  /// d [ticks]: the robot's sensor delay, what its user knows of it (an experiment takes its
  /// `sensors.delay` unless the file sets this); the IO–DCN agreement drive's lag is L = 2d + 1.
  int sensor_delay = 0;
  /// With d ≥ 1 and a forward circuit (III, IV): the dead-time predictor (dead_time_predictor.hpp,
  /// docs/model.md §9.5) adds Δq̇_d to e_tot, the velocity change the delay still hides.
  bool dead_time_predictor = true;
  double predictor_memory = 20.0;  ///< [s] its forgetting β = 1 − dt / memory (at least dt)
  /// M [ticks]: the inverse circuit's torque correction reaches the robot as the mean of its last M
  /// outputs (docs/model.md §9.6), against the learned loop's tick-rate chatter (1: applied as it is).
  int correction_average = 2;
  /// K_max: an LWPR granular layer whose max_fields is unset keeps at most max(K_max, capacity) fields per
  /// output, all preallocated (docs/model.md §9.2): no allocation and bounded work per tick.
  int granular_fields = 64;
  /// An LWPR granular layer predicts the offset of its nearest trustworthy field where none of its
  /// fields is active (lwpr nearest_offset; docs/model.md §9.2), instead of 0.
  bool granular_nearest_offset = true;
  /// A bounded LWPR granular layer whose store is full re-initialises its least-updated untrustworthy
  /// field where a sample finds no field active (lwpr recycle_fields; docs/model.md §9.2). Off: measured
  /// neutral on the suite and slower to lift a sagging shoulder (docs/benchmarks.md § Plant suite).
  bool granular_recycle_fields = false;
  /// The PC–DCN rule learns only where the granular layer predicts (x̂_pf ≠ 0; the joints'
  /// pc_dcn_needs_pf, docs/model.md §9.3).
  bool pc_dcn_gate = true;
  /// The PID ring guard (pid_ring_guard.hpp, docs/model.md §9.8): from learn_start, the error each
  /// joint's PID sees is scaled by σ_n, which falls while the PID's command alternates at the tick rate
  /// with an amplitude above a·T (ρ: how much the tick-rate band must dominate; W: its window and σ's
  /// fall time in ticks) and recovers towards 1 over `ring_recovery` seconds otherwise.
  bool pid_ring_guard = true;
  double ring_amplitude = 0.2;   ///< a: the alternation that counts, as a fraction of the torque scale T
  double ring_band_ratio = 2.0;  ///< ρ: H > ρ L, the tick-to-tick change's energy over the two-tick sum's
  double ring_window = 50.0;     ///< W [ticks]: the energies' window and σ's fall time
  double ring_recovery = 50.0;   ///< [s]: σ's recovery time constant
  /// m [ticks]: the lag of the guard's second pair of energies, over τ(k) ∓ τ(k − m), which sees the
  /// cycles of period near 2m (m = 2: the period-4 cycle behind a 1-tick sensor delay) that the
  /// two-tick pair cannot tell from white noise. It acts on a joint only if the PID alone rang in that
  /// band during the PID-only phase before learn_start (pid_ring_guard.hpp); 0: no second pair.
  int ring_second_lag = 2;

  static constexpr auto fields() {
    using P = AutoScalingParameters;
    using io::field;
    return std::make_tuple(
        field("error_fraction", &P::error_fraction, "error ranges as a fraction of the reference's amplitude and speed",
              "", io::positive),
        field("forward_gain", &P::forward_gain, "forward output gain per unit of the reference's peak speed", "",
              io::positive),
        field("torque_from_pid", &P::torque_from_pid,
              "torque scale per unit of the largest PID-only torque, without effort limits", "", io::positive),
        field("min_scale", &P::min_scale, "floor of every derived scale", "", io::positive),
        field("teach_factor", &P::teach_factor, "teaching-signal scale per unit of the torque or velocity scale", "",
              io::positive),
        field("purkinje_range", &P::purkinje_range,
              "range of x_pc mapped to the Purkinje activity p, per unit of the teaching signal's scale", "",
              io::Bounds{0.0, 1.0, true}),
        field("nuclear_range", &P::nuclear_range,
              "range of x_dcn mapped to the nuclear activity d, per unit of the output gain", "",
              io::Bounds{0.0, 1.0, true}),
        field("purkinje_range_gain", &P::purkinje_range_gain,
              "p's range follows this multiple of the RMS of x_pc (0: fixed at purkinje_range)", "", io::non_negative),
        field("purkinje_range_min", &P::purkinje_range_min,
              "the smallest range of p (where it starts), at most purkinje_range", "", io::Bounds{0.0, 1.0, true}),
        field("purkinje_range_time", &P::purkinje_range_time, "time constant of the RMS of x_pc that sets p's range",
              "s", io::positive),
        field("io_crossing_penalty", &P::io_crossing_penalty,
              "IO-DCN, position-error channel: a sign change of io depresses 1 + this times as much as agreement "
              "potentiates",
              "", io::non_negative),
        field("io_crossing_penalty_velocity", &P::io_crossing_penalty_velocity,
              "IO-DCN, velocity-error channel: a sign change of io depresses 1 + this times as much as agreement "
              "potentiates",
              "", io::non_negative),
        field("io_fast_penalty", &P::io_fast_penalty,
              "IO-DCN, every channel: the error's tick-to-tick change depresses by MTP times this per unit (0: none)",
              "", io::non_negative),
        field("io_oscillation_penalty", &P::io_oscillation_penalty,
              "IO-DCN, every channel: the error's change turning over within two ticks (the turnover ratio) "
              "depresses by MTP times this per unit (0: none)",
              "", io::non_negative),
        field("io_oscillation_time", &P::io_oscillation_time, "the oscillation penalty's averaging time", "s",
              io::positive),
        field("mf_dcn_loop_gain", &P::mf_dcn_loop_gain,
              "bound on |sum over channels of w_mfdcn|, the efference-copy loop gain (0: none)", "",
              io::Bounds{0.0, 1.0, false, true}),
        field("pc_dcn_gain", &P::pc_dcn_gain, "bound on the sum over channels of |w_pcdcn| (0: none)", "",
              io::non_negative),
        field("io_dcn_nonnegative", &P::io_dcn_nonnegative, "keep every w_iodcn at or above 0"),
        field("sensor_delay", &P::sensor_delay,
              "the robot's sensor delay; the IO-DCN agreement drive compares io with io 2d + 1 ticks earlier", "ticks",
              io::Bounds{0.0, 499.0}),
        field("dead_time_predictor", &P::dead_time_predictor,
              "with a sensor delay and a forward circuit, predict the velocity change the delay hides (a learned "
              "Smith predictor)"),
        field("predictor_memory", &P::predictor_memory, "the dead-time predictor's forgetting time", "s", io::positive),
        field("correction_average", &P::correction_average,
              "the inverse circuit's torque correction is the mean of its last this many outputs (1: none)", "ticks",
              io::Bounds{1.0, 100.0}),
        field("granular_fields", &P::granular_fields,
              "receptive fields per output that an LWPR granular layer preallocates and never exceeds, unless "
              "its max_fields is set",
              "fields", io::at_least_one),
        field("granular_nearest_offset", &P::granular_nearest_offset,
              "an LWPR granular layer predicts the offset of its nearest trustworthy field where none of its fields "
              "is active, instead of 0 (its lwpr nearest_offset)"),
        field("granular_recycle_fields", &P::granular_recycle_fields,
              "a full LWPR granular layer moves its least-updated untrustworthy field to a sample that activates no "
              "field, instead of making none (its lwpr recycle_fields)"),
        field("pc_dcn_gate", &P::pc_dcn_gate,
              "PC-DCN learns only on ticks where the granular layer predicts (x_pf not exactly 0)"),
        field("pid_ring_guard", &P::pid_ring_guard,
              "scale down a joint's PID error while its command alternates at the tick rate with a large amplitude"),
        field("ring_amplitude", &P::ring_amplitude,
              "the ring guard acts on alternations larger than this fraction of the torque scale", "", io::positive),
        field("ring_band_ratio", &P::ring_band_ratio,
              "the ring guard acts when the command's tick-to-tick change has this many times the energy of its "
              "two-tick sum",
              "", io::positive),
        field("ring_window", &P::ring_window, "the ring guard's energy window and the fall time of its scale", "ticks",
              io::Bounds{2.0, 1e6}),
        field("ring_recovery", &P::ring_recovery, "the time constant of the ring guard scale's recovery to 1", "s",
              io::positive),
        field("ring_second_lag", &P::ring_second_lag,
              "the lag m of the ring guard's second test, on the command's change and sum over m ticks, for the "
              "joints whose PID alone rang in that band before learn_start (0: none; otherwise at least 2)",
              "ticks", io::Bounds{0.0, 1000.0}));
  }
  /// The inputs the runner derives from the plant (not read from a file; recorded with the configuration).
  static constexpr auto derived_fields() {
    using P = AutoScalingParameters;
    return std::make_tuple(io::field("effort_limit", &P::effort_limit, "the robot's reported effort limits", "N m"));
  }
  /// Throws std::invalid_argument naming the field (bounds, effort limits not N entries > 0,
  /// purkinje_range_conflict() and ring_second_lag_problem()).
  void validate(int joints) const;
  /// What is wrong with ring_second_lag ("must be 0 (no second pair) or ..."), or "" when it is 0 or ≥ 2;
  /// for readers that report it at the file's key.
  std::string ring_second_lag_problem() const;
  /// What is wrong with purkinje_range_min against purkinje_range ("must be at most ..."), or "" when
  /// ρ_p,min ≤ ρ_p; for readers that report it at the file's key.
  std::string purkinje_range_conflict() const;
  /// Puts a circuit in the automatic settings' form (docs/model.md §9.2): every joint's range_io
  /// [−1, 1], range_signal [−ρ_p, ρ_p], dcn_range_factor ρ_d / ρ_p, output_gain 1 (the scales are the
  /// controller's) and the homeostatic Purkinje range (gain γ, floor ρ_p,min / ρ_p, time constant
  /// τ_h / dt ticks, at least 1; `dt` the control period in s), the nuclear-weight bounds β_mf,
  /// β_pc and w_iodcn ≥ 0, and, unless `keep_agreement`, the IO–DCN sign-agreement drive `agreement` = 1 with the
  /// crossing penalty b and the lag `agreement_lag` = 2d + 1 on every microcircuit (§9.3), and, when the circuit's
  /// lwpr.max_fields is 0 (no limit), lwpr.max_fields = lwpr.capacity = max(granular_fields, lwpr.capacity), and
  /// with granular_nearest_offset lwpr.nearest_offset = true, with granular_recycle_fields lwpr.recycle_fields = true.
  /// It writes
  /// every field of JointParameters' table and each channel's range_io, whatever they held: those are the keys a file
  /// in automatic mode may not set (derived_circuit_keys()).
  void configure_circuit(cerebellum::CircuitParameters& circuit, double dt, bool keep_agreement = false) const;
  /// The circuit keys configure_circuit() derives: the names of JointParameters' fields, then "range_io".
  static std::vector<std::string_view> derived_circuit_keys();
  /// The plasticity.io_dcn keys configure_circuit() writes unless `keep_agreement`: a file that sets any of
  /// them keeps its own IO–DCN rule.
  static std::vector<std::string_view> io_dcn_keys();
};

/// The observed statistics and the scales derived from them (one instance per controller).
class AutoScaling {
 public:
  AutoScaling() = default;
  AutoScaling(int joints, AutoScalingParameters p);

  /// Adds one PID-only tick: the reference, the errors, the measured velocity and the PID torque.
  void observe(const Eigen::Ref<const Eigen::VectorXd>& q_r, const Eigen::Ref<const Eigen::VectorXd>& qdot_r,
               const Eigen::Ref<const Eigen::VectorXd>& epsilon, const Eigen::Ref<const Eigen::VectorXd>& e_fb,
               const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& tau_fb) noexcept;
  /// Fixes the scales from what was observed (the rule of the file comment). Real-time safe.
  void finalise() noexcept;
  bool finalised() const noexcept { return finalised_; }
  /// Ticks observed.
  std::int64_t observed() const noexcept { return count_; }
  /// The scale a circuit input of this signal is divided by (1 before finalise()).
  const Eigen::VectorXd& scale(LoopSignal s) const noexcept;
  /// The scale a circuit's teaching signal of this kind is divided by: c·scale(s) (1 before finalise()).
  const Eigen::VectorXd& teach_scale(LoopSignal s) const noexcept;
  /// The factor a circuit output of this kind is multiplied by: T (dtau_c) or G (dqdot_c); 1 before finalise().
  const Eigen::VectorXd& output_gain(LoopSignal output) const noexcept;
  /// The derived numbers and where each came from, as a JSON object (summary.json's `auto_settings`).
  std::string report_json() const;

  /// The statistics and scales in the order a state file holds them (A: io::detail binary writer/reader).
  template <class A>
  void describe(A& a) {
    a.scalar("auto count", count_);
    a.scalar("auto finalised", finalised_);
    for (Eigen::VectorXd* v : {&qr_min_, &qr_max_, &qdotr_max_, &eps_sq_, &efb_sq_, &qdot_max_, &tau_max_, &s_eps_,
                               &s_efb_, &s_vel_, &s_tau_, &g_fwd_, &t_vel_, &t_tau_})
      a.vector("auto scaling", *v, static_cast<int>(ones_.size()));
    if (finalised_) set_position_scale();  // not stored: it follows from the range read above
  }

 private:
  AutoScalingParameters p_;
  std::int64_t count_ = 0;
  bool finalised_ = false;
  Eigen::VectorXd qr_min_, qr_max_, qdotr_max_, eps_sq_, efb_sq_, qdot_max_, tau_max_;
  /// A_n = (max q_r,n − min q_r,n) / 2 over the observed ticks; 0 before the first observation.
  double reference_amplitude(Eigen::Index n) const noexcept;
  /// s_pos,n = max(min_scale, A_n), the scale of q_r as a mossy fibre, from the observed range.
  void set_position_scale() noexcept;
  Eigen::VectorXd s_pos_, s_eps_, s_efb_, s_vel_, s_tau_, g_fwd_, t_vel_, t_tau_, ones_;
};

}  // namespace mcnn::control
