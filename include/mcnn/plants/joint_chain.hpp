#pragma once
/// @file
/// N independent joints with a configurable coupling between neighbours:
///   I_n q̈_n = τ_n − b_n q̇_n − c_n tanh(q̇_n / v_c) − m_n g r_n sin q_n + κ (q_{n−1} − q_n) + κ (q_{n+1} − q_n)
/// (inertia I, viscous friction b, Coulomb friction c smoothed over v_c = 0.01 rad/s so the RK4 stays
/// accurate, a gravity load m g r, and a spring κ to each neighbour; the end joints have one neighbour).

#include "mcnn/io/field_table.hpp"
#include "mcnn/plants/rigid_body_plant.hpp"

#include <vector>

namespace mcnn::plants {

struct JointChainParameters {
  Eigen::VectorXd inertia;  ///< I_n > 0 [kg·m²]
  Eigen::VectorXd viscous;  ///< b_n ≥ 0
  Eigen::VectorXd coulomb;  ///< c_n ≥ 0 [N·m]
  Eigen::VectorXd load;     ///< m_n g r_n ≥ 0 [N·m] (gravity torque amplitude)
  double coupling = 0.0;    ///< κ [N·m/rad]
  Eigen::VectorXd q0, qdot0;
  double substep = 0.001;

  /// N joints: inertia 0.05, viscous 0.1, no Coulomb friction, no load, no coupling, at rest at 0.
  static JointChainParameters uniform(int joints);

  static int joints(const JointChainParameters& p) { return static_cast<int>(p.inertia.size()); }
  /// The number of joints is not a field: it is given first (`joints` in files) and sizes the vectors.
  static constexpr auto fields() {
    using P = JointChainParameters;
    using io::sized_field;
    return std::make_tuple(
        sized_field("inertia", &P::inertia, &P::joints, "joint inertias I_n", "kg·m²", io::positive),
        sized_field("viscous", &P::viscous, &P::joints, "viscous friction b_n", "N·m·s/rad", io::non_negative),
        sized_field("coulomb", &P::coulomb, &P::joints, "Coulomb friction c_n", "N·m", io::non_negative),
        sized_field("load", &P::load, &P::joints, "gravity torque amplitude m_n g r_n", "N·m", io::non_negative),
        io::field("coupling", &P::coupling, "spring κ to each neighbour", "N·m/rad"),
        sized_field("q0", &P::q0, &P::joints, "initial positions", "rad"),
        sized_field("qdot0", &P::qdot0, &P::joints, "initial velocities", "rad/s"),
        io::field("substep", &P::substep, "RK4 step", "s", io::positive));
  }
};

class JointChain final : public RigidBodyPlant {
 public:
  explicit JointChain(const JointChainParameters& p);
  /// Reads a `plant: {type: joint_chain, ...}` section of an experiment file (keys: the fields of JointChainParameters;
  /// `joints` first, and RigidBodyPlant::common_keys()).
  static PlantFactory from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir);
  /// Scheduling names: inertia<n>, viscous<n>, coulomb<n>, load<n> (n = 1..N) and coupling.
  std::vector<std::string> parameter_names() const override;

 protected:
  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::Ref<const Eigen::VectorXd>& tau,
                    Eigen::VectorXd& qddot) const noexcept override;
  double* parameter(const std::string& name) override;
  void check_parameters() const override { io::check_bounds(p_, "plant."); }

 private:
  JointChainParameters p_;
};

}  // namespace mcnn::plants
