#include "mcnn/learning/rff_rls_config_yaml.hpp"

#include "mcnn/io/field_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace mcnn::learning {

void apply_rff_rls_yaml(const YAML::Node& node, RffRlsParameters& p, const std::string& where,
                        const std::set<std::string>& allowed_extra) {
  const io::YamlReader rd(where);
  if (!node.IsNull()) io::read_fields(rd, node, "", p, allowed_extra, {"n_in", "n_out"});
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
  }
}

RffRlsConfigFile load_rff_rls_config_file(const std::string& path, int n_in, int n_out) {
  const YAML::Node root = io::load_config_file(path);
  RffRlsConfigFile cfg;
  cfg.params = RffRlsParameters::defaults(n_in, n_out);
  apply_rff_rls_yaml(root, cfg.params, path, {"epochs"});
  if (root.IsMap() && root["epochs"]) {
    const io::YamlReader rd(path);
    cfg.epochs = rd.integer(root["epochs"], "epochs");
    if (cfg.epochs < 1) rd.fail(root["epochs"], "epochs", "must be >= 1");
  }
  return cfg;
}

}  // namespace mcnn::learning
