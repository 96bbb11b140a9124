#include "mcnn/experiments/experiment_config.hpp"

#include "experiments/experiment_document.hpp"

#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/control/planner_registry.hpp"
#include "mcnn/plants/plant_registry.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <set>
#include <stdexcept>

namespace mcnn::experiments {

namespace {

using io::YamlReader;

/// Calls `f(key, value)` for every entry of the map `node`, failing on keys not in `allowed`.
void for_each_key(const YamlReader& rd, const YAML::Node& node, const std::string& where,
                  const std::set<std::string>& allowed,
                  const std::function<void(const std::string&, const YAML::Node&)>& f) {
  rd.for_each_key(node, where, allowed, f);
}

Eigen::VectorXd vec(const YamlReader& rd, const YAML::Node& v, const std::string& key, int n) {
  return rd.vector(v, key, n);
}

cerebellum::CircuitParameters parse_circuit(const YamlReader& rd, const YAML::Node& node, int N,
                                            const std::string& key) {
  if (!node.IsNull() && !node.IsMap()) rd.fail(node, key, "expected a map of circuit keys");
  // A shallow copy that links the file's key and value nodes, so messages keep their line numbers.
  YAML::Node copy(YAML::NodeType::Map);
  if (node.IsMap()) {
    for (const auto& kv : node) copy.force_insert(kv.first, kv.second);
  }
  for (const auto& [k, value] : {std::pair{"joints", N}, std::pair{"channels", 2}, std::pair{"inputs", 2 * N}}) {
    if (copy[k] && rd.integer(copy[k], key + "." + k) != value) {
      rd.fail(copy[k], key + "." + k, fmt::format("must be {} here (implied by the plant)", value));
    }
    copy[k] = value;
  }
  return cerebellum::circuit_parameters_from_yaml(copy, rd.where(), key + ".");
}

control::ControllerParameters parse_controller(const YamlReader& rd, const YAML::Node& node, int N, double dt) {
  control::ControllerParameters c;
  c.pid.dt = dt;
  c.pid.kp = c.pid.ki = c.pid.kd = Eigen::VectorXd::Zero(N);
  c.inverse_circuit = parse_circuit(rd, YAML::Node(), N, "controller.inverse");
  c.forward_circuit = c.inverse_circuit;
  bool have_pid = false;
  for_each_key(
      rd, node, "controller",
      {"architecture", "pid", "learn_start", "correct_start", "learn_stop", "torque_limit", "inverse", "forward"},
      [&](const std::string& k, const YAML::Node& v) {
        const std::string key = "controller." + k;
        if (k == "architecture") {
          c.architecture = rd.choice<control::Architecture>(v, key,
                                                            {{"I", control::Architecture::feedback_only},
                                                             {"II", control::Architecture::inverse},
                                                             {"III", control::Architecture::forward},
                                                             {"IV", control::Architecture::tandem}});
        } else if (k == "pid") {
          have_pid = true;
          for_each_key(rd, v, key, {"kp", "ki", "kd", "window", "limit"},
                       [&](const std::string& pk, const YAML::Node& pv) {
                         const std::string pkey = key + "." + pk;
                         if (pk == "window")
                           c.pid.window = rd.integer(pv, pkey);
                         else
                           (pk == "kp"   ? c.pid.kp
                            : pk == "ki" ? c.pid.ki
                            : pk == "kd" ? c.pid.kd
                                         : c.pid.limit) = vec(rd, pv, pkey, N);
                       });
        } else if (k == "learn_start") {
          c.learn_start = rd.number(v, key);
        } else if (k == "correct_start") {
          c.correct_start = rd.number(v, key);
        } else if (k == "learn_stop") {
          c.learn_stop = rd.number(v, key);
        } else if (k == "torque_limit") {
          c.torque_limit = vec(rd, v, key, N);
        } else {
          (k == "inverse" ? c.inverse_circuit : c.forward_circuit) = parse_circuit(rd, v, N, key);
        }
      });
  if (!have_pid) rd.fail(node, "controller.pid", "missing: the PID gains kp, ki, kd are required");
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    rd.fail(node, "controller", e.what());
  }
  return c;
}

plants::SensorParameters parse_sensors(const YamlReader& rd, const YAML::Node& node) {
  plants::SensorParameters s;
  for_each_key(rd, node, "sensors", {"noise", "position", "velocity", "delay"},
               [&](const std::string& k, const YAML::Node& v) {
                 const std::string key = "sensors." + k;
                 if (k == "noise") {
                   s.noise = rd.choice<plants::NoiseKind>(v, key,
                                                          {{"none", plants::NoiseKind::none},
                                                           {"uniform", plants::NoiseKind::uniform},
                                                           {"gaussian", plants::NoiseKind::gaussian}});
                 } else if (k == "delay") {
                   s.delay = rd.integer(v, key);
                   if (s.delay < 0) rd.fail(v, key, "must be >= 0");
                 } else {
                   const double a = rd.number(v, key);
                   if (a < 0.0) rd.fail(v, key, "must be >= 0");
                   (k == "position" ? s.position_noise : s.velocity_noise) = a;
                 }
               });
  return s;
}

std::function<plants::TorqueDisturbance()> parse_disturbance(const YamlReader& rd, const YAML::Node& node, int N) {
  plants::TorqueDisturbance d(N);
  try {
    for_each_key(
        rd, node, "disturbance", {"steps", "sinusoids", "random"}, [&](const std::string& k, const YAML::Node& v) {
          const std::string key = "disturbance." + k;
          if (k == "random") {
            Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(N);
            double hold = 0.5;
            for_each_key(rd, v, key, {"amplitude", "hold"}, [&](const std::string& rk, const YAML::Node& rv) {
              if (rk == "amplitude") amplitude = vec(rd, rv, key + ".amplitude", N);
              if (rk == "hold") hold = rd.number(rv, key + ".hold");
            });
            d.set_random(amplitude, hold);
            return;
          }
          if (!v.IsSequence()) rd.fail(v, key, "expected a list");
          for (const auto& item : v) {
            if (k == "steps") {
              double t = 0.0;
              Eigen::VectorXd torque = Eigen::VectorXd::Zero(N);
              for_each_key(rd, item, key, {"time", "torque"}, [&](const std::string& sk, const YAML::Node& sv) {
                if (sk == "time") t = rd.number(sv, key + ".time");
                if (sk == "torque") torque = vec(rd, sv, key + ".torque", N);
              });
              d.add_step(t, torque);
            } else {
              Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(N), phase = amplitude;
              double f = 1.0;
              for_each_key(rd, item, key, {"amplitude", "frequency", "phase"},
                           [&](const std::string& sk, const YAML::Node& sv) {
                             if (sk == "amplitude") amplitude = vec(rd, sv, key + ".amplitude", N);
                             if (sk == "phase") phase = vec(rd, sv, key + ".phase", N);
                             if (sk == "frequency") f = rd.number(sv, key + ".frequency");
                           });
              d.add_sinusoid(amplitude, f, phase);
            }
          }
        });
  } catch (const io::ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    rd.fail(node, "disturbance", e.what());
  }
  return [d] { return d; };
}

}  // namespace

ExperimentConfig load_experiment(const std::string& path) {
  const ExperimentDocument doc = read_experiment_document(path);
  const YAML::Node& root = doc.root;
  const std::string& where = doc.where;
  const std::string& resolved = doc.text;
  const YamlReader rd(where);
  ExperimentConfig x;
  x.source = path;
  x.resolved_yaml = resolved;
  for (const char* required : {"plant", "reference", "controller"}) {
    if (!root[required]) rd.fail(root, required, "missing required key");
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const plants::PlantFactory plant = plants::plant_from_yaml(rd, root["plant"], dir);
  x.make_plant = plant.make;
  x.joints = plant.joints;
  x.effort_limit = plant.effort_limit;
  bool period_given = false;
  for_each_key(rd, root, "",
               {"name", "duration", "dt", "period", "repetitions", "seed", "plant", "reference", "controller",
                "sensors", "disturbance", "divergence_limit"},
               [&](const std::string& k, const YAML::Node& v) {
                 if (k == "name") x.name = rd.scalar<std::string>(v, k, "a name");
                 if (k == "duration") x.duration = rd.number(v, k);
                 if (k == "dt") x.dt = rd.number(v, k);
                 if (k == "period") x.period = rd.number(v, k), period_given = true;
                 if (k == "repetitions") x.repetitions = rd.integer(v, k);
                 if (k == "seed")
                   x.seed = static_cast<std::uint64_t>(rd.scalar<long long>(v, k, "a non-negative integer"));
                 if (k == "divergence_limit") x.divergence_limit = rd.number(v, k);
               });
  if (!(x.duration > 0.0)) rd.fail(root["duration"], "duration", "must be > 0");
  if (!(x.dt > 0.0) || x.dt > x.duration) rd.fail(root["dt"], "dt", "must be > 0 and at most the duration");
  if (x.repetitions < 1) rd.fail(root["repetitions"], "repetitions", "must be >= 1");
  x.reference = control::planner_from_yaml(rd, root["reference"], x.joints, dir);
  if (!period_given) x.period = x.reference->period() > 0.0 ? x.reference->period() : x.duration;
  if (!(x.period > 0.0)) rd.fail(root["period"], "period", "must be > 0");
  x.controller = parse_controller(rd, root["controller"], x.joints, x.dt);
  x.sensors = root["sensors"] ? parse_sensors(rd, root["sensors"]) : plants::SensorParameters{};
  x.make_disturbance =
      root["disturbance"]
          ? parse_disturbance(rd, root["disturbance"], x.joints)
          : std::function<plants::TorqueDisturbance()>([n = x.joints] { return plants::TorqueDisturbance(n); });
  return x;
}

}  // namespace mcnn::experiments
