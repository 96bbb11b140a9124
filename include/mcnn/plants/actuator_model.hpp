#pragma once
/// @file
/// What the plant receives from the controller: the commanded joint torques through a first-order
/// actuator lag, sampled at the control tick (docs/model.md §9.7). With time constant τ_a and tick dt,
///   y_k = a · y_{k−1} + (1 − a) · u_k,   a = exp(−dt / τ_a)   (τ_a = 0: y_k = u_k, the thesis's plants),
/// u_k the controller's command of tick k, y_k the torque held on the plant over tick k, y_{−1} = 0. A
/// command within the effort limits stays within them (y is a convex combination of commands).

#include "mcnn/io/field_table.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <string>

namespace mcnn::plants {

/// The `actuators:` section of an experiment file.
struct ActuatorParameters {
  double time_constant = 0.0;  ///< τ_a [s]; 0: no lag

  static constexpr auto fields() {
    using P = ActuatorParameters;
    return std::make_tuple(io::field("time_constant", &P::time_constant,
                                     "τ_a: a first-order lag between the commanded and the applied torque (0: none)",
                                     "s", io::Bounds{0.0, 1e3}));
  }
  /// Reads an `actuators:` section (io::ConfigError naming the key).
  static ActuatorParameters from_yaml(const io::YamlReader& rd, const YAML::Node& section);
};

/// The lag's parameters (a) and its state (y), preallocated; `apply` is real-time safe.
class ActuatorModel {
 public:
  /// Throws std::invalid_argument for joints < 1, dt ≤ 0 or τ_a < 0 (or not finite).
  ActuatorModel(int joints, ActuatorParameters p, double dt);
  /// y ← 0.
  void reset() noexcept { y_.setZero(); }
  /// y ← a y + (1 − a) u; returns y, the torque to apply over this tick. No allocation.
  const Eigen::VectorXd& apply(const Eigen::Ref<const Eigen::VectorXd>& command) noexcept;
  /// The pole a = exp(−dt / τ_a) (0 without a lag).
  double pole() const noexcept { return a_; }
  /// y as bytes, and its inverse (exact; the joint count must match).
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& where);

 private:
  double a_ = 0.0;
  Eigen::VectorXd y_;
};

}  // namespace mcnn::plants
