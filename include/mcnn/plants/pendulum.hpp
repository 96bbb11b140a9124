#pragma once
/// @file
/// A single pendulum: a point mass m at distance l from the joint, q = 0 hanging down,
///   (m l² + armature) q̈ = τ − b q̇ − m g l sin q.
/// Its energy E = ½ (m l² + armature) q̇² + m g l (1 − cos q) is conserved when b = 0 and τ = 0.

#include "mcnn/io/field_table.hpp"
#include "mcnn/plants/rigid_body_plant.hpp"

namespace mcnn::plants {

struct PendulumParameters {
  double mass = 1.0;      ///< m [kg]
  double length = 0.5;    ///< l [m]
  double damping = 0.0;   ///< b [N·m·s/rad]
  double armature = 0.0;  ///< added rotor inertia [kg·m²]
  double gravity = 9.81;  ///< g [m/s²]
  double q0 = 0.0, qdot0 = 0.0;
  double substep = 0.001;  ///< RK4 step [s]

  static constexpr auto fields() {
    using P = PendulumParameters;
    using io::field;
    return std::make_tuple(field("mass", &P::mass, "point mass m", "kg", io::positive),
                           field("length", &P::length, "distance l of the mass from the joint", "m", io::positive),
                           field("damping", &P::damping, "viscous friction b", "N·m·s/rad", io::non_negative),
                           field("armature", &P::armature, "added rotor inertia", "kg·m²", io::non_negative),
                           field("gravity", &P::gravity, "gravitational acceleration g", "m/s²"),
                           field("q0", &P::q0, "initial angle (0: hanging down)", "rad"),
                           field("qdot0", &P::qdot0, "initial velocity", "rad/s"),
                           field("substep", &P::substep, "RK4 step", "s", io::positive));
  }
};

class Pendulum final : public RigidBodyPlant {
 public:
  explicit Pendulum(const PendulumParameters& p);
  /// Reads a `plant: {type: pendulum, ...}` section of an experiment file (keys: the fields of PendulumParameters,
  /// and RigidBodyPlant::common_keys()).
  static PlantFactory from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir);
  /// Mechanical energy now.
  double energy() const noexcept;
  std::vector<std::string> parameter_names() const override {
    return {"mass", "length", "damping", "armature", "gravity"};
  }
  std::vector<std::string> signal_names() const override { return {"energy"}; }
  void signals(Eigen::Ref<Eigen::VectorXd> values) const noexcept override { values[0] = energy(); }

 protected:
  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::Ref<const Eigen::VectorXd>& tau,
                    Eigen::VectorXd& qddot) const noexcept override;
  double* parameter(const std::string& name) override;
  void check_parameters() const override { io::check_bounds(p_, "plant."); }

 private:
  PendulumParameters p_;
};

}  // namespace mcnn::plants
