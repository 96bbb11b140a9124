// mcnn.experiments: run_experiment (the runner of `mcnn run`, GIL released, Ctrl-C honoured) and a
// Gymnasium-style Environment over an experiment's plant, reference, sensors and disturbance.
#include "bindings.hpp"

#include "mcnn/experiments/runner.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

namespace mcnn::python {

namespace {

experiments::ExperimentConfig experiment_from(py::handle source) {
  const ConfigSource s = config_source(source, "an experiment");
  return s.path.empty() ? experiments::experiment_from_yaml(s.root, s.where, s.dir)
                        : experiments::load_experiment(s.path);
}

/// Runs `x` on a worker thread while this (the Python) thread waits without the GIL, taking it back
/// every 50 ms to let Python handle signals: Ctrl-C stops the run (repetitions not finished are
/// dropped, as in `mcnn run`) and is raised as KeyboardInterrupt once the summary is written.
experiments::ExperimentResult run_interruptibly(const experiments::ExperimentConfig& x, const std::string& out,
                                                experiments::RunOptions options,
                                                std::optional<py::error_already_set>* callback_error) {
  std::atomic<bool> stop{false};
  options.stop = &stop;
  experiments::ExperimentResult result;
  std::exception_ptr error;
  std::optional<py::error_already_set> interrupt;
  std::mutex mutex;
  std::condition_variable cv;
  bool finished = false;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        result = experiments::run_experiment(x, out, options);
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(mutex);
      finished = true;
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; })) {
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (!interrupt && PyErr_CheckSignals() != 0) {
          interrupt.emplace();
          stop = true;
        }
        if (callback_error && *callback_error) stop = true;
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (error) std::rethrow_exception(error);
  if (interrupt) throw std::move(*interrupt);
  if (callback_error && *callback_error) {
    py::error_already_set e = std::move(**callback_error);
    callback_error->reset();
    throw e;
  }
  return result;
}

py::dict run(py::handle source, std::optional<int> reps, std::optional<std::uint64_t> seed, std::optional<int> jobs,
             py::object out, bool csv, py::object progress, py::object stop_above) {
  const experiments::ExperimentConfig x = experiment_from(source);
  experiments::RunOptions o;
  if (!stop_above.is_none()) {
    const auto limits = as_doubles(stop_above, "stop_above");
    if (limits.ndim() != 1) throw py::value_error("stop_above must be a 1-D array (one limit per MAE period)");
    o.stop_above.assign(limits.data(), limits.data() + limits.shape(0));
    for (double v : o.stop_above)
      if (std::isnan(v)) throw py::value_error("stop_above contains NaN (use inf for no limit)");
  }
  // progress(done, total) after each repetition, from the worker thread that finished it, with the
  // GIL; an exception it raises stops the run and is raised again after it.
  std::shared_ptr<std::optional<py::error_already_set>> progress_error =
      std::make_shared<std::optional<py::error_already_set>>();
  if (!progress.is_none()) {
    if (!PyCallable_Check(progress.ptr())) throw py::type_error("progress must be callable as progress(done, total)");
    o.progress = [progress, progress_error](int done, int total) {
      py::gil_scoped_acquire gil;
      if (*progress_error) return;
      try {
        progress(done, total);
      } catch (py::error_already_set& e) {
        progress_error->emplace(std::move(e));
      }
    };
  }
  if (reps) {
    if (*reps < 1) throw py::value_error(fmt::format("reps must be >= 1 (got {})", *reps));
    o.repetitions = *reps;
  }
  if (jobs) {
    if (*jobs < 0) throw py::value_error(fmt::format("jobs must be >= 0 (got {})", *jobs));
    o.jobs = *jobs;
  }
  o.seed = seed;
  py::object tmp = py::none();
  std::string dir;
  if (out.is_none()) {
    tmp = py::module_::import("tempfile").attr("mkdtemp")(py::arg("prefix") = "mcnn-run-");
    dir = tmp.cast<std::string>();
    o.write_csv = false;
  } else {
    dir = py::str(py::module_::import("os").attr("fspath")(out)).cast<std::string>();
    o.write_csv = csv;
  }
  experiments::ExperimentResult r;
  try {
    r = run_interruptibly(x, dir, o, progress_error.get());
  } catch (...) {
    if (!tmp.is_none()) py::module_::import("shutil").attr("rmtree")(tmp, py::arg("ignore_errors") = true);
    throw;
  }
  py::dict summary = py::module_::import("json").attr("loads")(experiments::summary_json(x, r));
  if (!tmp.is_none()) py::module_::import("shutil").attr("rmtree")(tmp, py::arg("ignore_errors") = true);
  // Per-repetition arrays: MAE [repetition, joint, period] (NaN where a repetition has no value).
  const auto R = static_cast<py::ssize_t>(r.repetitions.size());
  const auto N = static_cast<py::ssize_t>(x.joints);
  const auto P = static_cast<py::ssize_t>(r.periods.size());
  // [repetition, joint, period] of a per-period result (NaN where a repetition has no value)
  const auto per_repetition = [&](std::vector<std::vector<double>> experiments::RepetitionResult::*member) {
    py::array_t<double> a({R, N, P});
    auto m = a.mutable_unchecked<3>();
    for (py::ssize_t i = 0; i < R; ++i) {
      const auto& v = r.repetitions[static_cast<std::size_t>(i)].*member;
      for (py::ssize_t n = 0; n < N; ++n)
        for (py::ssize_t p = 0; p < P; ++p)
          m(i, n, p) = static_cast<std::size_t>(n) < v.size() && static_cast<std::size_t>(p) < v[n].size()
                           ? v[static_cast<std::size_t>(n)][static_cast<std::size_t>(p)]
                           : std::numeric_limits<double>::quiet_NaN();
    }
    return a;
  };
  py::array_t<bool> completed(R);
  py::array_t<double> wall(R);
  for (py::ssize_t i = 0; i < R; ++i) {
    completed.mutable_at(i) = r.repetitions[static_cast<std::size_t>(i)].completed;
    wall.mutable_at(i) = r.repetitions[static_cast<std::size_t>(i)].wall_s;
  }
  summary["mae_per_repetition"] = per_repetition(&experiments::RepetitionResult::mae);
  summary["dtau_c_per_repetition"] = per_repetition(&experiments::RepetitionResult::dtau_c);
  summary["torque_change_per_repetition"] = per_repetition(&experiments::RepetitionResult::torque_change);
  summary["completed"] = completed;
  summary["wall_s_per_repetition"] = wall;
  if (!out.is_none()) summary["out"] = dir;
  return summary;
}

/// A Gymnasium-style environment: the experiment's plant, reference, sensors, actuator lag and disturbance;
/// the action is the joint torque command (added to the experiment's own controller's τ_tot when
/// `controller`), which reaches the plant through the actuator lag.
class Environment {
 public:
  Environment(py::handle source, bool with_controller) : x_(experiment_from(source)) {
    const int N = x_.joints;
    plant_ = x_.make_plant();
    sensors_.emplace(N, x_.sensors);
    actuators_.emplace(N, x_.actuators, x_.dt);
    disturbance_.emplace(x_.make_disturbance());
    if (with_controller) controller_.emplace(x_.controller, x_.reference);
    ticks_ = static_cast<long>(std::floor(x_.duration / x_.dt + 0.5));
    q_r_.setZero(N), qdot_r_.setZero(N), tau_.setZero(N), command_.setZero(N);
    reset_state(x_.seed);
  }

  py::tuple reset(std::optional<std::uint64_t> seed) {
    reset_state(seed.value_or(x_.seed));
    return py::make_tuple(observation(), info());
  }

  py::tuple step(py::handle action) {
    if (done_) {
      PyErr_SetString(PyExc_RuntimeError, "Environment.step after the episode ended: call reset() first");
      throw py::error_already_set();
    }
    const int N = x_.joints;
    const auto a = vector_arg(action, N, "action");
    const Eigen::Map<const Eigen::VectorXd> am = map_vector(a);
    if (!am.allFinite()) throw py::value_error("action contains NaN or inf");
    const double t = time();
    if (controller_) {
      const control::ControllerStatus s = controller_->update(t, x_.dt, sensors_->q(), sensors_->qdot(), tau_);
      if (!control::succeeded(s))
        throw py::value_error(fmt::format("the experiment's controller rejected its update: {}", control::describe(s)));
      tau_ += am;
    } else {
      tau_ = am;
    }
    command_ = actuators_->apply(tau_) + disturbance_->at(t);
    plant_->step(command_, x_.dt);
    ++k_;
    sensors_->sense(plant_->q(), plant_->qdot());
    x_.reference->sample(time(), q_r_, qdot_r_);
    const Eigen::VectorXd& q = plant_->q();
    const bool diverged =
        !q.allFinite() || !plant_->qdot().allFinite() || q.cwiseAbs().maxCoeff() > x_.divergence_limit;
    const bool truncated = !diverged && k_ >= ticks_;
    done_ = diverged || truncated;
    const double reward = diverged ? -std::numeric_limits<double>::max() / 1e10 : -(q_r_ - q).cwiseAbs().sum();
    return py::make_tuple(observation(), reward, diverged, truncated, info());
  }

  int joints() const { return x_.joints; }
  double dt() const { return x_.dt; }
  double time() const { return static_cast<double>(k_) * x_.dt; }
  long max_steps() const { return ticks_; }
  const Eigen::VectorXd& effort_limit() const { return x_.effort_limit; }
  const plants::Plant& plant() const { return *plant_; }

 private:
  void reset_state(std::uint64_t seed) {
    plant_->reset(seed);
    sensors_->reset(seed ^ 0x5e5e5e5eULL);
    actuators_->reset();
    disturbance_->reset(seed ^ 0xd15ULL);
    if (controller_) controller_->reset();
    k_ = 0;
    done_ = false;
    sensors_->sense(plant_->q(), plant_->qdot());
    x_.reference->sample(0.0, q_r_, qdot_r_);
  }
  /// [q̃, q̃̇, q_r, q̇_r]: the sensed state (delay and noise of the experiment) and the reference now.
  py::array_t<double> observation() const {
    const int N = x_.joints;
    py::array_t<double> obs(4 * N);
    double* o = obs.mutable_data();
    for (int n = 0; n < N; ++n) {
      o[n] = sensors_->q()[n];
      o[N + n] = sensors_->qdot()[n];
      o[2 * N + n] = q_r_[n];
      o[3 * N + n] = qdot_r_[n];
    }
    return obs;
  }
  py::dict info() const {
    py::dict d;
    d["t"] = time();
    d["q"] = Eigen::VectorXd(plant_->q());
    d["qdot"] = Eigen::VectorXd(plant_->qdot());
    d["q_r"] = q_r_;
    d["tau"] = command_;
    return d;
  }

  experiments::ExperimentConfig x_;
  std::unique_ptr<plants::Plant> plant_;
  std::optional<plants::SensorModel> sensors_;
  std::optional<plants::ActuatorModel> actuators_;
  std::optional<plants::TorqueDisturbance> disturbance_;
  std::optional<control::CerebellarController> controller_;
  long k_ = 0, ticks_ = 0;
  bool done_ = false;
  Eigen::VectorXd q_r_, qdot_r_, tau_, command_;
};

}  // namespace

void bind_experiments(py::module_& root) {
  py::module_ m =
      root.def_submodule("experiments", "Experiments: the runner of `mcnn run` and a Gymnasium-style environment.");

  m.def("run_experiment", &run, py::arg("experiment"), py::arg("reps") = py::none(), py::arg("seed") = py::none(),
        py::arg("jobs") = py::none(), py::arg("out") = py::none(), py::arg("csv") = true,
        py::arg("progress") = py::none(), py::arg("stop_above") = py::none(), R"doc(
Runs an experiment (a YAML file, or a dict with the keys of one) as `mcnn run` does and returns its
summary.json as a dict, plus per-repetition numpy arrays: mae_per_repetition [repetition, joint,
period] (rad), dtau_c_per_repetition (mean |Δτ_c| [N·m], the same shape), torque_change_per_repetition (mean
|u(k) − u(k−1)| of the torque the motors apply [N·m per tick], the same shape), completed, wall_s_per_repetition. reps, seed and jobs override the file (jobs 0: all
cores). With `out` the files of `mcnn run` (summary.json, columns.json, run_<i>.csv unless csv=False)
are written there; without it nothing is kept. progress(done, total) is called after each
repetition. C++ runs without the GIL; Ctrl-C (or an exception from progress) stops the run and is
raised after it. stop_above (one limit per MAE period, inf for none): a repetition whose period p
ends with a joint-summed MAE above stop_above[p] stops there (repetitions[i]["stopped_early"], later
periods NaN), for a tuner's pruning.)doc");

  m.def(
      "resolve",
      [](py::handle path) {
        const std::string file = py::str(py::module_::import("os").attr("fspath")(path)).cast<std::string>();
        return from_yaml(experiments::resolve_experiment_file(file));
      },
      py::arg("path"), R"doc(
The experiment file as one dict: its `extends:` chain merged as `mcnn run` reads it, with its file
names (plant.model, reference.file) made absolute, so that the dict can be edited and passed to
run_experiment from any directory. Not validated (check() does that); raises ConfigError for YAML
errors and OSError for a file that cannot be read.)doc");

  m.def(
      "check",
      [](py::handle source) {
        const experiments::ExperimentConfig x = experiment_from(source);
        py::dict d;
        d["name"] = x.name;
        d["joints"] = x.joints;
        d["duration"] = x.duration;
        d["dt"] = x.dt;
        d["period"] = x.period;
        d["periods"] = experiments::mae_periods(x);
        d["repetitions"] = x.repetitions;
        d["seed"] = x.seed;
        d["architecture"] = control::to_string(x.controller.architecture);
        return d;
      },
      py::arg("experiment"), R"doc(
Reads and validates an experiment (a YAML file or a dict) without running it, as run_experiment
would: raises ConfigError naming the key (file and line for a file) of the first problem. Returns
what the experiment implies: name, joints, duration, dt, period, periods (the number of MAE
periods), repetitions, seed and architecture.)doc");

  py::class_<Environment>(m, "Environment", R"doc(
A Gymnasium-style environment over an experiment's plant, reference, sensors, actuator lag and
disturbance (Gymnasium itself is not needed): Environment(experiment, controller=False).

reset(seed=None) -> (obs, info) and step(action) -> (obs, reward, terminated, truncated, info), as in
Gymnasium ≥ 0.26. obs = [q̃, q̃̇, q_r, q̇_r] (4N: the sensed state, with the experiment's delay and
noise, and the reference); action = τ (N) applied for one control period dt (through the experiment's
actuator lag, plus the disturbance; with controller=True, added to the experiment's cerebellar
controller's τ_tot, for residual learning); reward = −Σ_n |q_r,n − q_n| of the true state after the step; terminated = the state
diverged (non-finite or |q| > divergence_limit); truncated = the experiment's duration is reached.)doc")
      .def(py::init<py::handle, bool>(), py::arg("experiment"), py::arg("controller") = false)
      .def("reset", &Environment::reset, py::arg("seed") = py::none())
      .def("step", &Environment::step, py::arg("action"))
      .def_property_readonly("joints", &Environment::joints)
      .def_property_readonly("dt", &Environment::dt, "control period [s]")
      .def_property_readonly("time", &Environment::time, "time of the current observation [s]")
      .def_property_readonly("max_episode_steps", &Environment::max_steps)
      .def_property_readonly("observation_shape", [](const Environment& e) { return py::make_tuple(4 * e.joints()); })
      .def_property_readonly("action_shape", [](const Environment& e) { return py::make_tuple(e.joints()); })
      .def_property_readonly(
          "action_high",
          [](const Environment& e) {
            const Eigen::VectorXd& l = e.effort_limit();
            return l.size() ? Eigen::VectorXd(l)
                            : Eigen::VectorXd::Constant(e.joints(), std::numeric_limits<double>::infinity());
          },
          "the plant's effort limits (inf where it has none); action_low = -action_high");
}

}  // namespace mcnn::python
