#pragma once
// The plant suite's controller section in tests: examples/suite/shared/common.yaml's `controller`
// (the weak PID, learn_start, correct_start), as architecture IV in automatic mode.

#include "mcnn/control/controller_config_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <string>

namespace mcnn::control::test_support {

/// The suite's controller section with `architecture: IV` and `auto:` = `auto_keys` (a YAML map, e.g.
/// "{correction_average: 2}"), read as an experiment with `joints` joints at `dt`, effort limits
/// `effort_limit` and a sensor delay of `sensor_delay` ticks would read it.
inline ControllerParameters suite_controller(const std::string& auto_keys, int joints, double dt,
                                             const Eigen::VectorXd& effort_limit, int sensor_delay = 0) {
  const std::string file = MCNN_SOURCE_DIR "/examples/suite/shared/common.yaml";
  YAML::Node section = YAML::Clone(YAML::LoadFile(file)["controller"]);
  section["architecture"] = "IV";
  section["auto"] = YAML::Load(auto_keys);
  return controller_parameters_from_yaml(io::YamlReader(file), section, joints, dt, effort_limit, sensor_delay);
}

}  // namespace mcnn::control::test_support
