#include "mcnn/control/presets.hpp"

namespace mcnn::control {

ControllerParameters arm2_spec_setting(Architecture architecture) {
  ControllerParameters p;
  p.architecture = architecture;
  p.pid.kp = Eigen::Vector2d(2.9, 2.3);
  p.pid.ki = Eigen::Vector2d(1.94, 1.9);
  p.pid.kd = Eigen::Vector2d(0.005, 0.0001);
  p.pid.dt = 0.02;
  p.inverse_circuit = cerebellum::CircuitParameters::make(2, 2, 4);
  p.forward_circuit = cerebellum::CircuitParameters::make(2, 2, 4);
  for (auto* c : {&p.inverse_circuit, &p.forward_circuit}) {
    for (int n = 0; n < 2; ++n) {
      c->at(n, 0).range_io = {-0.2, 0.2};
      c->at(n, 1).range_io = {-0.8, 0.8};
    }
  }
  for (auto& j : p.inverse_circuit.joint) {
    j.range_signal = {-10.0, 10.0};
    j.output_gain = 5.0;
  }
  for (auto& j : p.forward_circuit.joint) {
    j.range_signal = {-1.0, 1.0};
    j.output_gain = 3.0;
  }
  p.learn_start = 20.0;
  p.correct_start = 28.0;
  return p;
}

std::shared_ptr<SinusoidPlanner> arm2_spec_reference() {
  return std::make_shared<SinusoidPlanner>(Eigen::Vector2d(0.4, 0.5), 0.25, Eigen::Vector2d::Zero(),
                                           Eigen::Vector2d(-1.0, 0.5));
}

plants::TwoLinkArmParameters arm2_spec_plant() { return plants::TwoLinkArmParameters{}; }

}  // namespace mcnn::control
