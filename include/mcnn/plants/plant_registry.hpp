#pragma once
/// @file
/// Plant types by name, for experiment files (`plant: {type: NAME, ...}`). Built in: two_link_arm,
/// pendulum, joint_chain, mujoco; users register their own at start-up (docs/extending.md).

#include "mcnn/plants/plant_factory.hpp"

#include <string>
#include <vector>

namespace mcnn::plants {

/// Registers `parse` for plant sections of `type` (set-up time; thread-safe). Throws
/// std::invalid_argument if the type is taken.
void register_plant_type(const std::string& type, PlantParser parse);

/// The registered types, sorted.
std::vector<std::string> plant_type_names();

/// Reads a plant section with the parser of its `type` (io::ConfigError for a missing or unknown type).
PlantFactory plant_from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir);

}  // namespace mcnn::plants
