#include "mcnn/cerebellum/circuit_config_yaml.hpp"

#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/learning/lwpr_config_yaml.hpp"

#include <fmt/format.h>

#include <functional>
#include <set>
#include <stdexcept>

namespace mcnn::cerebellum {

namespace {

struct Parser {
  io::YamlReader rd;
  int N, C;

  SignalRange range(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 2) rd.fail(node, key, "expected a range [lo, hi]");
    const SignalRange r{rd.number(node[0], key), rd.number(node[1], key)};
    if (!(r.lo < r.hi)) rd.fail(node, key, "lo must be smaller than hi");
    return r;
  }
  bool is_range(const YAML::Node& node) const { return node.IsSequence() && node.size() == 2 && node[0].IsScalar(); }

  /// A number for every (n, c), or a joint → channel nested list of numbers; `set(n, c, value)`.
  void per_channel(const YAML::Node& node, const std::string& key, bool non_negative,
                   const std::function<void(int, int, double)>& set) const {
    const auto value = [&](const YAML::Node& v) {
      const double x = rd.number(v, key);
      if (non_negative && !(x >= 0.0)) rd.fail(v, key, "must be >= 0");
      return x;
    };
    if (node.IsScalar()) {
      const double x = value(node);
      for (int n = 0; n < N; ++n) {
        for (int c = 0; c < C; ++c) set(n, c, x);
      }
      return;
    }
    if (!node.IsSequence() || static_cast<int>(node.size()) != N) {
      rd.fail(node, key, fmt::format("expected a number or a list of {} joints, each a list of {} channels", N, C));
    }
    for (int n = 0; n < N; ++n) {
      const YAML::Node row = node[static_cast<std::size_t>(n)];
      if (!row.IsSequence() || static_cast<int>(row.size()) != C) {
        rd.fail(row, key, fmt::format("joint {}: expected a list of {} channel values", n + 1, C));
      }
      for (int c = 0; c < C; ++c) set(n, c, value(row[static_cast<std::size_t>(c)]));
    }
  }

  void rule(const YAML::Node& node, const std::string& key, const std::set<std::string>& names,
            const std::function<void(const std::string&, int, int, double)>& set) const {
    if (!node.IsMap()) rd.fail(node, key, "expected a map of " + fmt::format("{}", fmt::join(names, ", ")));
    for (const auto& kv : node) {
      const std::string name = kv.first.as<std::string>();
      const std::string full = key + "." + name;
      if (names.count(name) == 0) rd.fail(kv.first, full, "unknown key");
      per_channel(kv.second, full, true, [&](int n, int c, double v) { set(name, n, c, v); });
    }
  }
};

}  // namespace

CircuitParameters circuit_parameters_from_yaml(const YAML::Node& root, const std::string& where) {
  const io::YamlReader rd(where);
  if (!root.IsMap()) rd.fail(root, "(top level)", "expected a map");
  for (const char* required : {"joints", "channels", "inputs"}) {
    if (!root[required]) rd.fail(root, required, "missing required key");
  }
  const int N = rd.integer(root["joints"], "joints");
  const int C = rd.integer(root["channels"], "channels");
  const int D = rd.integer(root["inputs"], "inputs");
  if (N < 1) rd.fail(root["joints"], "joints", "must be >= 1");
  if (C < 1) rd.fail(root["channels"], "channels", "must be >= 1");
  if (D < 1) rd.fail(root["inputs"], "inputs", "must be >= 1");
  CircuitParameters p = CircuitParameters::make(N, C, D);
  const Parser ps{rd, N, C};

  // The preset first: explicit plasticity values override it.
  if (const YAML::Node v = root["preset"]) {
    const auto preset = rd.choice<PlasticityPreset>(v, "preset",
                                                    {{"appendix_b", PlasticityPreset::appendix_b},
                                                     {"table_c1_forward", PlasticityPreset::table_c1_forward},
                                                     {"table_c1_inverse", PlasticityPreset::table_c1_inverse}});
    try {
      p.apply_preset(preset);
    } catch (const std::invalid_argument& e) {
      rd.fail(v, "preset", e.what());
    }
  }

  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (key == "joints" || key == "channels" || key == "inputs" || key == "preset") {
      continue;
    } else if (key == "granular") {
      p.granular =
          rd.choice<GranularKind>(v, key, {{"lwpr", GranularKind::lwpr}, {"external", GranularKind::external}});
    } else if (key == "lwpr") {
      learning::apply_lwpr_yaml(v, p.lwpr, where + " (lwpr)");
    } else if (key == "dcn") {
      p.dcn = rd.choice<DcnKind>(v, key, {{"nested_tanh", DcnKind::nested_tanh}, {"plain_sum", DcnKind::plain_sum}});
    } else if (key == "pc_on") {
      p.pc_on = rd.boolean(v, key);
    } else if (key == "mf_on") {
      p.mf_on = rd.boolean(v, key);
    } else if (key == "io_on") {
      p.io_on = rd.boolean(v, key);
    } else if (key == "learn_granular") {
      p.learn_granular = rd.boolean(v, key);
    } else if (key == "learn_synapses") {
      p.learn_synapses = rd.boolean(v, key);
    } else if (key == "clip") {
      const SignalRange r = ps.range(v, key);
      p.clip_weights = true;
      p.weight_min = r.lo;
      p.weight_max = r.hi;
    } else if (key == "output_gain") {
      const Eigen::VectorXd g = rd.vector(v, key, N);
      for (int n = 0; n < N; ++n) {
        if (!(g[n] > 0.0)) rd.fail(v, key, fmt::format("joint {}: must be > 0", n + 1));
        p.joint[static_cast<std::size_t>(n)].output_gain = g[n];
      }
    } else if (key == "range_signal") {
      if (ps.is_range(v)) {
        const SignalRange r = ps.range(v, key);
        for (auto& j : p.joint) j.range_signal = r;
      } else {
        if (!v.IsSequence() || static_cast<int>(v.size()) != N) {
          rd.fail(v, key, fmt::format("expected [lo, hi] or a list of {} ranges, one per joint", N));
        }
        for (int n = 0; n < N; ++n)
          p.joint[static_cast<std::size_t>(n)].range_signal = ps.range(v[static_cast<std::size_t>(n)], key);
      }
    } else if (key == "range_io") {
      if (ps.is_range(v)) {
        const SignalRange r = ps.range(v, key);
        for (auto& ch : p.channel) ch.range_io = r;
      } else {
        if (!v.IsSequence() || static_cast<int>(v.size()) != N) {
          rd.fail(v, key,
                  fmt::format("expected [lo, hi] or {} joints, each a list of {} ranges (got {} entries)", N, C,
                              v.IsSequence() ? v.size() : 1));
        }
        for (int n = 0; n < N; ++n) {
          const YAML::Node row = v[static_cast<std::size_t>(n)];
          if (!row.IsSequence() || static_cast<int>(row.size()) != C || !row[0].IsSequence()) {
            rd.fail(row, key, fmt::format("joint {}: expected a list of {} ranges [lo, hi]", n + 1, C));
          }
          for (int c = 0; c < C; ++c) p.at(n, c).range_io = ps.range(row[static_cast<std::size_t>(c)], key);
        }
      }
    } else if (key == "plasticity") {
      if (!v.IsMap()) rd.fail(v, key, "expected a map with pf_pc, pc_dcn, mf_dcn, io_dcn");
      for (const auto& rk : v) {
        const std::string rule = rk.first.as<std::string>();
        const std::string full = "plasticity." + rule;
        if (rule == "pf_pc") {
          ps.rule(rk.second, full, {"ltp", "ltd", "alpha"}, [&](const std::string& f, int n, int c, double x) {
            PfPcRule& r = p.at(n, c).pf_pc;
            (f == "ltp" ? r.ltp : f == "ltd" ? r.ltd : r.alpha) = x;
          });
        } else if (rule == "pc_dcn") {
          ps.rule(rk.second, full, {"ltp", "ltd", "alpha"}, [&](const std::string& f, int n, int c, double x) {
            PcDcnRule& r = p.at(n, c).pc_dcn;
            (f == "ltp" ? r.ltp : f == "ltd" ? r.ltd : r.alpha) = x;
          });
        } else if (rule == "mf_dcn") {
          ps.rule(rk.second, full, {"ltp", "ltd", "alpha"}, [&](const std::string& f, int n, int c, double x) {
            MfDcnRule& r = p.at(n, c).mf_dcn;
            (f == "ltp" ? r.ltp : f == "ltd" ? r.ltd : r.alpha) = x;
          });
        } else if (rule == "io_dcn") {
          ps.rule(rk.second, full, {"mtp", "mtd", "alpha"}, [&](const std::string& f, int n, int c, double x) {
            IoDcnRule& r = p.at(n, c).io_dcn;
            (f == "mtp" ? r.mtp : f == "mtd" ? r.mtd : r.alpha) = x;
          });
        } else {
          rd.fail(rk.first, full, "unknown key (expected pf_pc, pc_dcn, mf_dcn or io_dcn)");
        }
      }
    } else {
      rd.fail(kv.first, key, "unknown key");
    }
  }
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", where, e.what()));
  }
  return p;
}

CircuitParameters load_circuit_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(fmt::format("{}: cannot open", path));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(fmt::format("{}:{}: YAML syntax error: {}", path, e.mark.line + 1, e.msg));
  }
  return circuit_parameters_from_yaml(root, path);
}

}  // namespace mcnn::cerebellum
