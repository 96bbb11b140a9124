#pragma once
/// @file
/// The cerebellar controller: a weak PID corrected by inverse and/or forward cerebellar circuits, in
/// the four architectures of SPEC §7, as a real-time block: configure once, then every control period
/// `update(t, q, q̇) → τ`. It never does I/O; a user with a real robot calls it from their own loop.
///
/// Per tick, with ε = q_r − q and e_fb = q̇_r − q̇ (SPEC §6):
///  - forward circuit (III, IV): mossy fibres [q̇_r, τ_tot(k−1)], teaching q̇(k), errors [ε, e_fb];
///    output Δq̇_c; e_tot = e_fb + Δq̇_c.
///  - inverse circuit (II, IV): mossy fibres [q̇_r, q̇], teaching τ_tot(k−1), errors [ε, e] with
///    e = e_fb (II) or e_tot (IV); output Δτ_c.
///  - τ_fb = PID(e_fb) (I, II) or PID(e_tot) (III, IV); τ_tot = τ_fb + Δτ_c (II, IV) or τ_fb.
///  In IV the forward circuit is ticked before the inverse one, which then sees e_tot of this tick.
/// The circuits learn only for learn_start ≤ t < learn_stop, and their outputs are applied only for
/// t ≥ correct_start (before that Δq̇_c = Δτ_c = 0, while the circuits still tick).

#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/control/pid.hpp"
#include "mcnn/control/planner.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>

namespace mcnn::control {

/// The control schemes of SPEC §7.
enum class Architecture {
  feedback_only,  ///< I:   τ = PID(e_fb)
  inverse,        ///< II:  τ = PID(e_fb) + Δτ_c
  forward,        ///< III: τ = PID(e_fb + Δq̇_c)
  tandem,         ///< IV:  τ = PID(e_fb + Δq̇_c) + Δτ_c, forward circuit first
};

/// "I", "II", "III", "IV".
std::string to_string(Architecture a);
/// Parses "I".."IV" (or feedback_only, inverse, forward, tandem); throws std::invalid_argument.
Architecture architecture_from_string(const std::string& s);
constexpr bool uses_inverse(Architecture a) { return a == Architecture::inverse || a == Architecture::tandem; }
constexpr bool uses_forward(Architecture a) { return a == Architecture::forward || a == Architecture::tandem; }

struct ControllerParameters {
  Architecture architecture = Architecture::tandem;
  PidParameters pid;
  /// The inverse and forward circuits (N joints, 2 channels, 2N inputs); only those the architecture uses matter.
  cerebellum::CircuitParameters inverse_circuit;
  cerebellum::CircuitParameters forward_circuit;
  double learn_start = 0.0;                                     ///< [s]
  double learn_stop = std::numeric_limits<double>::infinity();  ///< [s]
  double correct_start = 0.0;                                   ///< [s]
  /// Optional saturation of τ_tot per joint (e.g. effort limits); empty = none.
  Eigen::VectorXd torque_limit;

  /// Throws std::invalid_argument naming the problem: joint counts that differ between PID and circuits,
  /// circuits without 2 channels or 2N inputs, NaN times, a bad torque limit.
  void validate() const;
  int joints() const { return pid.joints(); }
};

/// What the controller computed in its last update (N entries each).
struct ControllerSignals {
  Eigen::VectorXd q_r, qdot_r;  ///< reference
  Eigen::VectorXd epsilon;      ///< ε = q_r − q
  Eigen::VectorXd e_fb;         ///< e_fb = q̇_r − q̇
  Eigen::VectorXd e_tot;        ///< e_fb + Δq̇_c (= e_fb without a forward circuit)
  Eigen::VectorXd tau_fb;       ///< PID torque
  Eigen::VectorXd dtau_c;       ///< inverse-model correction (0 when not applied)
  Eigen::VectorXd dqdot_c;      ///< forward-model correction (0 when not applied)
  Eigen::VectorXd tau_tot;      ///< command
  bool learning = false;        ///< circuits learned in this tick
  bool correcting = false;      ///< corrections were applied in this tick
};

/// Outcome of an update; on a rejection τ is left unchanged and nothing is updated.
enum class ControllerStatus : std::uint8_t {
  ok,
  granular_capacity_grown,  ///< done; a circuit's LWPR store grew (heap allocation)
  wrong_size,               ///< q, q̇ or τ does not have N entries
  non_finite_measurement,   ///< NaN or Inf in t, q or q̇
  circuit_rejected,         ///< a circuit rejected its tick
};
constexpr bool succeeded(ControllerStatus s) noexcept {
  return s == ControllerStatus::ok || s == ControllerStatus::granular_capacity_grown;
}
const char* describe(ControllerStatus s) noexcept;

class CerebellarController {
 public:
  /// Validates and allocates everything; the planner gives q_r, q̇_r and must have N joints.
  CerebellarController(ControllerParameters params, std::shared_ptr<const Planner> planner);

  /// One control period at time t with the measured q, q̇: writes τ_tot into `tau`. Real-time safe.
  [[nodiscard]] ControllerStatus update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                        Eigen::Ref<Eigen::VectorXd> tau) noexcept;

  const ControllerParameters& parameters() const noexcept { return params_; }
  const ControllerSignals& signals() const noexcept { return signals_; }
  /// The circuits (nullptr when the architecture does not use them).
  const cerebellum::Circuit* inverse_circuit() const noexcept { return inverse_ ? &*inverse_ : nullptr; }
  const cerebellum::Circuit* forward_circuit() const noexcept { return forward_ ? &*forward_ : nullptr; }

 private:
  ControllerParameters params_;
  std::shared_ptr<const Planner> planner_;
  Pid pid_;
  std::optional<cerebellum::Circuit> inverse_, forward_;
  ControllerSignals signals_;
  // preallocated circuit inputs
  Eigen::VectorXd mf_, teach_, out_, tau_prev_, e_pid_;
  Eigen::MatrixXd errors_;
};

}  // namespace mcnn::control
