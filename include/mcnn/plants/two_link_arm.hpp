#pragma once
/// @file
/// A planar two-link arm in a vertical plane (angles from the horizontal x axis, gravity along −y):
///   M(q) q̈ + c(q, q̇) + g(q) + b ⊙ q̇ = τ, with
///   M11 = I1 + m1 lc1² + I2 + m2 (l1² + lc2² + 2 l1 lc2 cos q2) + a1,  M12 = I2 + m2 (lc2² + l1 lc2 cos q2),
///   M22 = I2 + m2 lc2² + a2,  h = m2 l1 lc2 sin q2,  c = (−h (2 q̇1 q̇2 + q̇2²), h q̇1²),
///   g = ((m1 lc1 + m2 l1) g cos q1 + m2 lc2 g cos(q1 + q2), m2 lc2 g cos(q1 + q2)),
/// where lc is the distance of a link's centre of mass from its joint, I its inertia about the centre
/// of mass and a the motor armature. An optional payload (point mass at the tip of link 2) can be
/// changed during a run; it folds into link 2's mass, centre of mass and inertia.

#include "mcnn/io/field_table.hpp"
#include "mcnn/plants/rigid_body_plant.hpp"

namespace mcnn::plants {

struct TwoLinkArmParameters {
  double m1 = 1.0, m2 = 0.8;                  ///< link masses [kg] (docs/model.md §7)
  double l1 = 0.3, l2 = 0.25;                 ///< link lengths [m]
  double lc1 = 0.15, lc2 = 0.125;             ///< centre-of-mass distances [m] (uniform rods: l/2)
  double I1 = 0.0075, I2 = 1.0 / 240.0;       ///< inertias about the centres of mass [kg·m²] (uniform rods: m l²/12)
  double friction1 = 0.05, friction2 = 0.05;  ///< viscous friction b [N·m·s/rad]
  double armature1 = 0.05, armature2 = 0.05;  ///< motor armature [kg·m²]
  double gravity = 9.81;                      ///< 0 switches gravity off
  double payload = 0.0;                       ///< point mass at the tip of link 2 [kg]
  double q1 = -1.0, q2 = 0.5, qdot1 = 0.0, qdot2 = 0.0;  ///< initial state
  double substep = 0.001;                                ///< RK4 step [s]

  /// In files the pairs friction1/2, armature1/2, (q1, q2) and (qdot1, qdot2) may also be given as
  /// `friction`, `armature`, `q0`, `qdot0`: one number for both joints or a list of two.
  static constexpr auto fields() {
    using P = TwoLinkArmParameters;
    using io::field;
    return std::make_tuple(
        field("m1", &P::m1, "mass of link 1", "kg", io::positive),
        field("m2", &P::m2, "mass of link 2", "kg", io::positive),
        field("l1", &P::l1, "length of link 1", "m", io::positive),
        field("l2", &P::l2, "length of link 2", "m", io::positive),
        field("lc1", &P::lc1, "joint 1 to the centre of mass of link 1", "m", io::non_negative),
        field("lc2", &P::lc2, "joint 2 to the centre of mass of link 2", "m", io::non_negative),
        field("I1", &P::I1, "inertia of link 1 about its centre of mass", "kg·m²", io::non_negative),
        field("I2", &P::I2, "inertia of link 2 about its centre of mass", "kg·m²", io::non_negative),
        field("friction1", &P::friction1, "viscous friction of joint 1", "N·m·s/rad", io::non_negative),
        field("friction2", &P::friction2, "viscous friction of joint 2", "N·m·s/rad", io::non_negative),
        field("armature1", &P::armature1, "motor armature of joint 1", "kg·m²", io::non_negative),
        field("armature2", &P::armature2, "motor armature of joint 2", "kg·m²", io::non_negative),
        field("gravity", &P::gravity, "gravitational acceleration (0: off)", "m/s²"),
        field("payload", &P::payload, "point mass at the tip of link 2", "kg", io::non_negative),
        field("q1", &P::q1, "initial angle of joint 1 from the horizontal", "rad"),
        field("q2", &P::q2, "initial angle of joint 2 relative to link 1", "rad"),
        field("qdot1", &P::qdot1, "initial velocity of joint 1", "rad/s"),
        field("qdot2", &P::qdot2, "initial velocity of joint 2", "rad/s"),
        field("substep", &P::substep, "RK4 step", "s", io::positive));
  }
};

class TwoLinkArm final : public RigidBodyPlant {
 public:
  explicit TwoLinkArm(const TwoLinkArmParameters& p);
  /// Reads a `plant: {type: two_link_arm, ...}` section of an experiment file (keys: the fields of
  /// TwoLinkArmParameters; friction, armature, q0 and qdot0 as pairs, and RigidBodyPlant::common_keys()).
  static PlantFactory from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir);
  /// q̈ for any state and torque (the plant's forward dynamics; for tests and model-based users).
  void forward_dynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot, const Eigen::Vector2d& tau,
                        Eigen::Vector2d& qddot) const;
  std::vector<std::string> parameter_names() const override;
  std::vector<std::string> signal_names() const override { return {"payload", "energy"}; }
  void signals(Eigen::Ref<Eigen::VectorXd> values) const noexcept override;
  /// Kinetic plus potential energy now.
  double energy() const noexcept;

 protected:
  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::Ref<const Eigen::VectorXd>& tau,
                    Eigen::VectorXd& qddot) const noexcept override;
  double* parameter(const std::string& name) override;
  void check_parameters() const override { io::check_bounds(p_, "plant."); }
  void parameters_changed() noexcept override;

 private:
  TwoLinkArmParameters p_;
  double m2e_ = 0, lc2e_ = 0, I2e_ = 0;  // link 2 with the payload folded in
};

}  // namespace mcnn::plants
