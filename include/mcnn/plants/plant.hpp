#pragma once
/// @file
/// The plant interface: anything the controller drives — a simulation here, a robot in the user's loop.

#include <Eigen/Core>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcnn::plants {

/// A plant with `joints()` actuated joints. The experiment runner calls reset once per repetition,
/// then step once per control period, reading q and q̇ in between.
class Plant {
 public:
  virtual ~Plant() = default;
  virtual int joints() const noexcept = 0;
  /// Back to the initial state; `seed` drives any randomness of the initial state (same seed, same state).
  virtual void reset(std::uint64_t seed) = 0;
  /// Applies the torques `tau` (held constant, zero-order hold) for `duration` seconds. Real-time safe.
  virtual void step(const Eigen::Ref<const Eigen::VectorXd>& tau, double duration) noexcept = 0;
  /// Joint positions [rad] and velocities [rad/s] now.
  virtual const Eigen::VectorXd& q() const noexcept = 0;
  virtual const Eigen::VectorXd& qdot() const noexcept = 0;
  /// Simulated time [s] since reset.
  virtual double time() const noexcept = 0;
  /// The complete mutable state (time, q, q̇ and whatever else evolves: integrator state, applied
  /// parameter changes, random generators) as bytes, and its inverse: after
  /// `restore_state(save_state())` stepping continues bit for bit. Not real-time. A plant that
  /// cannot be saved throws std::logic_error (the default); `restore_state` throws
  /// std::runtime_error naming `where` for bytes of another plant, and leaves the plant unchanged.
  virtual std::string save_state() const { throw std::logic_error("this plant cannot save its state"); }
  virtual void restore_state(const std::string& /*bytes*/, const std::string& /*where*/) {
    throw std::logic_error("this plant cannot restore a state");
  }
  /// The plant's exact inverse dynamics at the current time: the torques τ that give the joint
  /// accelerations q̈ at the state (q, q̇) of the controlled joints, everything else as it is now
  /// (parameters, payloads, other bodies). Ground truth for baselines (computed torque), not for a
  /// controller of a real robot. Returns false when the plant has no model (the default). Real-time
  /// safe where implemented.
  virtual bool inverse_dynamics(const Eigen::Ref<const Eigen::VectorXd>& /*q*/,
                                const Eigen::Ref<const Eigen::VectorXd>& /*qdot*/,
                                const Eigen::Ref<const Eigen::VectorXd>& /*qddot*/,
                                Eigen::Ref<Eigen::VectorXd> /*tau*/) noexcept {
    return false;
  }
  /// Names and current values of extra ground-truth signals for logging (e.g. energy, a payload mass).
  virtual std::vector<std::string> signal_names() const { return {}; }
  virtual void signals(Eigen::Ref<Eigen::VectorXd> /*values*/) const noexcept {}
};

}  // namespace mcnn::plants
