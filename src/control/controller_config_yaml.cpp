#include "mcnn/control/controller_config_yaml.hpp"

#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/io/field_yaml.hpp"

#include <fmt/format.h>

#include <cmath>

#include <string>
#include <utility>
#include <vector>

namespace mcnn::control {

namespace {

/// A circuit section of the controller: circuit keys, with joints, channels and inputs implied.
/// `inputs` the circuit's mossy fibres (CircuitWiring::mossy_fibres).
cerebellum::CircuitParameters parse_circuit(const io::YamlReader& rd, const YAML::Node& node, int N, int inputs,
                                            const std::string& key) {
  if (!node.IsNull() && !node.IsMap()) rd.fail(node, key, "expected a map of circuit keys");
  // A shallow copy that links the file's key and value nodes, so messages keep their line numbers.
  YAML::Node copy(YAML::NodeType::Map);
  if (node.IsMap()) {
    for (const auto& kv : node) copy.force_insert(kv.first, kv.second);
  }
  for (const auto& [k, value] : {std::pair{"joints", N}, std::pair{"channels", 2}, std::pair{"inputs", inputs}}) {
    if (copy[k] && rd.integer(copy[k], key + "." + k) != value) {
      rd.fail(copy[k], key + "." + k, fmt::format("must be {} here (implied by the plant)", value));
    }
    copy[k] = value;
  }
  return cerebellum::circuit_parameters_from_yaml(copy, rd.where(), key + ".");
}

}  // namespace

ControllerParameters controller_parameters_from_yaml(const io::YamlReader& rd, const YAML::Node& node, int N, double dt,
                                                     const Eigen::VectorXd& effort_limit, int sensor_delay) {
  ControllerParameters c;
  c.pid.dt = dt;
  c.pid.kp = c.pid.ki = c.pid.kd = Eigen::VectorXd::Zero(N);
  bool have_pid = false;
  std::string mode;
  YAML::Node auto_node;
  bool have_auto = false;
  AutoScalingParameters automatic;
  std::vector<std::pair<std::string, YAML::Node>> circuit_nodes;
  rd.for_each_key(node, "controller",
                  {"architecture", "mode", "auto", "computed_torque", "ilc", "position_pid", "pid", "learn_start",
                   "correct_start", "learn_stop", "torque_limit", "inverse", "forward", "inverse_position"},
                  [&](const std::string& k, const YAML::Node& v) {
                    const std::string key = "controller." + k;
                    if (k == "mode") {
                      mode = rd.choice<std::string>(v, key, {{"thesis", "thesis"}, {"auto", "auto"}});
                    } else if (k == "auto") {
                      io::read_fields(rd, v, key + ".", automatic);
                      auto_node = v;
                      have_auto = true;
                    } else if (k == "ilc") {
                      c.ilc = io::read_value<IlcParameters>(rd, v, key);
                    } else if (k == "position_pid") {
                      c.position_pid = io::read_value<PositionPidParameters>(rd, v, key);
                      c.position_pid->effort_limit = effort_limit;
                    } else if (k == "computed_torque") {
                      c.computed_torque = io::read_value<ComputedTorqueParameters>(rd, v, key);
                    } else if (k == "architecture") {
                      c.architecture = rd.choice<Architecture>(v, key,
                                                               {{"I", Architecture::feedback_only},
                                                                {"II", Architecture::inverse},
                                                                {"III", Architecture::forward},
                                                                {"IV", Architecture::tandem}});
                    } else if (k == "pid") {
                      have_pid = true;
                      rd.for_each_key(
                          v, key, {"kp", "ki", "kd", "window", "limit"},
                          [&](const std::string& pk, const YAML::Node& pv) {
                            const std::string pkey = key + "." + pk;
                            if (pk == "window") {
                              // The window holds N × W doubles: bounded before anything is allocated.
                              const double w = rd.number(pv, pkey);
                              if (!(w >= 2.0 && w <= kMaxPidWindow) || w != std::floor(w))
                                rd.fail(pv, pkey,
                                        fmt::format("must be an integer in [2, {}] ({:.3g} samples for {} joints "
                                                    "would need {:.3g} MB)",
                                                    kMaxPidWindow, w, N, w * N * 8.0 / 1e6));
                              c.pid.window = static_cast<int>(w);
                            } else {
                              (pk == "kp"   ? c.pid.kp
                               : pk == "ki" ? c.pid.ki
                               : pk == "kd" ? c.pid.kd
                                            : c.pid.limit) = rd.vector(pv, pkey, N);
                            }
                          });
                    } else if (k == "learn_start") {
                      c.learn_start = rd.number(v, key);
                    } else if (k == "correct_start") {
                      c.correct_start = rd.number(v, key);
                    } else if (k == "learn_stop") {
                      c.learn_stop = rd.number(v, key);
                    } else if (k == "torque_limit") {
                      c.torque_limit = rd.vector(v, key, N);
                    } else if (k == "inverse_position") {
                      c.inverse_position = rd.boolean(v, key);
                    } else {
                      circuit_nodes.emplace_back(key, v);  // parsed below, once inverse_position is known
                    }
                  });
  // The file's node of a circuit key, or an empty node (the defaults) where the file has none.
  const auto circuit_node = [&](const std::string& key) {
    for (const auto& [k, v] : circuit_nodes)
      if (k == key) return v;
    return YAML::Node();
  };
  // inverse_position sets the inverse circuit's number of mossy fibres (docs/model.md §5).
  c.inverse_circuit =
      parse_circuit(rd, circuit_node("controller.inverse"), N, (c.inverse_position ? 3 : 2) * N, "controller.inverse");
  c.forward_circuit = parse_circuit(rd, circuit_node("controller.forward"), N, 2 * N, "controller.forward");
  // docs/model.md §9.2: without circuit keys (or with mode: auto) the settings are derived.
  if (mode.empty()) mode = circuit_nodes.empty() ? "auto" : "thesis";
  if (mode == "auto") {
    for (const auto& [key, v] : circuit_nodes) {
      for (const std::string_view name : AutoScalingParameters::derived_circuit_keys()) {
        const std::string derived(name);
        if (v.IsMap() && v[derived])
          rd.fail(v[derived], key + "." + derived,
                  "is derived in automatic mode (docs/model.md §9.2); remove it, or set controller.mode: thesis");
      }
    }
    if (const std::string conflict = automatic.purkinje_range_conflict(); !conflict.empty())
      rd.fail(auto_node, "controller.auto.purkinje_range_min", conflict);
    if (const std::string problem = automatic.ring_second_lag_problem(); !problem.empty())
      rd.fail(auto_node["ring_second_lag"], "controller.auto.ring_second_lag", problem);
    automatic.effort_limit = effort_limit;
    if (!(auto_node && auto_node.IsMap() && auto_node["sensor_delay"])) automatic.sensor_delay = sensor_delay;
    c.automatic = automatic;
    // The circuits' automatic form; the sign-agreement IO–DCN drive and its penalties (docs/model.md §9.3)
    // on every microcircuit whose file sets none of AutoScalingParameters::io_dcn_keys() itself.
    const auto map_child = [](const YAML::Node& n, const char* key) {
      return n.IsMap() && n[key] && n[key].IsMap() ? n[key] : YAML::Node();
    };
    for (const char* role : {"inverse", "forward"}) {
      const YAML::Node io_dcn =
          map_child(map_child(circuit_node(std::string("controller.") + role), "plasticity"), "io_dcn");
      bool given = false;
      if (io_dcn.IsMap())
        for (const std::string_view key : AutoScalingParameters::io_dcn_keys())
          given = given || static_cast<bool>(io_dcn[std::string(key)]);
      automatic.configure_circuit(role[0] == 'i' ? c.inverse_circuit : c.forward_circuit, dt, given);
    }
  } else if (have_auto) {
    rd.fail(auto_node, "controller.auto", "applies to mode: auto only");
  }
  if (!have_pid) rd.fail(node, "controller.pid", "missing: the PID gains kp, ki, kd are required");
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    rd.fail(node, "controller", e.what());
  }
  return c;
}

}  // namespace mcnn::control
