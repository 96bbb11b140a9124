#pragma once
/// @file
/// N independent joints with a configurable coupling between neighbours:
///   I_n q̈_n = τ_n − b_n q̇_n − c_n tanh(q̇_n / v_c) − m_n g r_n sin q_n + κ (q_{n−1} − q_n) + κ (q_{n+1} − q_n)
/// (inertia I, viscous friction b, Coulomb friction c smoothed over v_c = 0.01 rad/s so the RK4 stays
/// accurate, a gravity load m g r, and a spring κ to each neighbour; the end joints have one neighbour).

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
};

class JointChain final : public RigidBodyPlant {
 public:
  explicit JointChain(const JointChainParameters& p);
  /// Scheduling names: inertia<n>, viscous<n>, coulomb<n>, load<n> (n = 1..N) and coupling.
  std::vector<std::string> parameter_names() const override;

 protected:
  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::Ref<const Eigen::VectorXd>& tau,
                    Eigen::VectorXd& qddot) const noexcept override;
  double* parameter(const std::string& name) override;

 private:
  JointChainParameters p_;
};

}  // namespace mcnn::plants
