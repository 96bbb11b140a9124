#pragma once
/// @file
/// The `controller:` section of an experiment file: architecture, pid {kp, ki, kd, window, limit},
/// learn_start, learn_stop, correct_start, torque_limit, and the circuit keys of `inverse` and `forward`
/// (cerebellum/circuit_config_yaml.hpp; joints, channels and inputs are implied by the plant).

#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

namespace mcnn::control {

/// The largest PID integral window a file may ask for [samples] (its memory is N × W doubles).
inline constexpr int kMaxPidWindow = 100000;

/// Reads the section for N joints and the control period dt (io::ConfigError naming the key, e.g.
/// "controller.inverse.output_gain").
ControllerParameters controller_parameters_from_yaml(const io::YamlReader& rd, const YAML::Node& node, int N,
                                                     double dt);

}  // namespace mcnn::control
