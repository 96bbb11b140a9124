#include "mcnn/control/planner_registry.hpp"

#include "mcnn/io/named_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

namespace mcnn::control {

namespace {

io::NamedRegistry<PlannerParser>& registry() {
  static io::NamedRegistry<PlannerParser> r({{"sinusoid", &SinusoidPlanner::from_yaml},
                                             {"minimum_jerk", &MinimumJerkPlanner::from_yaml},
                                             {"table", &TableTrajectoryPlanner::from_yaml}});
  return r;
}

}  // namespace

void register_planner_type(const std::string& type, PlannerParser parse) {
  if (type.empty() || !parse) throw std::invalid_argument("planner type: needs a name and a parser");
  if (!registry().add(type, std::move(parse))) {
    throw std::invalid_argument(fmt::format("planner type '{}' is already registered", type));
  }
}

std::vector<std::string> planner_type_names() { return registry().names(); }

std::shared_ptr<const Planner> planner_from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                                 const std::string& dir) {
  const std::string known = fmt::format("{}", fmt::join(planner_type_names(), ", "));
  if (!section.IsMap() || !section["type"])
    rd.fail(section, "reference", "expected a map with a 'type' (" + known + ")");
  const std::string type = rd.scalar<std::string>(section["type"], "reference.type", "a reference type");
  const std::optional<PlannerParser> parse = registry().find(type);
  if (!parse) rd.fail(section["type"], "reference.type", "expected one of: " + known);
  try {
    return (*parse)(rd, section, joints, dir);
  } catch (const io::ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    rd.fail(section, "reference", e.what());
  } catch (const std::runtime_error& e) {
    rd.fail(section, "reference.file", e.what());
  }
}

}  // namespace mcnn::control
