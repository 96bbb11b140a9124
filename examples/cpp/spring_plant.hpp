// A new plant, the worked example of docs/extending.md ("A new plant"): one joint with a mass, a
// spring and a damper, m q̈ = τ − k q − b q̇, integrated by the RK4 of RigidBodyPlant (which also
// gives it initial spreads, scheduled changes and exact save/restore). Its parameters are a field
// table, so `from_yaml` is three lines; registering it makes `plant: {type: spring, ...}` valid in
// experiment files. tests/extending/extending_test.cpp runs it from a YAML experiment file.
#pragma once

#include <mcnn/io/field_yaml.hpp>
#include <mcnn/plants/plant_registry.hpp>
#include <mcnn/plants/rigid_body_plant.hpp>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace example {

struct SpringParameters {
  double mass = 0.5, stiffness = 2.0, damping = 0.1, q0 = 0.0, substep = 0.001;

  static constexpr auto fields() {
    using P = SpringParameters;
    using mcnn::io::field;
    return std::make_tuple(field("mass", &P::mass, "moving mass m", "kg", mcnn::io::positive),
                           field("stiffness", &P::stiffness, "spring constant k", "N/m", mcnn::io::non_negative),
                           field("damping", &P::damping, "viscous damping b", "N·s/m", mcnn::io::non_negative),
                           field("q0", &P::q0, "initial position", "m"),
                           field("substep", &P::substep, "RK4 step", "s", mcnn::io::positive));
  }
};

class SpringPlant final : public mcnn::plants::RigidBodyPlant {
 public:
  explicit SpringPlant(const SpringParameters& p)
      : RigidBodyPlant(1, p.substep, Eigen::VectorXd::Constant(1, p.q0), Eigen::VectorXd::Zero(1)), p_(p) {
    if (!(p.mass > 0.0)) throw std::invalid_argument("spring: mass must be > 0");
  }
  std::vector<std::string> parameter_names() const override { return {"mass", "stiffness", "damping"}; }

  /// `plant: {type: spring, mass, stiffness, damping, q0, substep, initial_spread, changes}`.
  static mcnn::plants::PlantFactory from_yaml(const mcnn::io::YamlReader& rd, const YAML::Node& section,
                                              const std::string&) {
    SpringParameters p;
    mcnn::io::read_fields(rd, own_keys(section), "plant.", p);
    return factory_from_yaml(rd, section, 1, [p] { return std::make_unique<SpringPlant>(p); });
  }
  static void register_once() {
    const std::vector<std::string> types = mcnn::plants::plant_type_names();
    if (std::find(types.begin(), types.end(), "spring") == types.end()) {
      mcnn::plants::register_plant_type("spring", &SpringPlant::from_yaml);
    }
  }

 protected:
  void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::Ref<const Eigen::VectorXd>& tau,
                    Eigen::VectorXd& qddot) const noexcept override {
    qddot[0] = (tau[0] - p_.stiffness * q[0] - p_.damping * qdot[0]) / p_.mass;
  }
  double* parameter(const std::string& name) override {
    if (name == "mass") return &p_.mass;
    if (name == "stiffness") return &p_.stiffness;
    if (name == "damping") return &p_.damping;
    return nullptr;
  }

 private:
  SpringParameters p_;
};

}  // namespace example
