#pragma once
/// @file
/// The control schemes I–IV (docs/model.md §5) as a wiring table: for each circuit of a scheme, in
/// the order it ticks, where its mossy fibres, teaching signal and channel errors come from and which
/// correction its output becomes; and which error the PID sees. The controller executes the table,
/// so a new scheme is a new row (docs/extending.md).

#include <array>
#include <cstdint>
#include <string>

namespace mcnn::control {

/// The control schemes of docs/model.md §5.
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

/// A per-joint signal of the control loop (N entries each).
enum class LoopSignal : std::uint8_t {
  qdot_r,    ///< reference velocity q̇_r(t)
  qdot,      ///< measured velocity q̇(k)
  tau_prev,  ///< the command of the previous tick τ_tot(k−1)
  epsilon,   ///< position error ε = q_r − q
  e_fb,      ///< velocity error e_fb = q̇_r − q̇
  e_tot,     ///< e_fb + Δq̇_c (the forward correction of this tick, 0 before it is computed) + Δq̇_d
             ///< (the dead-time prediction, dead_time_predictor.hpp; 0 without one)
  dtau_c,    ///< the inverse model's torque correction Δτ_c
  dqdot_c,   ///< the forward model's velocity correction Δq̇_c
  q_r,       ///< reference position q_r(t)
};

/// The internal model a circuit learns; it selects the circuit's configuration
/// (ControllerParameters::forward_circuit or inverse_circuit).
enum class CircuitRole : std::uint8_t { forward, inverse };
/// "forward" or "inverse" (the name in files, CSV columns and messages).
const char* to_string(CircuitRole r) noexcept;

/// How one circuit sits in the loop. Its circuit has N joints, 2 channels and 2N mossy fibres, or 3N
/// with `position`.
struct CircuitWiring {
  CircuitRole role;
  std::array<LoopSignal, 2> mossy;   ///< mf = [mossy[0]; mossy[1]], then q_r with `position`
  LoopSignal teach;                  ///< x_teach
  std::array<LoopSignal, 2> errors;  ///< error of channel 1 and 2
  LoopSignal output;                 ///< its output becomes this correction
  bool position = false;             ///< mf also carries the reference position q_r (N more fibres)

  /// The number of mossy fibres of its circuit for N joints: (2 + position) N.
  int mossy_fibres(int joints) const noexcept { return (position ? 3 : 2) * joints; }
};

/// A scheme: up to two circuits in tick order, and the error the PID acts on.
struct ArchitectureWiring {
  int circuits = 0;
  std::array<CircuitWiring, 2> circuit{};
  LoopSignal pid_error = LoopSignal::e_fb;
};

/// The wiring of a scheme (docs/model.md §5, the table there).
const ArchitectureWiring& wiring(Architecture a) noexcept;

/// Whether the scheme has a circuit in that role.
bool uses_circuit(Architecture a, CircuitRole role) noexcept;
inline bool uses_inverse(Architecture a) noexcept { return uses_circuit(a, CircuitRole::inverse); }
inline bool uses_forward(Architecture a) noexcept { return uses_circuit(a, CircuitRole::forward); }

}  // namespace mcnn::control
