#include "mcnn/plants/plant_registry.hpp"

#include "mcnn/plants/joint_chain.hpp"
#include "mcnn/plants/mujoco_plant.hpp"
#include "mcnn/plants/pendulum.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <fmt/format.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace mcnn::plants {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, PlantParser> parsers;
  Registry() {
    parsers.emplace("two_link_arm", &TwoLinkArm::from_yaml);
    parsers.emplace("pendulum", &Pendulum::from_yaml);
    parsers.emplace("joint_chain", &JointChain::from_yaml);
    parsers.emplace("mujoco", &MujocoPlant::from_yaml);
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

void register_plant_type(const std::string& type, PlantParser parse) {
  if (type.empty() || !parse) throw std::invalid_argument("plant type: needs a name and a parser");
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  if (!r.parsers.emplace(type, std::move(parse)).second) {
    throw std::invalid_argument(fmt::format("plant type '{}' is already registered", type));
  }
}

std::vector<std::string> plant_type_names() {
  Registry& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, parse] : r.parsers) names.push_back(name);
  return names;
}

PlantFactory plant_from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir) {
  const std::vector<std::string> names = plant_type_names();
  const std::string known = fmt::format("{}", fmt::join(names, ", "));
  if (!section.IsMap() || !section["type"]) rd.fail(section, "plant", "expected a map with a 'type' (" + known + ")");
  const std::string type = rd.scalar<std::string>(section["type"], "plant.type", "a plant type");
  PlantParser parse;
  {
    Registry& r = registry();
    const std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.parsers.find(type);
    if (it != r.parsers.end()) parse = it->second;
  }
  if (!parse) rd.fail(section["type"], "plant.type", "expected one of: " + known);
  return parse(rd, section, dir);
}

}  // namespace mcnn::plants
