#include "mcnn/plants/two_link_arm.hpp"

#include "mcnn/io/field_yaml.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace mcnn::plants {

TwoLinkArm::TwoLinkArm(const TwoLinkArmParameters& p)
    : RigidBodyPlant(2, p.substep, Eigen::Vector2d(p.q1, p.q2), Eigen::Vector2d(p.qdot1, p.qdot2)), p_(p) {
  if (!(p.m1 > 0 && p.m2 > 0 && p.l1 > 0 && p.l2 > 0) || p.I1 < 0 || p.I2 < 0 || p.friction1 < 0 || p.friction2 < 0 ||
      p.armature1 < 0 || p.armature2 < 0 || p.payload < 0 || p.lc1 < 0 || p.lc2 < 0) {
    throw std::invalid_argument(
        "two-link arm: masses and lengths must be > 0; inertias, friction, armature, payload >= 0");
  }
  parameters_changed();
}

void TwoLinkArm::parameters_changed() noexcept {
  m2e_ = p_.m2 + p_.payload;
  lc2e_ = (p_.m2 * p_.lc2 + p_.payload * p_.l2) / m2e_;
  I2e_ = p_.I2 + p_.m2 * (p_.lc2 - lc2e_) * (p_.lc2 - lc2e_) + p_.payload * (p_.l2 - lc2e_) * (p_.l2 - lc2e_);
}

void TwoLinkArm::acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                              const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& qddot) const noexcept {
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double m1 = p_.m1, lc1 = p_.lc1, l1 = p_.l1, m2 = m2e_, lc2 = lc2e_, I2 = I2e_;
  const double M11 = p_.I1 + m1 * lc1 * lc1 + I2 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + p_.armature1;
  const double M12 = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
  const double M22 = I2 + m2 * lc2 * lc2 + p_.armature2;
  const double h = m2 * l1 * lc2 * s2;
  const double g1 = (m1 * lc1 + m2 * l1) * p_.gravity * std::cos(q[0]) + m2 * lc2 * p_.gravity * std::cos(q[0] + q[1]);
  const double g2 = m2 * lc2 * p_.gravity * std::cos(q[0] + q[1]);
  const double r1 = tau[0] + h * (2.0 * qdot[0] * qdot[1] + qdot[1] * qdot[1]) - g1 - p_.friction1 * qdot[0];
  const double r2 = tau[1] - h * qdot[0] * qdot[0] - g2 - p_.friction2 * qdot[1];
  const double det = M11 * M22 - M12 * M12;  // > 0: M is positive definite
  qddot[0] = (M22 * r1 - M12 * r2) / det;
  qddot[1] = (M11 * r2 - M12 * r1) / det;
}

void TwoLinkArm::forward_dynamics(const Eigen::Vector2d& q, const Eigen::Vector2d& qdot, const Eigen::Vector2d& tau,
                                  Eigen::Vector2d& qddot) const {
  Eigen::VectorXd qq = q, vv = qdot, out(2);
  acceleration(qq, vv, tau, out);
  qddot = out;
}

double TwoLinkArm::energy() const noexcept {
  const Eigen::VectorXd& q = this->q();
  const Eigen::VectorXd& v = this->qdot();
  const double c2 = std::cos(q[1]);
  const double m1 = p_.m1, lc1 = p_.lc1, l1 = p_.l1, m2 = m2e_, lc2 = lc2e_, I2 = I2e_;
  const double M11 = p_.I1 + m1 * lc1 * lc1 + I2 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + p_.armature1;
  const double M12 = I2 + m2 * (lc2 * lc2 + l1 * lc2 * c2);
  const double M22 = I2 + m2 * lc2 * lc2 + p_.armature2;
  const double T = 0.5 * (M11 * v[0] * v[0] + 2.0 * M12 * v[0] * v[1] + M22 * v[1] * v[1]);
  const double V = p_.gravity * ((m1 * lc1 + m2 * l1) * std::sin(q[0]) + m2 * lc2 * std::sin(q[0] + q[1]));
  return T + V;
}

void TwoLinkArm::signals(Eigen::Ref<Eigen::VectorXd> values) const noexcept {
  values[0] = p_.payload;
  values[1] = energy();
}

std::vector<std::string> TwoLinkArm::parameter_names() const {
  return {"m1", "m2", "payload", "friction1", "friction2", "armature1", "armature2", "gravity"};
}

double* TwoLinkArm::parameter(const std::string& name) {
  if (name == "m1") return &p_.m1;
  if (name == "m2") return &p_.m2;
  if (name == "payload") return &p_.payload;
  if (name == "friction1") return &p_.friction1;
  if (name == "friction2") return &p_.friction2;
  if (name == "armature1") return &p_.armature1;
  if (name == "armature2") return &p_.armature2;
  if (name == "gravity") return &p_.gravity;
  return nullptr;
}

PlantFactory TwoLinkArm::from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string&) {
  // The pairs may be given as one key: friction: 0.05 or friction: [0.05, 0.04] → friction1, friction2.
  const std::pair<const char*, std::array<const char*, 2>> pairs[] = {{"friction", {"friction1", "friction2"}},
                                                                      {"armature", {"armature1", "armature2"}},
                                                                      {"q0", {"q1", "q2"}},
                                                                      {"qdot0", {"qdot1", "qdot2"}}};
  YAML::Node own(YAML::NodeType::Map);
  for (const auto& kv : RigidBodyPlant::own_keys(section)) {
    const std::string key = kv.first.as<std::string>();
    bool paired = false;
    for (const auto& [name, members] : pairs) {
      if (key != name) continue;
      paired = true;
      const YAML::Node& v = kv.second;
      if (!v.IsScalar() && !(v.IsSequence() && v.size() == 2)) {
        rd.fail(v, "plant." + key, "expected a number or a list of 2 numbers");
      }
      for (std::size_t i = 0; i < 2; ++i) own.force_insert(YAML::Node(members[i]), v.IsScalar() ? v : v[i]);
    }
    if (!paired) own.force_insert(kv.first, kv.second);
  }
  TwoLinkArmParameters a;
  io::read_fields(rd, own, "plant.", a);
  return RigidBodyPlant::factory_from_yaml(rd, section, 2, [a] { return std::make_unique<TwoLinkArm>(a); });
}

}  // namespace mcnn::plants
