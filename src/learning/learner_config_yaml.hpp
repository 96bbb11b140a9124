#pragma once
// Shared by the YAML readers of the online regressors (lwpr_config_yaml.cpp, rff_rls_config_yaml.cpp).
// Private header (src/).

#include "mcnn/io/field_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>
#include <string>

namespace mcnn::learning::detail {

/// Reads the map `node` into `p` by its field table (n_in and n_out are implied by the data), keys in
/// `extra` skipped, then `p.validate()`; errors name WHERE (and the line and key). A null node keeps
/// the defaults; anything else than a map is "expected a map of WHAT parameters".
template <class P>
void apply_fields_yaml(const YAML::Node& node, P& p, const std::string& where, const std::set<std::string>& extra,
                       const char* what) {
  const io::YamlReader rd(where);
  if (!node.IsNull()) {
    if (!node.IsMap()) rd.fail(node, "(top level)", fmt::format("expected a map of {} parameters", what));
    io::read_fields(rd, node, "", p, extra, {"n_in", "n_out"});
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
  }
}

/// The `epochs` key of a `mcnn learn --config` file (≥ 1; 1 when absent).
inline int read_epochs(const YAML::Node& root, const std::string& path) {
  if (!root.IsMap() || !root["epochs"]) return 1;
  const io::YamlReader rd(path);
  const int epochs = rd.integer(root["epochs"], "epochs");
  if (epochs < 1) rd.fail(root["epochs"], "epochs", "must be >= 1");
  return epochs;
}

}  // namespace mcnn::learning::detail
