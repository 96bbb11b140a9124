#include "mcnn/learning/lwpr_config_yaml.hpp"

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
  const int n = p.n_in;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (key == "init_D") {
      if (v.IsScalar()) {
        p.init_D = rd.number(v, key) * Eigen::MatrixXd::Identity(n, n);
      } else if (v.IsSequence() && v.size() > 0 && v[0].IsScalar()) {
        p.init_D = rd.vector(v, key, n).asDiagonal();
      } else {
        p.init_D = rd.matrix(v, key, n);
      }
    } else if (key == "init_alpha") {
      p.init_alpha = v.IsScalar() ? Eigen::MatrixXd::Constant(n, n, rd.number(v, key)) : rd.matrix(v, key, n);
    } else if (key == "norm_in") {
      p.norm_in = rd.vector(v, key, n);
    } else if (key == "norm_out") {
      p.norm_out = rd.vector(v, key, p.n_out);
    } else if (key == "kernel") {
      p.kernel = rd.choice<Kernel>(v, key, {{"gaussian", Kernel::gaussian}, {"bisquare", Kernel::bisquare}});
    } else if (key == "diag_only") {
      p.diag_only = rd.boolean(v, key);
    } else if (key == "update_D") {
      p.update_D = rd.boolean(v, key);
    } else if (key == "meta") {
      p.meta = rd.boolean(v, key);
    } else if (key == "meta_rate") {
      p.meta_rate = rd.number(v, key);
    } else if (key == "penalty") {
      p.penalty = rd.number(v, key);
    } else if (key == "w_gen") {
      p.w_gen = rd.number(v, key);
    } else if (key == "w_prune") {
      p.w_prune = rd.number(v, key);
    } else if (key == "init_lambda") {
      p.init_lambda = rd.number(v, key);
    } else if (key == "tau_lambda") {
      p.tau_lambda = rd.number(v, key);
    } else if (key == "final_lambda") {
      p.final_lambda = rd.number(v, key);
    } else if (key == "add_threshold") {
      p.add_threshold = rd.number(v, key);
    } else if (key == "init_S2") {
      p.init_S2 = rd.number(v, key);
    } else if (key == "untrusted_offsets") {
      p.untrusted_offsets = rd.boolean(v, key);
    } else if (key == "capacity") {
      p.capacity = rd.integer(v, key);
    } else if (allowed_extra.count(key) == 0) {
      rd.fail(kv.first, key, "unknown key");
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
  }
}

LwprConfigFile load_lwpr_config_file(const std::string& path, int n_in, int n_out) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(fmt::format("{}: cannot open", path));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("{}:{}: YAML syntax error: {}", path, e.mark.line + 1, e.msg));
  }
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
