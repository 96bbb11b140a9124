#pragma once
/// @file
/// An experiment file (YAML): plant, reference, controller, sensing, disturbances, duration,
/// repetitions and seed. Example (every key is listed in examples/arm2_IV.yaml):
///
///     name: arm2_IV
///     duration: 100        # s
///     dt: 0.02             # control period [s]
///     period: 4            # MAE period [s] (default: the reference's period)
///     repetitions: 10
///     seed: 1
///     plant: {type: two_link_arm, initial_spread: {q: 0.02}, changes: [{time: 60, parameter: payload, value: 1}]}
///     # or: plant: {type: mujoco, model: arm.xml, joints: [wrist_yaw], effort_limit: [0.65],
///     #             timestep: 0.001, integrator: rk4, torque_start: 3,
///     #             held: [{joint: elbow, position: 1.14, kp: 100, kd: 10, start: 2}],
///     #             logged_bodies: [ball], initial_spread: 0.02,
///     #             dropped_body: {body: ball, site: tray, first_drop: 5}}
///     #   (model path relative to the experiment file; every key: README, examples/icub/task.yaml)
///     extends: [base.yaml, preset.yaml]   # optional: merged in order, then this file's keys over them
///                                         # (maps key by key; a map of another `type` replaces the base's)
///     reference: {type: sinusoid, amplitude: [0.4, 0.5], frequency: 0.25, offset: [-1.0, 0.5]}
///     controller:
///       architecture: IV
///       pid: {kp: [2.9, 2.3], ki: [1.94, 1.9], kd: [0.005, 0.0001], window: 10}
///       learn_start: 20
///       correct_start: 28
///       inverse: {range_io: ..., output_gain: 5, ...}   # circuit keys; joints/channels/inputs are implied
///       forward: {...}
///     sensors: {noise: uniform, position: 0.0, velocity: 0.0, delay: 0}
///     actuators: {time_constant: 0.0}      # a first-order lag on the applied torque [s]
///     disturbance: {steps: [{time: 30, torque: [0.5, 0]}], sinusoids: [...], random: {amplitude: [...], hold: 0.5}}
///
/// Errors name the file, the line, the key and what was expected.

#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/plants/actuator_model.hpp"
#include "mcnn/plants/rigid_body_plant.hpp"
#include "mcnn/plants/sensor_model.hpp"
#include "mcnn/plants/torque_disturbance.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace mcnn::experiments {

/// Limits on the sizes an experiment may ask for, checked when it is read (errors name the key): the
/// runner's tick and period counts and its per-repetition arrays stay far inside their integer types.
inline constexpr double kMaxDuration = 1e9;     ///< [s]
inline constexpr double kMaxTicks = 1e12;       ///< duration / dt
inline constexpr double kMaxPeriods = 1e6;      ///< duration / period: MAE values per joint and repetition
inline constexpr int kMaxRepetitions = 100000;  ///< repetitions (each writes its own files)

struct ExperimentConfig {
  std::string name = "experiment";
  std::string source;         ///< the file it was read from
  std::string resolved_yaml;  ///< the document as read, `extends` merged, emitted without comments (summary.json)
  double duration = 100.0;    ///< [s]
  double dt = 0.02;           ///< control period [s]
  double period = 4.0;        ///< MAE period [s]
  int repetitions = 1;
  std::uint64_t seed = 1;  ///< repetition i uses seed + i
  int joints = 0;
  std::function<std::unique_ptr<plants::Plant>()> make_plant;  ///< a fresh, configured plant
  Eigen::VectorXd effort_limit;  ///< the plant's torque limits per joint, where it has them (else empty)
  std::shared_ptr<const control::Planner> reference;
  control::ControllerParameters controller;
  plants::SensorParameters sensors;
  plants::ActuatorParameters actuators;  ///< the lag between the command and the plant (docs/model.md §9.7)
  std::function<plants::TorqueDisturbance()> make_disturbance;
  double divergence_limit = 100.0;  ///< |q| above this [rad] stops a repetition as diverged
};

/// The number of MAE periods of `x`: ⌈duration / period⌉ (at least 1; the last may be shorter).
int mae_periods(const ExperimentConfig& x);

/// Reads and validates an experiment file. Throws std::invalid_argument / std::runtime_error naming
/// the file, line and key.
ExperimentConfig load_experiment(const std::string& path);

/// The experiment file `path` as the one document `load_experiment` reads: its `extends:` chain
/// merged, with its file names (plant.model, reference.file) made absolute, so that the document can
/// be edited and read back with `experiment_from_yaml` from any directory (parameter studies do).
/// Not validated. Throws like `load_experiment`.
YAML::Node resolve_experiment_file(const std::string& path);

/// Reads and validates an experiment document already in memory (e.g. built from a Python dict):
/// `where` names it in messages and becomes `source`, relative file names start from `dir`, and
/// `resolved_yaml` is the document emitted as YAML. `extends` is not resolved here (it is a key of
/// files; an unknown key in a document). Throws like `load_experiment`.
ExperimentConfig experiment_from_yaml(const YAML::Node& root, const std::string& where, const std::string& dir);

}  // namespace mcnn::experiments
