#include "mcnn/control/planner_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace mcnn::control {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, PlannerParser> parsers;
  Registry() {
    parsers.emplace("sinusoid", &SinusoidPlanner::from_yaml);
    parsers.emplace("minimum_jerk", &MinimumJerkPlanner::from_yaml);
    parsers.emplace("table", &TableTrajectoryPlanner::from_yaml);
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void register_planner_type(const std::string& type, PlannerParser parse) {
  if (type.empty() || !parse) throw std::invalid_argument("planner type: needs a name and a parser");
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (!r.parsers.emplace(type, std::move(parse)).second) {
    throw std::invalid_argument(fmt::format("planner type '{}' is already registered", type));
  }
}

std::vector<std::string> planner_type_names() {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, parse] : r.parsers) names.push_back(name);
  return names;
}

std::shared_ptr<const Planner> planner_from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                                 const std::string& dir) {
  const std::string known = fmt::format("{}", fmt::join(planner_type_names(), ", "));
  if (!section.IsMap() || !section["type"])
    rd.fail(section, "reference", "expected a map with a 'type' (" + known + ")");
  const std::string type = rd.scalar<std::string>(section["type"], "reference.type", "a reference type");
  PlannerParser parse;
  {
    Registry& r = registry();
    const std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.parsers.find(type);
    if (it != r.parsers.end()) parse = it->second;
  }
  if (!parse) rd.fail(section["type"], "reference.type", "expected one of: " + known);
  try {
    return parse(rd, section, joints, dir);
  } catch (const io::ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    rd.fail(section, "reference", e.what());
  } catch (const std::runtime_error& e) {
    rd.fail(section, "reference.file", e.what());
  }
}

}  // namespace mcnn::control
