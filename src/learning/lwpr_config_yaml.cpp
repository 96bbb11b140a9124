#include "mcnn/learning/lwpr_config_yaml.hpp"

#include "learning/learner_config_yaml.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace mcnn::learning {

void apply_lwpr_yaml(const YAML::Node& node, LwprParameters& p, const std::string& where,
                     const std::set<std::string>& allowed_extra) {
  detail::apply_fields_yaml(node, p, where, allowed_extra, "LWPR");
}

LwprConfigFile load_lwpr_config_file(const std::string& path, int n_in, int n_out) {
  const YAML::Node root = io::load_config_file(path);
  LwprConfigFile cfg;
  cfg.params = LwprParameters::defaults(n_in, n_out);
  apply_lwpr_yaml(root, cfg.params, path, {"epochs"});
  cfg.epochs = detail::read_epochs(root, path);
  return cfg;
}

}  // namespace mcnn::learning
