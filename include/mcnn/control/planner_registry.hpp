#pragma once
/// @file
/// Reference trajectories by type, for experiment files (`reference: {type: NAME, ...}`). Built in:
/// sinusoid, minimum_jerk, table (planner.hpp, each with its from_yaml); users register their own.

#include "mcnn/control/planner.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace mcnn::control {

/// Reads a `reference:` section for `joints` joints; `dir` is the experiment file's folder. Errors are
/// io::ConfigError naming the key ("reference.amplitude").
using PlannerParser = std::function<std::shared_ptr<const Planner>(const io::YamlReader& rd, const YAML::Node& section,
                                                                   int joints, const std::string& dir)>;

/// Registers `parse` for reference sections of `type` (set-up time; thread-safe); std::invalid_argument
/// if the type is taken.
void register_planner_type(const std::string& type, PlannerParser parse);

/// The registered types, sorted.
std::vector<std::string> planner_type_names();

/// Reads a reference section with the parser of its `type`.
std::shared_ptr<const Planner> planner_from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                                 const std::string& dir);

}  // namespace mcnn::control
