#include "mcnn/plants/joint_chain.hpp"

#include "mcnn/io/field_yaml.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace mcnn::plants {

JointChainParameters JointChainParameters::uniform(int joints) {
  if (joints < 1) throw std::invalid_argument("joint chain: needs at least one joint");
  JointChainParameters p;
  p.inertia = Eigen::VectorXd::Constant(joints, 0.05);
  p.viscous = Eigen::VectorXd::Constant(joints, 0.1);
  p.coulomb = Eigen::VectorXd::Zero(joints);
  p.load = Eigen::VectorXd::Zero(joints);
  p.q0 = Eigen::VectorXd::Zero(joints);
  p.qdot0 = Eigen::VectorXd::Zero(joints);
  return p;
}

JointChain::JointChain(const JointChainParameters& p)
    : RigidBodyPlant(static_cast<int>(p.inertia.size()), p.substep, p.q0, p.qdot0), p_(p) {
  const auto n = p.inertia.size();
  if (p.viscous.size() != n || p.coulomb.size() != n || p.load.size() != n) {
    throw std::invalid_argument(fmt::format("joint chain: inertia, viscous, coulomb and load need {} entries each", n));
  }
  if (!(p.inertia.minCoeff() > 0.0) || p.viscous.minCoeff() < 0.0 || p.coulomb.minCoeff() < 0.0 ||
      p.load.minCoeff() < 0.0 || !std::isfinite(p.coupling)) {
    throw std::invalid_argument("joint chain: inertia must be > 0; friction and load >= 0; coupling finite");
  }
}

void JointChain::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                              const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& qddot) const noexcept {
  const Eigen::Index N = q.size();
  for (Eigen::Index n = 0; n < N; ++n) {
    double f =
        tau[n] - p_.viscous[n] * qdot[n] - p_.coulomb[n] * std::tanh(qdot[n] / 0.01) - p_.load[n] * std::sin(q[n]);
    if (n > 0) f += p_.coupling * (q[n - 1] - q[n]);
    if (n + 1 < N) f += p_.coupling * (q[n + 1] - q[n]);
    qddot[n] = f / p_.inertia[n];
  }
}

std::vector<std::string> JointChain::parameter_names() const {
  std::vector<std::string> names{"coupling"};
  for (int n = 1; n <= joints(); ++n) {
    for (const char* k : {"inertia", "viscous", "coulomb", "load"}) names.push_back(fmt::format("{}{}", k, n));
  }
  return names;
}

double* JointChain::parameter(const std::string& name) {
  if (name == "coupling") return &p_.coupling;
  for (int n = 1; n <= joints(); ++n) {
    if (name == fmt::format("inertia{}", n)) return &p_.inertia[n - 1];
    if (name == fmt::format("viscous{}", n)) return &p_.viscous[n - 1];
    if (name == fmt::format("coulomb{}", n)) return &p_.coulomb[n - 1];
    if (name == fmt::format("load{}", n)) return &p_.load[n - 1];
  }
  return nullptr;
}

PlantFactory JointChain::from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string&) {
  if (!section["joints"]) rd.fail(section, "plant.joints", "missing: a joint_chain needs 'joints'");
  const int n = io::read_value<int>(rd, section["joints"], "plant.joints", io::Bounds{1.0, 10000.0});
  JointChainParameters a = JointChainParameters::uniform(n);
  io::read_fields(rd, RigidBodyPlant::own_keys(section), "plant.", a, {"joints"});
  return RigidBodyPlant::factory_from_yaml(rd, section, n, [a] { return std::make_unique<JointChain>(a); });
}

}  // namespace mcnn::plants
