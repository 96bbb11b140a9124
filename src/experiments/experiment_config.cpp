#include "mcnn/experiments/experiment_config.hpp"

#include "experiments/experiment_document.hpp"

#include "mcnn/experiments/memory_estimate.hpp"

#include "mcnn/io/seed.hpp"
#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/control/controller_config_yaml.hpp"
#include "mcnn/control/inverse_model.hpp"
#include "mcnn/control/planner_registry.hpp"
#include "mcnn/plants/plant_registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace mcnn::experiments {

ExperimentConfig load_experiment(const std::string& path) {
  const ExperimentDocument doc = read_experiment_document(path);
  ExperimentConfig x = experiment_from_yaml(doc.root, doc.where, std::filesystem::path(path).parent_path().string());
  x.source = path;
  // What summary.json records: the document as read (extends merged), re-emitted without comments.
  YAML::Emitter emitter;
  emitter << doc.root;
  x.resolved_yaml = (doc.where == path ? "" : "# " + doc.where + " resolved\n") + std::string(emitter.c_str()) + "\n";
  return x;
}

int mae_periods(const ExperimentConfig& x) {
  return std::max(1, static_cast<int>(std::ceil(x.duration / x.period - 1e-9)));
}

YAML::Node resolve_experiment_file(const std::string& path) {
  const ExperimentDocument doc = read_experiment_document(path);
  make_file_names_absolute(doc.root, path);
  return doc.root;
}

ExperimentConfig experiment_from_yaml(const YAML::Node& root, const std::string& where, const std::string& dir) {
  const io::YamlReader rd(where);
  if (!root.IsMap()) rd.fail(root, "", "an experiment must be a map of keys");
  ExperimentConfig x;
  x.source = where;
  YAML::Emitter emitter;
  emitter << root;
  x.resolved_yaml = std::string(emitter.c_str()) + "\n";
  for (const char* required : {"plant", "reference", "controller"}) {
    if (!root[required]) rd.fail(root, required, "missing required key");
  }
  const plants::PlantFactory plant = plants::plant_from_yaml(rd, root["plant"], dir);
  x.make_plant = plant.make;
  x.joints = plant.joints;
  x.effort_limit = plant.effort_limit;
  bool period_given = false;
  rd.for_each_key(root, "",
                  {"name", "duration", "dt", "period", "repetitions", "seed", "plant", "reference", "controller",
                   "sensors", "actuators", "disturbance", "divergence_limit"},
                  [&](const std::string& k, const YAML::Node& v) {
                    if (k == "name") x.name = rd.scalar<std::string>(v, k, "a name");
                    if (k == "duration") x.duration = rd.number(v, k);
                    if (k == "dt") x.dt = rd.number(v, k);
                    if (k == "period") x.period = rd.number(v, k), period_given = true;
                    if (k == "repetitions") x.repetitions = rd.integer(v, k);
                    if (k == "seed") {
                      const auto seed = io::parse_seed(rd.scalar<std::string>(v, k, "a seed"));
                      if (!seed) rd.fail(v, k, fmt::format("expected a seed: an integer in [0, {}]", io::kMaxSeed));
                      x.seed = *seed;
                    }
                    if (k == "divergence_limit") x.divergence_limit = rd.number(v, k);
                  });
  if (!(x.duration > 0.0) || !(x.duration <= kMaxDuration))
    rd.fail(root["duration"], "duration", fmt::format("must be > 0 and at most {:g} s", kMaxDuration));
  if (!(x.dt > 0.0) || x.dt > x.duration) rd.fail(root["dt"], "dt", "must be > 0 and at most the duration");
  if (!(x.duration / x.dt <= kMaxTicks))
    rd.fail(root["dt"], "dt",
            fmt::format("gives {:.3g} ticks over the duration (at most {:g})", x.duration / x.dt, kMaxTicks));
  if (plant.physics_step > 0.0) {
    // MuJoCo advances by whole physics steps: another period would run the plant's clock apart from the controller's.
    const double steps = x.dt / plant.physics_step;
    if (!(std::abs(steps - std::round(steps)) <= 1e-6 * std::max(1.0, steps)) || std::round(steps) < 1.0)
      rd.fail(root["dt"], "dt",
              fmt::format("must be a whole multiple of the plant's physics step {:g} s (the model's timestep, or "
                          "plant.timestep); {:g} s is {:.4g} steps",
                          plant.physics_step, x.dt, steps));
  }
  if (x.repetitions < 1 || x.repetitions > kMaxRepetitions)
    rd.fail(root["repetitions"], "repetitions", fmt::format("must be in [1, {}]", kMaxRepetitions));
  x.reference = control::planner_from_yaml(rd, root["reference"], x.joints, dir);
  if (!period_given) x.period = x.reference->period() > 0.0 ? x.reference->period() : x.duration;
  if (!(x.period > 0.0) || !std::isfinite(x.period)) rd.fail(root["period"], "period", "must be finite and > 0");
  if (!(x.duration / x.period <= kMaxPeriods))
    rd.fail(
        root["period"], "period",
        fmt::format("gives {:.3g} MAE periods over the duration (at most {:g})", x.duration / x.period, kMaxPeriods));
  x.sensors = root["sensors"] ? plants::SensorParameters::from_yaml(rd, root["sensors"]) : plants::SensorParameters{};
  x.actuators =
      root["actuators"] ? plants::ActuatorParameters::from_yaml(rd, root["actuators"]) : plants::ActuatorParameters{};
  x.controller =
      control::controller_parameters_from_yaml(rd, root["controller"], x.joints, x.dt, x.effort_limit, x.sensors.delay);
  if (x.controller.computed_torque || x.controller.position_pid) {
    // The baselines read the plant's exact model: computed torque every tick, the position PID's
    // tuning rule the range of the joints' inertia along the reference (docs/model.md §9.4).
    const std::unique_ptr<plants::Plant> probe = x.make_plant();
    plants::Plant* model = probe.get();
    const control::InverseModel inverse = [model](const auto& q, const auto& qdot, const auto& qddot, auto tau) {
      return model->inverse_dynamics(q, qdot, qddot, tau);
    };
    const char* key = x.controller.computed_torque ? "computed_torque" : "position_pid";
    try {
      const double span = x.reference->period() > 0.0 ? x.reference->period() : x.duration;
      const control::JointInertiaRange inertia = control::reference_joint_inertia(inverse, *x.reference, span);
      if (x.controller.position_pid) {
        x.controller.position_pid->inertia = inertia.largest;
        x.controller.position_pid->inertia_ratio = inertia.largest.cwiseQuotient(inertia.smallest);
        x.controller.position_pid->delay = x.sensors.delay;
        x.controller.validate();
      }
      if (x.controller.computed_torque) x.controller.computed_torque->delay = x.sensors.delay;
    } catch (const std::invalid_argument& e) {
      rd.fail(root["controller"][key], fmt::format("controller.{}", key), e.what());
    }
  }
  const plants::TorqueDisturbance disturbance =
      root["disturbance"] ? plants::TorqueDisturbance::from_yaml(rd, root["disturbance"], x.joints)
                          : plants::TorqueDisturbance(x.joints);
  x.make_disturbance = [disturbance] { return disturbance; };
  // Memory: estimated before anything is allocated (memory_estimate.hpp), reported at the key to blame.
  std::string key;
  const std::string problem = memory_problem(x, x.repetitions, key);
  if (!problem.empty()) {
    YAML::Node node = root;
    std::string prefix;
    for (std::size_t start = 0; start <= key.size();) {  // the deepest node of the dotted key that is in the file
      const std::size_t dot = std::min(key.find('.', start), key.size());
      const YAML::Node next =
          node.IsMap() ? static_cast<const YAML::Node&>(node)[key.substr(start, dot - start)] : YAML::Node();
      if (!next) break;
      node = next;
      start = dot + 1;
    }
    rd.fail(node, key, problem);
  }
  return x;
}

}  // namespace mcnn::experiments
