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
/// "controller.inverse.output_gain"). `mode: auto`, or no `inverse` / `forward` key at all, selects
/// the automatic settings (docs/model.md §9.2; `auto: {error_fraction, forward_gain, torque_from_pid,
/// min_scale, teach_factor, purkinje_range, nuclear_range}` tunes their rule), with `effort_limit` the plant's limits
/// (empty: it reports none) and `sensor_delay` the sensors' delay in ticks (taken unless `auto.sensor_delay` is given);
/// circuit keys that the rule derives (range_io, range_signal, output_gain) are then an error.
ControllerParameters controller_parameters_from_yaml(const io::YamlReader& rd, const YAML::Node& node, int N, double dt,
                                                     const Eigen::VectorXd& effort_limit = {}, int sensor_delay = 0);

}  // namespace mcnn::control
