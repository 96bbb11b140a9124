#include "mcnn/cerebellum/circuit_config_yaml.hpp"

#include "mcnn/cerebellum/granular_layer_registry.hpp"
#include "mcnn/io/field_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <set>
#include <stdexcept>
#include <type_traits>

namespace mcnn::cerebellum {

namespace {

using io::YamlReader;

/// A YAML value as JSON: numbers, booleans and strings by their look, lists and maps recursively.
nlohmann::json yaml_to_json(const YAML::Node& node) {
  if (node.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& kv : node) j[kv.first.as<std::string>()] = yaml_to_json(kv.second);
    return j;
  }
  if (node.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& item : node) j.push_back(yaml_to_json(item));
    return j;
  }
  if (!node.IsScalar()) return nullptr;
  long long i = 0;
  double d = 0.0;
  bool b = false;
  if (YAML::convert<long long>::decode(node, i)) return i;
  if (YAML::convert<double>::decode(node, d)) return d;
  if (YAML::convert<bool>::decode(node, b)) return b;
  return node.as<std::string>();
}

struct Reader {
  const YamlReader& rd;
  CircuitParameters& p;

  /// A value of type T for every joint: one value, or a list of N.
  template <class T, class Set>
  void per_joint(const YAML::Node& node, const std::string& key, const io::Bounds& bounds, Set&& set) const {
    const int N = p.joints;
    if (io::is_single_value<T>(node)) {
      const T v = io::read_value<T>(rd, node, key, bounds);
      for (int n = 0; n < N; ++n) set(n, v);
      return;
    }
    if (!node.IsSequence() || static_cast<int>(node.size()) != N) {
      rd.fail(node, key, fmt::format("expected one value or a list of {} (one per joint)", N));
    }
    for (int n = 0; n < N; ++n) set(n, io::read_value<T>(rd, node[static_cast<std::size_t>(n)], key, bounds));
  }

  /// A value of type T for every microcircuit: one value, or N lists of C.
  template <class T, class Set>
  void per_channel(const YAML::Node& node, const std::string& key, const io::Bounds& bounds, Set&& set) const {
    const int N = p.joints, C = p.channels;
    if (io::is_single_value<T>(node)) {
      const T v = io::read_value<T>(rd, node, key, bounds);
      for (int n = 0; n < N; ++n) {
        for (int c = 0; c < C; ++c) set(n, c, v);
      }
      return;
    }
    if (!node.IsSequence() || static_cast<int>(node.size()) != N) {
      rd.fail(node, key, fmt::format("expected one value or {} joints, each a list of {} channels", N, C));
    }
    for (int n = 0; n < N; ++n) {
      const YAML::Node row = node[static_cast<std::size_t>(n)];
      if (!row.IsSequence() || static_cast<int>(row.size()) != C || io::is_single_value<T>(row)) {
        rd.fail(row, key, fmt::format("joint {}: expected a list of {} channel values", n + 1, C));
      }
      for (int c = 0; c < C; ++c) set(n, c, io::read_value<T>(rd, row[static_cast<std::size_t>(c)], key, bounds));
    }
  }

  /// `plasticity: {RULE: {PARAM: value or N × C, ...}, ...}` for the rules of PlasticityRules.
  void plasticity(const YAML::Node& node, const std::string& key) const {
    std::string names;
    PlasticityRules::for_each(
        [&]<class R>(std::type_identity<R>, std::size_t i) { names += (i == 0 ? "" : ", ") + std::string(R::name); });
    if (!node.IsMap()) rd.fail(node, key, "expected a map with " + names);
    for (const auto& rk : node) {
      const std::string rule = rk.first.as<std::string>();
      bool found = false;
      PlasticityRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
        if (found || rule != R::name) return;
        found = true;
        const std::string rule_key = key + "." + rule;
        if (!rk.second.IsMap())
          rd.fail(rk.second, rule_key, "expected a map of " + fmt::format("{}", fmt::join(io::field_names<R>(), ", ")));
        for (const auto& pk : rk.second) {
          const std::string param = pk.first.as<std::string>();
          bool known = false;
          io::for_each_field(R::fields(), [&](const auto& f) {
            if (known || f.name != param) return;
            known = true;
            using T = typename std::decay_t<decltype(f)>::value_type;  // double, or int (a lag in ticks)
            per_channel<T>(pk.second, rule_key + "." + param, f.bounds,
                           [&](int n, int c, T v) { f.of(p.at(n, c).template rule<R>()) = v; });
          });
          if (!known) {
            rd.fail(pk.first, rule_key + "." + param,
                    "unknown key (expected " + fmt::format("{}", fmt::join(io::field_names<R>(), ", ")) + ")");
          }
        }
      });
      if (!found) rd.fail(rk.first, key + "." + rule, "unknown key (expected " + names + ")");
    }
  }

  /// `granular: NAME` or `granular: {type: NAME, settings...}`.
  void granular(const YAML::Node& node, const std::string& key) const {
    std::string type;
    if (node.IsScalar()) {
      type = rd.scalar<std::string>(node, key, "a layer name");
    } else if (node.IsMap() && node["type"]) {
      type = rd.scalar<std::string>(node["type"], key + ".type", "a layer name");
    } else {
      rd.fail(node, key, "expected a layer name or a map with 'type' and the layer's settings");
    }
    if (type != kExternalGranular && !granular_layer_registered(type)) {
      std::string known = kExternalGranular;
      for (const std::string& name : granular_layer_names()) known += ", " + name;
      rd.fail(node.IsMap() ? node["type"] : node, key + (node.IsMap() ? ".type" : ""),
              "no granular layer of this name (known: " + known + ")");
    }
    p.granular = type;
    p.granular_settings = "{}";
    if (!node.IsMap()) return;
    if (type == kLwprGranular) {
      io::read_fields(rd, node, key + ".", p.lwpr, {"type"}, {"n_in", "n_out"});
      return;
    }
    nlohmann::json settings = yaml_to_json(node);
    settings.erase("type");
    if (type == kExternalGranular && !settings.empty()) rd.fail(node, key, "an external layer has no settings");
    p.granular_settings = settings.dump();
  }
};

}  // namespace

CircuitParameters circuit_parameters_from_yaml(const YAML::Node& root, const std::string& where,
                                               const std::string& key_prefix) {
  const YamlReader rd(where);
  const std::string& pre = key_prefix;
  if (!root.IsMap()) rd.fail(root, pre.empty() ? "(top level)" : pre.substr(0, pre.size() - 1), "expected a map");
  int dims[3] = {0, 0, 0};
  const char* dim_names[3] = {"joints", "channels", "inputs"};
  for (int i = 0; i < 3; ++i) {
    if (!root[dim_names[i]]) rd.fail(root, pre + dim_names[i], "missing required key");
    dims[i] = io::read_value<int>(rd, root[dim_names[i]], pre + dim_names[i], io::Bounds{1.0, 100000.0});
  }
  CircuitParameters p = CircuitParameters::make(dims[0], dims[1], dims[2]);
  const Reader r{rd, p};

  // The preset first: explicit plasticity values override it.
  if (const YAML::Node v = root["preset"]) {
    const auto preset = io::read_value<PlasticityPreset>(rd, v, pre + "preset");
    try {
      p.apply_preset(preset);
    } catch (const std::invalid_argument& e) {
      rd.fail(v, pre + "preset", e.what());
    }
  }

  // Keys of the scalar table (the dimensions were read above), then the structured ones.
  std::set<std::string> structured = {"preset", "granular", "lwpr", "clip", "range_io", "plasticity"};
  for (const std::string_view name : io::field_names<JointParameters>()) structured.insert(std::string(name));
  YAML::Node scalars(YAML::NodeType::Map);
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (structured.count(key) == 0) scalars.force_insert(kv.first, kv.second);
  }
  io::read_fields(rd, scalars, pre, p, structured);

  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    const std::string full = pre + key;
    if (key == "granular") {
      r.granular(v, full);
    } else if (key == "lwpr") {
      if (!v.IsNull()) io::read_fields(rd, v, full + ".", p.lwpr, {}, {"n_in", "n_out"});
    } else if (key == "clip") {
      const SignalRange c = io::read_value<SignalRange>(rd, v, full);
      p.clip_weights = true;
      p.weight_min = c.lo;
      p.weight_max = c.hi;
    } else if (key == "range_io") {
      r.per_channel<SignalRange>(v, full, {}, [&](int n, int c, const SignalRange& x) { p.at(n, c).range_io = x; });
    } else if (key == "plasticity") {
      r.plasticity(v, full);
    } else {
      io::for_each_field(JointParameters::fields(), [&](const auto& f) {
        using T = typename std::decay_t<decltype(f)>::value_type;
        if (f.name != key) return;
        r.per_joint<T>(v, full, f.bounds, [&](int n, const T& x) { f.of(p.joint[static_cast<std::size_t>(n)]) = x; });
      });
    }
  }
  if (p.granular != kLwprGranular && p.granular != kExternalGranular) {
    try {
      (void)make_granular_layer(p);  // the layer's own checks of its settings, reported at the key
    } catch (const std::invalid_argument& e) {
      rd.fail(root["granular"], pre + "granular", e.what());
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(
        fmt::format("{}: {}{}", where, pre.empty() ? "" : "in " + pre.substr(0, pre.size() - 1) + ": ", e.what()));
  }
  return p;
}

CircuitParameters load_circuit_config(const std::string& path) {
  const YAML::Node root = io::load_config_file(path);
  return circuit_parameters_from_yaml(root, path);
}

}  // namespace mcnn::cerebellum
