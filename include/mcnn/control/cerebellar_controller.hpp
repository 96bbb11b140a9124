#pragma once
/// @file
/// The cerebellar controller: a weak PID corrected by inverse and/or forward cerebellar circuits, in
/// the four architectures of docs/model.md §5, as a real-time lifecycle block: configure once, then
/// every control period `update(t, period, q, q̇, τ)`; `reset()` starts over; `save_state` /
/// `restore_state` checkpoint it exactly. It never does I/O; a user with a real robot calls it from
/// their own loop.
///
/// Per tick, with ε = q_r − q and e_fb = q̇_r − q̇ (docs/model.md §5), the circuits of the
/// architecture's wiring table (architecture.hpp) tick in order:
///  - forward circuit (III, IV): mossy fibres [q̇_r, τ_tot(k−1)], teaching q̇(k), errors [ε, e_fb];
///    output Δq̇_c; e_tot = e_fb + Δq̇_c (+ Δq̇_d, the dead-time prediction of automatic settings with a
///    sensor delay, dead_time_predictor.hpp).
///  - inverse circuit (II, IV): mossy fibres [q̇_r, q̇], teaching τ_tot(k−1), errors [ε, e] with
///    e = e_fb (II) or e_tot (IV); output Δτ_c.
///  - τ_fb = PID(e_fb) (I, II) or PID(e_tot) (III, IV); τ_tot = τ_fb + Δτ_c (II, IV) or τ_fb. In
///    automatic mode Δτ_c is the mean of the circuit's last M outputs (docs/model.md §9.6), and the PID
///    sees its error scaled by the ring guard's σ (pid_ring_guard.hpp, docs/model.md §9.8).
/// The circuits learn only for learn_start ≤ t < learn_stop, and their outputs are applied only for
/// t ≥ correct_start (before that Δq̇_c = Δτ_c = 0, while the circuits still tick).

#include "mcnn/cerebellum/network.hpp"
#include "mcnn/control/architecture.hpp"
#include "mcnn/control/auto_scaling.hpp"
#include "mcnn/control/dead_time_predictor.hpp"
#include "mcnn/control/inverse_model.hpp"
#include "mcnn/control/pid.hpp"
#include "mcnn/control/pid_ring_guard.hpp"
#include "mcnn/control/planner.hpp"
#include "mcnn/control/position_pid.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace mcnn::control {

/// The computed-torque baseline (docs/model.md §9.4): τ_ff = ID(q, q̇, q̈_r + 2ω e_fb + ω² ε), the exact
/// inverse dynamics of the plant around a critically damped error at ω. It replaces the weak PID
/// (τ_fb = 0) and is reported as Δτ_c. The floor of what a model-based controller reaches. The error
/// loop crosses over at 2.06 ω; ω is the lower of 2π·bandwidth and the bandwidth whose crossover
/// spends `phase_budget` on the loop's dead time (d + 1) dt, d the sensor delay:
/// ω = min(2π·bandwidth, φ / (2.06 (d + 1) dt)).
struct ComputedTorqueParameters {
  double bandwidth = 2.0;     ///< [Hz] the highest error-dynamics bandwidth ω / 2π
  double phase_budget = 0.5;  ///< φ [rad]: phase lag the dead time may cost at crossover
  int delay = 0;              ///< d: sensor delay [ticks] (the experiment runner fills it in from the sensors)

  static constexpr auto fields() {
    using P = ComputedTorqueParameters;
    return std::make_tuple(
        io::field("bandwidth", &P::bandwidth, "highest error dynamics bandwidth ω / 2π", "Hz", io::positive),
        io::field("phase_budget", &P::phase_budget, "phase lag the loop's dead time may cost at crossover", "rad",
                  io::Bounds{0.0, 1.2, true}));
  }
  /// The input the runner derives (not read from a file; recorded with the configuration).
  static constexpr auto derived_fields() {
    return std::make_tuple(io::field("delay", &ComputedTorqueParameters::delay, "sensor delay", "ticks"));
  }
  /// ω [rad/s] for the control period dt (> 0): the rule above.
  double omega(double dt) const;
};

/// The iterative-learning-control baseline (docs/model.md §9.4): a feed-forward table u over one period
/// of the reference (P = period / dt ticks), added to the weak PID as Δτ_c while correcting and
/// updated trial to trial while learning: u(i − λ) += γ [τ_fb(i) + 2π f KP ε(i)] at tick phase i, with
/// λ = `lead` ticks, f the reference frequency and KP the weak PID's gains (what the feedback had to
/// do, plus a position term the velocity PID lacks). Needs a periodic reference.
struct IlcParameters {
  double gain = 0.05;  ///< γ (0.05: stable on the suite's analytic plants, docs/benchmarks.md § Plant suite)
  int lead = 1;        ///< λ [ticks]

  static constexpr auto fields() {
    using P = IlcParameters;
    return std::make_tuple(io::field("gain", &P::gain, "learning gain γ", "", io::Bounds{0.0, 10.0, true}),
                           io::field("lead", &P::lead, "phase lead λ", "ticks", io::Bounds{0.0, 1000.0}));
  }
};

struct ControllerParameters {
  Architecture architecture = Architecture::tandem;
  PidParameters pid;
  /// The inverse and forward circuits (N joints, 2 channels, 2N inputs, 3N for the inverse circuit with
  /// inverse_position); only those the architecture uses matter.
  cerebellum::CircuitParameters inverse_circuit;
  cerebellum::CircuitParameters forward_circuit;
  double learn_start = 0.0;                                     ///< [s]
  double learn_stop = std::numeric_limits<double>::infinity();  ///< [s]
  double correct_start = 0.0;                                   ///< [s]
  /// Optional saturation of τ_tot per joint (e.g. effort limits); empty = none.
  Eigen::VectorXd torque_limit;
  /// A scheme of the user's own instead of the architecture's row of the wiring table
  /// (docs/extending.md, "A new architecture"); `architecture` then only names it in results.
  std::optional<ArchitectureWiring> custom_wiring;
  /// The inverse circuit's mossy fibres also carry the reference position q_r: [q̇_r, q̇, q_r]
  /// (docs/model.md §5), so that its granular layer can represent a torque that depends on the pose.
  bool inverse_position = false;
  /// Automatic settings (docs/model.md §9.2, auto_scaling.hpp): the circuits work on signals scaled
  /// by what the PID-only phase before learn_start showed, so their error ranges stay [−1, 1] and their
  /// gains 1 (AutoScalingParameters::configure_circuit puts a circuit in that form; the YAML reader
  /// does it). Empty: the thesis's hand-set ranges and gains (the default).
  std::optional<AutoScalingParameters> automatic;
  /// The computed-torque baseline; it needs an inverse model (CerebellarController::set_inverse_model).
  std::optional<ComputedTorqueParameters> computed_torque;
  /// The iterative-learning-control baseline; it needs a reference with a period.
  std::optional<IlcParameters> ilc;
  /// The tuned position-PID baseline (position_pid.hpp): it replaces the weak PID's law and gains.
  std::optional<PositionPidParameters> position_pid;

  /// The wiring in use: custom_wiring, or wiring(architecture); with inverse_position its inverse
  /// circuit's `position` is set.
  ArchitectureWiring effective_wiring() const noexcept {
    ArchitectureWiring w = custom_wiring ? *custom_wiring : wiring(architecture);
    for (int i = 0; i < w.circuits; ++i) {
      CircuitWiring& c = w.circuit[static_cast<std::size_t>(i)];
      if (c.role == CircuitRole::inverse && inverse_position) c.position = true;
    }
    return w;
  }
  /// Whether the wiring in use has a circuit in that role.
  bool uses(CircuitRole role) const noexcept;

  /// Throws std::invalid_argument naming the problem: joint counts that differ between PID and circuits,
  /// circuits without 2 channels or with other than CircuitWiring::mossy_fibres() inputs, inverse_position
  /// without an inverse circuit, NaN times, a bad torque limit, a custom wiring with more
  /// than two circuits or two in the same role, automatic settings without a PID-only phase
  /// (learn_start ≤ 0) or with bad effort limits, a position PID with bad inputs or beside computed torque.
  void validate() const;
  int joints() const { return pid.joints(); }
};

/// What the controller computed in its last update (N entries each).
struct ControllerSignals {
  Eigen::VectorXd q_r, qdot_r, epsilon, e_fb, e_tot, tau_fb, dtau_c, dqdot_c, dqdot_d, tau_tot, pid_scale;
  bool learning = false;    ///< circuits learned in this tick
  bool correcting = false;  ///< corrections were applied in this tick

  /// A per-joint signal: its name, the CSV column stem (`<column>_<joint>`), unit, doc, member, and
  /// whether the experiment CSV logs it.
  struct Signal {
    std::string_view name, column, unit, doc;
    Eigen::VectorXd ControllerSignals::*member;
    bool logged;
  };
  /// Every per-joint signal, declared once (the order of the CSV columns and the state file).
  static constexpr std::array<Signal, 11> fields() {
    using S = ControllerSignals;
    return {{{"q_r", "q_r", "rad", "reference position", &S::q_r, true},
             {"qdot_r", "qdot_r", "rad/s", "reference velocity", &S::qdot_r, true},
             {"epsilon", "eps", "rad", "position error ε = q_r − q", &S::epsilon, true},
             {"e_fb", "e_fb", "rad/s", "velocity error e_fb = q̇_r − q̇", &S::e_fb, true},
             {"e_tot", "e_tot", "rad/s", "e_fb + Δq̇_c + Δq̇_d (= e_fb without a forward circuit)", &S::e_tot, false},
             {"tau_fb", "tau_fb", "N·m", "PID torque", &S::tau_fb, true},
             {"dtau_c", "dtau_c", "N·m", "inverse-model correction (0 when not applied)", &S::dtau_c, true},
             {"dqdot_c", "dqdot_c", "rad/s", "forward-model correction (0 when not applied)", &S::dqdot_c, true},
             {"dqdot_d", "dqdot_d", "rad/s", "dead-time prediction (0 without one, or when not applied)", &S::dqdot_d,
              true},
             {"tau_tot", "tau_tot", "N·m", "command τ_tot", &S::tau_tot, true},
             {"pid_scale", "pid_scale", "", "the ring guard's scale σ of the PID's error (1 without one)",
              &S::pid_scale, true}}};
  }
};

/// Outcome of an update; on a rejection τ is left unchanged.
enum class ControllerStatus : std::uint8_t {
  ok,
  granular_capacity_grown,  ///< done; a circuit's granular layer grew its storage (heap allocation)
  wrong_size,               ///< q, q̇ or τ does not have N entries
  non_finite_measurement,   ///< NaN or Inf in t, q or q̇
  bad_period,               ///< the period is not finite and > 0
  circuit_rejected,         ///< a circuit rejected its tick: `failure()` says which and why
  no_inverse_model,         ///< computed torque without an inverse model, or the model failed
};
constexpr bool succeeded(ControllerStatus s) noexcept {
  return s == ControllerStatus::ok || s == ControllerStatus::granular_capacity_grown;
}
const char* describe(ControllerStatus s) noexcept;

/// Which circuit rejected the last failed update, and its reason.
struct ControllerFailure {
  const char* circuit = "";  ///< "forward" or "inverse"; "" when no circuit failed
  cerebellum::CircuitStatus status = cerebellum::CircuitStatus::ok;
};

class CerebellarController {
 public:
  /// Validates and allocates everything; the planner gives q_r, q̇_r and must have N joints.
  CerebellarController(ControllerParameters params, std::shared_ptr<const Planner> planner);

  /// One control period of length `period` [s] at time t with the measured q, q̇: writes τ_tot into
  /// `tau`. Real-time safe. The PID integrates and differentiates over `period`.
  [[nodiscard]] ControllerStatus update(double t, double period, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                        Eigen::Ref<Eigen::VectorXd> tau) noexcept;
  /// `update` with the configured period pid.dt.
  [[nodiscard]] ControllerStatus update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                        Eigen::Ref<Eigen::VectorXd> tau) noexcept {
    return update(t, params_.pid.dt, q, qdot, tau);
  }
  /// The inverse model the computed-torque baseline calls every tick (must be real-time safe).
  void set_inverse_model(InverseModel model) { inverse_model_ = std::move(model); }

  /// Back to the state after construction: PID history, circuits (weights, granular layers), the
  /// previous command and the signals. Not real-time (the granular layers may reallocate).
  void reset();

  /// The complete state (PID window, previous command, signals, every circuit with its granular
  /// layer) as a versioned, checksummed byte string, and its inverse: after restore_state, updates
  /// continue bit for bit as the saved controller's would. The configuration must be the same
  /// (std::runtime_error naming `where` and the difference otherwise); on error nothing changes.
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& where);

  const ControllerParameters& parameters() const noexcept { return params_; }
  const ControllerSignals& signals() const noexcept { return signals_; }
  /// Which circuit failed in the last update that returned circuit_rejected.
  const ControllerFailure& failure() const noexcept { return failure_; }
  /// The circuits, in tick order (the wiring of the architecture).
  const cerebellum::Network& network() const noexcept { return network_; }
  /// The circuits by role (nullptr when the architecture does not use them).
  const cerebellum::Circuit* inverse_circuit() const noexcept { return circuit_named("inverse"); }
  const cerebellum::Circuit* forward_circuit() const noexcept { return circuit_named("forward"); }
  /// The automatic settings' statistics and scales (meaningful with parameters().automatic).
  const AutoScaling& auto_scaling() const noexcept { return auto_; }
  /// The position-PID baseline's gains (empty vectors without one).
  const PositionPidGains& position_pid_gains() const noexcept { return position_gains_; }

 private:
  const cerebellum::Circuit* circuit_named(const char* name) const noexcept;
  const Eigen::VectorXd& value(LoopSignal s) const noexcept;

  ControllerParameters params_;
  std::shared_ptr<const Planner> planner_;
  ArchitectureWiring wiring_;  // a copy: the controller stays copyable
  Pid pid_;
  cerebellum::Network network_;
  ControllerSignals signals_;
  ControllerFailure failure_;
  AutoScaling auto_;
  InverseModel inverse_model_;
  Eigen::VectorXd qddot_des_, q_scratch_, qdot_plus_, qdot_minus_, tau_ct_;
  PositionPidGains position_gains_;
  Eigen::VectorXd position_integral_, tau_position_;  // ∫ε dt of the position PID, and its candidate τ
  Eigen::MatrixXd ilc_table_;                         // P × N feed-forward of the ILC baseline (empty without one)
  DeadTimePredictor predictor_;                       // inactive unless auto, d ≥ 1 and a forward circuit
  PidRingGuard ring_guard_;                           // inactive unless auto with circuits and pid_ring_guard
  // The correction average's state: the inverse circuit's last M outputs while correcting (0 before), N × M
  // columns used as a ring whose next column to overwrite (the oldest) is correction_slot_.
  Eigen::MatrixXd correction_history_;
  int correction_slot_ = 0;
  // preallocated circuit inputs
  Eigen::VectorXd qdot_, mf_, teach_, out_, tau_prev_, tau_applied_, e_pid_;
  Eigen::MatrixXd errors_;
};

/// The controller's configuration as canonical JSON (architecture, PID, times, torque limit and the
/// circuits it uses): the identity a state file is checked against.
std::string controller_parameters_json(const ControllerParameters& p);

}  // namespace mcnn::control
