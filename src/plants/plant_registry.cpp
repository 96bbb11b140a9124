#include "mcnn/plants/plant_registry.hpp"

#include "mcnn/plants/joint_chain.hpp"
#include "mcnn/plants/mujoco_plant.hpp"
#include "mcnn/plants/pendulum.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include "mcnn/io/named_registry.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace mcnn::plants {

namespace {

io::NamedRegistry<PlantParser>& registry() {
  static io::NamedRegistry<PlantParser> r({{"two_link_arm", &TwoLinkArm::from_yaml},
                                           {"pendulum", &Pendulum::from_yaml},
                                           {"joint_chain", &JointChain::from_yaml},
                                           {"mujoco", &MujocoPlant::from_yaml}});
  return r;
}

}  // namespace

void register_plant_type(const std::string& type, PlantParser parse) {
  if (type.empty() || !parse) throw std::invalid_argument("plant type: needs a name and a parser");
  if (!registry().add(type, std::move(parse))) {
    throw std::invalid_argument(fmt::format("plant type '{}' is already registered", type));
  }
}

std::vector<std::string> plant_type_names() { return registry().names(); }

PlantFactory plant_from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir) {
  const std::vector<std::string> names = plant_type_names();
  const std::string known = fmt::format("{}", fmt::join(names, ", "));
  if (!section.IsMap() || !section["type"]) rd.fail(section, "plant", "expected a map with a 'type' (" + known + ")");
  const std::string type = rd.scalar<std::string>(section["type"], "plant.type", "a plant type");
  const std::optional<PlantParser> parse = registry().find(type);
  if (!parse) rd.fail(section["type"], "plant.type", "expected one of: " + known);
  return (*parse)(rd, section, dir);
}

}  // namespace mcnn::plants
