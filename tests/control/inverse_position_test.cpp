// The reference position as mossy fibres of the inverse circuit (`controller.inverse_position`,
// docs/model.md §5): the circuit's size, what reaches its granular layer, and the refusals.
#include "mcnn/cerebellum/lwpr_granular_layer.hpp"
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/controller_config_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

namespace mcnn::control {
namespace {

const std::string kBase = "{pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 0, correct_start: 0, ";

ControllerParameters from_yaml(const std::string& text) {
  return controller_parameters_from_yaml(io::YamlReader("c.yaml"), YAML::Load(text), 2, 0.02, Eigen::Vector2d(8, 3));
}

std::string error_of(const std::string& text) {
  try {
    CerebellarController c(from_yaml(text),
                           std::make_shared<SinusoidPlanner>(Eigen::Vector2d(0.3, 0.2), 0.25, Eigen::Vector2d::Zero(),
                                                             Eigen::Vector2d::Zero()));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(InversePosition, TheInverseCircuitGetsTheReferencePositionAsAThirdBlockOfMossyFibres) {
  const ControllerParameters p =
      from_yaml(kBase + "architecture: IV, inverse_position: true, inverse: {output_gain: 5}, forward: {}}");
  EXPECT_TRUE(p.inverse_position);
  EXPECT_EQ(p.inverse_circuit.inputs, 6);  // [q̇_r, q̇, q_r] of 2 joints
  EXPECT_EQ(p.forward_circuit.inputs, 4);  // [q̇_r, τ_tot(k−1)], unchanged
  EXPECT_TRUE(p.effective_wiring().circuit[1].position);
  EXPECT_FALSE(p.effective_wiring().circuit[0].position);

  // Thesis settings (no input scaling, norm_in = 1), learning from the first tick: the first sample
  // creates the first receptive field of each output at the mossy-fibre vector itself.
  const Eigen::Vector2d offset(0.7, -0.4), amplitude(0.3, 0.2);
  CerebellarController c(p, std::make_shared<SinusoidPlanner>(amplitude, 0.25, Eigen::Vector2d(0.5, 1.0), offset));
  const Eigen::Vector2d q(0.6, -0.35), qdot(0.1, -0.2);
  Eigen::VectorXd tau(2);
  ASSERT_EQ(c.update(0.0, q, qdot, tau), ControllerStatus::ok);
  const auto* layer = dynamic_cast<const cerebellum::LwprGranularLayer*>(c.inverse_circuit()->granular_layer());
  ASSERT_NE(layer, nullptr);
  const ControllerSignals& s = c.signals();
  // q_r(0) = offset + A sin φ, q̇_r(0) = 2π f A cos φ (docs/model.md §5).
  EXPECT_DOUBLE_EQ(s.q_r[0], 0.7 + 0.3 * std::sin(0.5));
  const double expected[6] = {s.qdot_r[0], s.qdot_r[1], qdot[0], qdot[1], s.q_r[0], s.q_r[1]};
  for (int out = 0; out < 2; ++out) {
    const Eigen::VectorXd centre = layer->model().receptive_field(out, 0).center;
    ASSERT_EQ(centre.size(), 6);
    for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(centre[i], expected[i]) << "output " << out << ", fibre " << i;
  }
  // The forward circuit's layer sees 4 fibres.
  const auto* fwd = dynamic_cast<const cerebellum::LwprGranularLayer*>(c.forward_circuit()->granular_layer());
  ASSERT_NE(fwd, nullptr);
  EXPECT_EQ(fwd->model().receptive_field(0, 0).center.size(), 4);
}

TEST(InversePosition, ItIsRefusedWithoutAnInverseCircuitOrWithTheWrongInputCount) {
  const std::string no_inverse = error_of(kBase + "architecture: III, inverse_position: true, forward: {}}");
  EXPECT_NE(no_inverse.find("c.yaml:1: key 'controller': controller: inverse_position needs an inverse circuit "
                            "(architecture II or IV, or a wiring with one)"),
            std::string::npos)
      << no_inverse;
  const std::string wrong = error_of(kBase + "architecture: II, inverse_position: true, inverse: {inputs: 4}}");
  EXPECT_NE(wrong.find("key 'controller.inverse.inputs': must be 6 here"), std::string::npos) << wrong;
  const std::string not_bool = error_of(kBase + "architecture: II, inverse_position: 3, inverse: {}}");
  EXPECT_NE(not_bool.find("controller.inverse_position"), std::string::npos) << not_bool;
  // The C++ API checks the circuit's size against the wiring.
  ControllerParameters p = from_yaml(kBase + "architecture: II, inverse: {}}");
  p.inverse_position = true;
  try {
    p.validate();
    ADD_FAILURE() << "a 4-input inverse circuit was accepted with inverse_position";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller: the inverse circuit must have 2 joints, 2 channels and 6 inputs (got 2, 2, 4)");
  }
}

}  // namespace
}  // namespace mcnn::control
