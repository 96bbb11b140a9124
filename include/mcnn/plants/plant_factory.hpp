#pragma once
/// @file
/// What reading a `plant:` section of an experiment file gives: the number of joints, what the robot
/// tells about itself (effort limits, where it has them) and a factory of fresh, configured plants.
/// Every plant type provides a `from_yaml` next to it that returns one (plant_registry.hpp).

#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/plants/plant.hpp"

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>

namespace mcnn::plants {

struct PlantFactory {
  int joints = 0;
  Eigen::VectorXd effort_limit;  ///< |τ_n| limits the plant enforces; empty when it has none
  /// The fixed integration step the plant advances by [s] (a MuJoCo model's), so that a control period
  /// must be a whole number of them; 0 when the plant integrates any duration (the analytic plants).
  double physics_step = 0.0;
  std::function<std::unique_ptr<Plant>()> make;  ///< a fresh plant with this configuration
};

/// Reads a plant section (a map with `type`); `dir` is the experiment file's folder, for relative
/// paths. Errors are io::ConfigError naming the file, line and key ("plant.m1").
using PlantParser =
    std::function<PlantFactory(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir)>;

}  // namespace mcnn::plants
