#include "mcnn/plants/pendulum.hpp"

#include "mcnn/io/field_yaml.hpp"

#include <cmath>
#include <stdexcept>

namespace mcnn::plants {

Pendulum::Pendulum(const PendulumParameters& p)
    : RigidBodyPlant(1, p.substep, Eigen::VectorXd::Constant(1, p.q0), Eigen::VectorXd::Constant(1, p.qdot0)), p_(p) {
  if (!(p.mass > 0.0) || !(p.length > 0.0) || p.damping < 0.0 || p.armature < 0.0) {
    throw std::invalid_argument("pendulum: mass and length must be > 0, damping and armature >= 0");
  }
}

double Pendulum::energy() const noexcept {
  const double I = p_.mass * p_.length * p_.length + p_.armature;
  return 0.5 * I * qdot()[0] * qdot()[0] + p_.mass * p_.gravity * p_.length * (1.0 - std::cos(q()[0]));
}

void Pendulum::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                            const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& qddot) const noexcept {
  const double I = p_.mass * p_.length * p_.length + p_.armature;
  qddot[0] = (tau[0] - p_.damping * qdot[0] - p_.mass * p_.gravity * p_.length * std::sin(q[0])) / I;
}

double* Pendulum::parameter(const std::string& name) {
  if (name == "mass") return &p_.mass;
  if (name == "length") return &p_.length;
  if (name == "damping") return &p_.damping;
  if (name == "armature") return &p_.armature;
  if (name == "gravity") return &p_.gravity;
  return nullptr;
}

PlantFactory Pendulum::from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string&) {
  PendulumParameters a;
  io::read_fields(rd, RigidBodyPlant::own_keys(section), "plant.", a);
  return RigidBodyPlant::factory_from_yaml(rd, section, 1, [a] { return std::make_unique<Pendulum>(a); });
}

}  // namespace mcnn::plants
