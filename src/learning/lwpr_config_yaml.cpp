#include "mcnn/learning/lwpr_config_yaml.hpp"

#include "mcnn/io/field_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace mcnn::learning {

void apply_lwpr_yaml(const YAML::Node& node, LwprParameters& p, const std::string& where,
                     const std::set<std::string>& allowed_extra) {
  const io::YamlReader rd(where);
  if (!node.IsMap()) {
    if (node.IsNull()) {
      p.validate();
      return;
    }
    rd.fail(node, "(top level)", "expected a map of LWPR parameters");
  }
  // The dimensions come from the data's columns or the circuit.
  io::read_fields(rd, node, "", p, allowed_extra, {"n_in", "n_out"});
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
  }
}

LwprConfigFile load_lwpr_config_file(const std::string& path, int n_in, int n_out) {
  const YAML::Node root = io::load_config_file(path);
  LwprConfigFile cfg;
  cfg.params = LwprParameters::defaults(n_in, n_out);
  apply_lwpr_yaml(root, cfg.params, path, {"epochs"});
  if (root.IsMap() && root["epochs"]) {
    const io::YamlReader rd(path);
    cfg.epochs = rd.integer(root["epochs"], "epochs");
    if (cfg.epochs < 1) rd.fail(root["epochs"], "epochs", "must be >= 1");
  }
  return cfg;
}

}  // namespace mcnn::learning
