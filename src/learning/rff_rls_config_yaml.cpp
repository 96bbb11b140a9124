#include "mcnn/learning/rff_rls_config_yaml.hpp"

#include "learning/learner_config_yaml.hpp"

namespace mcnn::learning {

void apply_rff_rls_yaml(const YAML::Node& node, RffRlsParameters& p, const std::string& where,
                        const std::set<std::string>& allowed_extra) {
  detail::apply_fields_yaml(node, p, where, allowed_extra, "random-feature RLS");
}

RffRlsConfigFile load_rff_rls_config_file(const std::string& path, int n_in, int n_out) {
  const YAML::Node root = io::load_config_file(path);
  RffRlsConfigFile cfg;
  cfg.params = RffRlsParameters::defaults(n_in, n_out);
  apply_rff_rls_yaml(root, cfg.params, path, {"epochs"});
  cfg.epochs = detail::read_epochs(root, path);
  return cfg;
}

}  // namespace mcnn::learning
