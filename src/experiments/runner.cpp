#include "mcnn/experiments/runner.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/cerebellum/circuit_serialization.hpp"
#include "mcnn/experiments/memory_estimate.hpp"
#include "mcnn/experiments/output_manifest.hpp"
#include "mcnn/experiments/statistics.hpp"
#include "mcnn/io/atomic_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <new>
#include <optional>
#include <thread>

namespace mcnn::experiments {

namespace {

using Clock = std::chrono::steady_clock;

/// SplitMix64: decorrelated seeds for the independent random streams of one repetition.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// columns.json: what the CSV columns are, for readers such as scripts/report.py (names from the
/// signal tables, so that a new signal or plasticity rule needs no change in the readers).
std::string columns_schema(int N, const std::vector<std::string>& plant_signals,
                           const control::CerebellarController& c) {
  nlohmann::json j;
  j["joints"] = N;
  nlohmann::json joint = nlohmann::json::array({"q", "qdot"});
  for (const control::ControllerSignals::Signal& f : control::ControllerSignals::fields()) {
    if (f.logged) joint.push_back(std::string(f.column));
  }
  j["per_joint"] = joint;
  nlohmann::json circuits = nlohmann::json::object();
  for (const auto& [prefix, circuit] : {std::pair{"inv", c.inverse_circuit()}, std::pair{"fwd", c.forward_circuit()}}) {
    if (!circuit) continue;
    const cerebellum::CircuitState& st = circuit->state();
    nlohmann::json cj;
    cj["role"] = std::string(prefix) == "inv" ? "inverse" : "forward";
    cj["channels"] = st.io.cols();
    cj["granular"] = circuit->parameters().granular;
    cj["unit_name"] = circuit->granular_layer() ? std::string(circuit->granular_layer()->unit_name()) : "units";
    nlohmann::json weights = nlohmann::json::array(), per_channel = nlohmann::json::array(), per_joint = weights;
    cerebellum::PlasticityRules::for_each(
        [&]<class R>(std::type_identity<R>, std::size_t) { weights.push_back(std::string(R::weight)); });
    for (const auto& col : cerebellum::channel_columns(st, cerebellum::in_experiment, true))
      per_channel.push_back(std::string(col.name));
    for (const auto& col : cerebellum::joint_columns(st, cerebellum::in_experiment))
      per_joint.push_back(std::string(col.name));
    cj["weights"] = weights;
    cj["per_channel"] = per_channel;
    cj["per_joint"] = per_joint;
    circuits[prefix] = cj;
  }
  j["circuits"] = circuits;
  j["plant"] = plant_signals;
  j["column_pattern"] =
      "per joint: <name>_<joint>; per circuit and microcircuit: <circuit>_<name>_<joint>_<channel>; "
      "per circuit and joint: <circuit>_<name>_<joint>";
  return j.dump(1) + "\n";
}

/// The columns of one circuit in the CSV: "inv" or "fwd", its weights per microcircuit and its
/// per-joint signals marked for experiments (names from the circuit state's table).
struct CircuitColumns {
  const char* prefix;
  const cerebellum::CircuitState* state;
  std::vector<cerebellum::SignalColumn> channel, joint;
};

std::vector<CircuitColumns> circuit_columns(const control::CerebellarController& c) {
  std::vector<CircuitColumns> out;
  for (const auto& [prefix, circuit] : {std::pair{"inv", c.inverse_circuit()}, std::pair{"fwd", c.forward_circuit()}}) {
    if (!circuit) continue;
    const cerebellum::CircuitState& s = circuit->state();
    out.push_back({prefix, &s, cerebellum::channel_columns(s, cerebellum::in_experiment, true),
                   cerebellum::joint_columns(s, cerebellum::in_experiment)});
  }
  return out;
}

void header(std::string& out, int N, const std::vector<CircuitColumns>& circuits,
            const std::vector<std::string>& plant_signals) {
  out += "time";
  for (int n = 1; n <= N; ++n) {
    out += fmt::format(",q_{0},qdot_{0}", n);  // the plant's state
    for (const control::ControllerSignals::Signal& f : control::ControllerSignals::fields()) {
      if (f.logged) out += fmt::format(",{}_{}", f.column, n);
    }
  }
  for (const CircuitColumns& c : circuits) {
    for (int n = 1; n <= N; ++n) {
      const int C = static_cast<int>(c.state->io.cols());
      for (int ch = 1; ch <= C; ++ch) {
        for (const auto& col : c.channel) out += fmt::format(",{}_{}_{}_{}", c.prefix, col.name, n, ch);
      }
      for (const auto& col : c.joint) out += fmt::format(",{}_{}_{}", c.prefix, col.name, n);
    }
  }
  for (const std::string& name : plant_signals) out += "," + name;
  out += '\n';
}

void row(std::string& out, double t, const plants::Plant& plant, const control::CerebellarController& c,
         const std::vector<CircuitColumns>& circuits, const Eigen::VectorXd& plant_signals) {
  const control::ControllerSignals& s = c.signals();
  out += fmt::format("{:.4f}", t);
  for (int n = 0; n < plant.joints(); ++n) {
    out += fmt::format(",{:.7g},{:.7g}", plant.q()[n], plant.qdot()[n]);
    for (const control::ControllerSignals::Signal& f : control::ControllerSignals::fields()) {
      if (f.logged) out += fmt::format(",{:.7g}", (s.*f.member)[n]);
    }
  }
  for (const CircuitColumns& cc : circuits) {
    const int C = static_cast<int>(cc.state->io.cols());
    for (int n = 0; n < plant.joints(); ++n) {
      for (int ch = 0; ch < C; ++ch) {
        for (const auto& col : cc.channel) out += fmt::format(",{:.7g}", (*col.matrix)(n, ch));
      }
      for (const auto& col : cc.joint) {
        if (col.real) out += fmt::format(",{:.7g}", (*col.real)[n]);
        if (col.integer) out += fmt::format(",{}", (*col.integer)[n]);
      }
    }
  }
  for (const double v : plant_signals) out += fmt::format(",{:.7g}", v);
  out += '\n';
}

constexpr char kRepetitionMagic[8] = {'M', 'C', 'N', 'N', 'R', 'E', 'P', '1'};
constexpr std::int32_t kRepetitionVersion = 4;  // 2: with the Δτ_c sums; 3: with the actuator lag; 4: with the
                                                // applied torque's change sums and its last value

/// Identifies the experiment a checkpoint belongs to: its resolved file and the repetition's seed.
std::uint64_t fingerprint(const ExperimentConfig& x, std::uint64_t seed) {
  const std::string id = x.resolved_yaml + fmt::format("|seed {}|dt {}|duration {}", seed, x.dt, x.duration);
  return io::detail::fnv1a(id.data(), id.size());
}

/// The per-period sums a repetition accumulates (divided by the counts when it ends).
struct PeriodSums {
  std::vector<std::vector<double>>& mae;            ///< joint → period → Σ |ε| [rad]
  std::vector<std::vector<double>>& dtau_c;         ///< joint → period → Σ |Δτ_c| [N·m]
  std::vector<std::vector<double>>& torque_change;  ///< joint → period → Σ |u(k) − u(k−1)| [N·m]
  Eigen::VectorXd& applied;                         ///< u of the last tick (see RepetitionResult::torque_change)
  std::vector<int>& counts;                         ///< period → ticks
};

template <class A>
void describe_sums(A& a, const PeriodSums& sums) {
  for (auto& joint : sums.mae) a.array("mae sums", joint.data(), static_cast<int>(joint.size()));
  for (auto& joint : sums.dtau_c) a.array("correction sums", joint.data(), static_cast<int>(joint.size()));
  for (auto& joint : sums.torque_change)
    a.array("applied torque change sums", joint.data(), static_cast<int>(joint.size()));
  a.vector("applied torque", sums.applied, static_cast<int>(sums.applied.size()));
  for (int& c : sums.counts) a.scalar("period count", c);
}

std::string save_repetition(const ExperimentConfig& x, std::uint64_t seed, int index, long k, PeriodSums sums,
                            const control::CerebellarController& controller, const plants::Plant& plant,
                            const plants::SensorModel& sensors, const plants::ActuatorModel& actuators,
                            const plants::TorqueDisturbance& disturbance) {
  io::detail::BinaryWriter w;
  auto id = static_cast<std::int64_t>(fingerprint(x, seed));
  std::int64_t tick = k;
  int rep = index, joints = x.joints, periods = static_cast<int>(sums.counts.size());
  w.scalar("experiment", id);
  w.scalar("repetition", rep);
  w.scalar("joints", joints);
  w.scalar("periods", periods);
  w.scalar("tick", tick);
  describe_sums(w, sums);
  std::string c = controller.save_state(), p = plant.save_state(), s = sensors.save_state(), a = actuators.save_state(),
              d = disturbance.save_state();
  w.scalar("controller", c);
  w.scalar("plant", p);
  w.scalar("sensors", s);
  w.scalar("actuators", a);
  w.scalar("disturbance", d);
  return io::detail::seal(kRepetitionMagic, kRepetitionVersion, w.out);
}

/// Restores a checkpoint written by save_repetition; returns the tick to continue from. Throws
/// std::runtime_error naming the file when it belongs to another experiment, seed or repetition.
long restore_repetition(const std::string& bytes, const std::string& path, const ExperimentConfig& x,
                        std::uint64_t seed, int periods, const PeriodSums& sums,
                        control::CerebellarController& controller, plants::Plant& plant, plants::SensorModel& sensors,
                        plants::ActuatorModel& actuators, plants::TorqueDisturbance& disturbance) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(fmt::format("cannot resume from '{}': {}", path, why));
  };
  try {
    const std::string payload = io::detail::unseal(bytes, kRepetitionMagic, kRepetitionVersion, "repetition state");
    io::detail::BinaryReader r(payload.data(), payload.size());
    std::int64_t id = 0, tick = 0;
    int rep = 0, joints = 0, n_periods = 0;
    r.scalar("experiment", id);
    r.scalar("repetition", rep);
    if (static_cast<std::uint64_t>(id) != fingerprint(x, seed))
      fail("it was saved by another experiment file, seed, dt or duration");
    r.scalar("joints", joints);
    r.scalar("periods", n_periods);
    if (joints != x.joints || n_periods != periods) fail("its joints or MAE periods differ from this experiment's");
    r.scalar("tick", tick);
    if (tick < 0 || tick > std::lround(x.duration / x.dt)) fail("its tick is outside the experiment");
    describe_sums(r, sums);
    std::string c, p, s, a, d;
    r.scalar("controller", c);
    r.scalar("plant", p);
    r.scalar("sensors", s);
    r.scalar("actuators", a);
    r.scalar("disturbance", d);
    if (r.position() != payload.size()) fail("trailing bytes");
    controller.restore_state(c, path);
    plant.restore_state(p, path);
    sensors.restore_state(s, path);
    actuators.restore_state(a, path);
    disturbance.restore_state(d, path);
    return static_cast<long>(tick);
  } catch (const io::detail::FormatError& e) {
    fail(e.what());
  }
  return 0;
}

RepetitionResult run_repetition(const ExperimentConfig& x, int index, std::uint64_t seed, int periods,
                                const std::string& out_dir, const RunOptions& o) {
  RepetitionResult r;
  r.index = index;
  r.seed = seed;
  const auto t_start = Clock::now();
  const int N = x.joints;
  const bool write_csv = o.write_csv && (o.csv_repetitions < 0 || index < o.csv_repetitions);
  auto plant = x.make_plant();
  plant->reset(mix(seed));
  plants::SensorModel sensors(N, x.sensors);
  sensors.reset(mix(seed ^ 0x5e5e5e5eULL));
  plants::ActuatorModel actuators(N, x.actuators, x.dt);
  plants::TorqueDisturbance disturbance = x.make_disturbance();
  disturbance.reset(mix(seed ^ 0xd15ULL));
  control::CerebellarController controller(x.controller, x.reference);
  if (x.controller.computed_torque) {
    plants::Plant* model = plant.get();  // the baseline's exact model: the plant of this repetition
    controller.set_inverse_model(
        [model](const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                const Eigen::Ref<const Eigen::VectorXd>& qddot,
                Eigen::Ref<Eigen::VectorXd> tau) { return model->inverse_dynamics(q, qdot, qddot, tau); });
  }
  r.mae.assign(static_cast<std::size_t>(N), std::vector<double>(static_cast<std::size_t>(periods), 0.0));
  r.dtau_c = r.torque_change = r.mae;
  Eigen::VectorXd applied = Eigen::VectorXd::Zero(N);  // u(k − 1)
  std::vector<int> counts(static_cast<std::size_t>(periods), 0);
  const PeriodSums sums{r.mae, r.dtau_c, r.torque_change, applied, counts};
  std::string csv;
  const std::vector<std::string> signal_names = plant->signal_names();
  Eigen::VectorXd plant_signals = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(signal_names.size()));
  // A checkpoint: everything that evolves, and the MAE sums so far.
  long k_start = 0;
  if (!o.resume.empty()) {
    const std::string path = repetition_state_path(o.resume, index);
    k_start = restore_repetition(io::read_file(path), path, x, seed, periods, sums, controller, *plant, sensors,
                                 actuators, disturbance);
  }
  const std::vector<CircuitColumns> columns = circuit_columns(controller);  // after a restore: views of the state
  // The CSV is streamed to a temporary file in pieces of ~1 MB (memory flat in the duration) and
  // renamed into place when the repetition ends; an interrupted one leaves nothing behind.
  std::optional<io::AtomicFileWriter> csv_file;
  if (write_csv) csv_file.emplace(fmt::format("{}/run_{}.csv", out_dir, index));
  constexpr std::size_t kCsvChunk = 1u << 20;
  if (write_csv) header(csv, N, columns, signal_names);
  if (write_csv && index == 0)
    io::write_file_atomically(out_dir + "/columns.json", columns_schema(N, signal_names, controller));
  Eigen::VectorXd tau(N), command(N);
  const long ticks = std::lround(x.duration / x.dt);
  const long k_stop = std::isfinite(o.until) ? std::min(ticks, std::max(k_start, std::lround(o.until / x.dt))) : ticks;
  bool stopped = false;
  long k = k_start;
  int period_now = -1;  // the period of the previous tick
  // Whether period q, just ended, has a summed MAE above its limit in o.stop_above.
  const auto above_limit = [&](int q, double& sum) {
    if (q < 0 || static_cast<std::size_t>(q) >= o.stop_above.size() || counts[static_cast<std::size_t>(q)] == 0)
      return false;
    sum = 0.0;
    for (int n = 0; n < N; ++n)
      sum += r.mae[static_cast<std::size_t>(n)][static_cast<std::size_t>(q)] / counts[static_cast<std::size_t>(q)];
    return sum > o.stop_above[static_cast<std::size_t>(q)];
  };
  for (; k < k_stop; ++k) {
    if (o.stop && o.stop->load(std::memory_order_relaxed)) {
      stopped = true;
      r.message = fmt::format("interrupted at t = {:.2f} s", static_cast<double>(k) * x.dt);
      break;
    }
    const double t = static_cast<double>(k) * x.dt;
    sensors.sense(plant->q(), plant->qdot());
    const control::ControllerStatus s = controller.update(t, x.dt, sensors.q(), sensors.qdot(), tau);
    if (s == control::ControllerStatus::granular_capacity_grown && r.granular_growths++ == 0) r.first_growth_s = t;
    if (!control::succeeded(s)) {
      r.diverged = true;
      r.message = s == control::ControllerStatus::circuit_rejected
                      ? fmt::format("stopped at t = {:.2f} s: the {} circuit rejected its tick: {}", t,
                                    controller.failure().circuit, cerebellum::describe(controller.failure().status))
                      : fmt::format("stopped at t = {:.2f} s: {}", t, control::describe(s));
      break;
    }
    const int p = std::min(periods - 1, static_cast<int>(std::floor(t / x.period + 1e-9)));
    if (p != period_now) {
      double sum = 0.0;
      if (above_limit(period_now, sum)) {
        r.stopped_early = true;
        r.message = fmt::format(
            "stopped early at t = {:.2f} s: the MAE of period {} summed over the joints, {:.6g} rad, "
            "is above the limit {:.6g} rad",
            t, period_now, sum, o.stop_above[static_cast<std::size_t>(period_now)]);
        break;
      }
      period_now = p;
    }
    // The true position error (the plant's state, not the sensed one: noise and delay excluded).
    for (int n = 0; n < N; ++n) {
      r.mae[static_cast<std::size_t>(n)][static_cast<std::size_t>(p)] +=
          std::abs(controller.signals().q_r[n] - plant->q()[n]);
      r.dtau_c[static_cast<std::size_t>(n)][static_cast<std::size_t>(p)] += std::abs(controller.signals().dtau_c[n]);
    }
    ++counts[static_cast<std::size_t>(p)];
    if (write_csv) {
      plant->signals(plant_signals);
      row(csv, t, *plant, controller, columns, plant_signals);
      if (csv.size() >= kCsvChunk) {
        csv_file->write(csv);
        csv.clear();
      }
    }
    const Eigen::VectorXd& motor = actuators.apply(tau);
    command = motor + disturbance.at(t);
    // u(k): what the motors apply (the command after the actuator lag, within the effort limits; the
    // external disturbance excluded). Its first tick adds no change.
    const bool limited = x.effort_limit.size() == N;
    for (int n = 0; n < N; ++n) {
      const double u = limited ? std::clamp(motor[n], -x.effort_limit[n], x.effort_limit[n]) : motor[n];
      if (k > 0) r.torque_change[static_cast<std::size_t>(n)][static_cast<std::size_t>(p)] += std::abs(u - applied[n]);
      applied[n] = u;
    }
    plant->step(command, x.dt);
    if (o.observer) o.observer(index, plant->time(), *plant);
    const Eigen::VectorXd& q = plant->q();
    if (!q.allFinite() || !plant->qdot().allFinite() || q.cwiseAbs().maxCoeff() > x.divergence_limit) {
      r.diverged = true;
      r.message = fmt::format("diverged at t = {:.2f} s: joint state {} (limit |q| <= {} rad)", t + x.dt,
                              q.allFinite() ? "far outside its range" : "not finite", x.divergence_limit);
      break;
    }
  }
  const bool paused = !stopped && !r.diverged && !r.stopped_early && k < ticks;
  if (paused && !o.save_state.empty()) {
    const std::string path = repetition_state_path(o.save_state, index);
    io::write_file_atomically(
        path, save_repetition(x, seed, index, k, sums, controller, *plant, sensors, actuators, disturbance));
    r.message = fmt::format("paused at t = {:.2f} s; state saved to {}", static_cast<double>(k) * x.dt, path);
  } else if (paused) {
    r.message = fmt::format("paused at t = {:.2f} s", static_cast<double>(k) * x.dt);
  }
  for (int p = 0; p < periods; ++p) {
    for (int n = 0; n < N; ++n) {
      for (auto* sum : {&r.mae, &r.dtau_c, &r.torque_change}) {
        auto& m = (*sum)[static_cast<std::size_t>(n)][static_cast<std::size_t>(p)];
        m = counts[static_cast<std::size_t>(p)] > 0 ? m / counts[static_cast<std::size_t>(p)] : std::nan("");
      }
    }
  }
  for (const auto& [circuit, fields] : {std::pair{controller.inverse_circuit(), &r.fields_inverse},
                                        std::pair{controller.forward_circuit(), &r.fields_forward}}) {
    if (!circuit) continue;
    for (int n = 0; n < N; ++n) fields->push_back(circuit->state().units[n]);
  }
  if (x.controller.automatic) r.auto_settings = controller.auto_scaling().report_json();
  plant->signals(plant_signals);
  for (std::size_t i = 0; i < signal_names.size(); ++i)
    r.plant_signals.emplace_back(signal_names[i], plant_signals[static_cast<Eigen::Index>(i)]);
  r.completed = !stopped && !r.diverged && !r.stopped_early && !paused;
  // Interrupted repetitions leave no file; diverged ones keep theirs (up to the divergence) for diagnosis.
  if (write_csv && !stopped) {
    csv_file->write(csv);
    csv_file->commit();
  }
  r.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return r;
}

}  // namespace

std::string repetition_state_path(const std::string& base, int repetition) {
  const std::filesystem::path p(base);
  const std::string ext = p.extension().string();
  const std::string stem = ext.empty() ? base : base.substr(0, base.size() - ext.size());
  return fmt::format("{}.{}{}", stem, repetition, ext);
}

ExperimentResult run_experiment(const ExperimentConfig& x, const std::string& out_dir, const RunOptions& o) {
  std::filesystem::create_directories(out_dir);
  remove_listed_outputs(out_dir);  // a reused folder: the files of the run before go first
  if (!o.save_state.empty()) {
    const std::filesystem::path folder = std::filesystem::path(o.save_state).parent_path();
    if (!folder.empty()) std::filesystem::create_directories(folder);
  }
  const int reps = o.repetitions > 0 ? o.repetitions : x.repetitions;
  if (!(x.duration > 0.0 && x.dt > 0.0 && x.period > 0.0 && x.duration / x.dt <= kMaxTicks &&
        x.duration / x.period <= kMaxPeriods))
    throw std::invalid_argument(
        fmt::format("experiment sizes out of range: duration {} s, dt {} s, period {} s "
                    "(at most {:g} ticks and {:g} periods)",
                    x.duration, x.dt, x.period, kMaxTicks, kMaxPeriods));
  if (reps > kMaxRepetitions)
    throw std::invalid_argument(fmt::format("{} repetitions asked for; at most {}", reps, kMaxRepetitions));
  check_memory(x, reps);  // also for configurations built in code, and for --reps
  const std::uint64_t seed = o.seed.value_or(x.seed);
  const int jobs = std::max(
      1, std::min(reps, o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))));
  const int periods = mae_periods(x);
  ExperimentResult result;
  result.jobs = jobs;
  for (int p = 0; p < periods; ++p) result.periods.push_back(p * x.period);
  result.repetitions.resize(static_cast<std::size_t>(reps));
  std::atomic<int> next{0}, done{0};
  std::mutex progress_mutex;
  const auto t0 = Clock::now();
  std::vector<char> started(static_cast<std::size_t>(reps), 0);
  const auto worker = [&] {
    for (int i = next++; i < reps; i = next++) {
      if (o.stop && o.stop->load(std::memory_order_relaxed)) break;  // the rest never start
      started[static_cast<std::size_t>(i)] = 1;
      try {
        result.repetitions[static_cast<std::size_t>(i)] =
            run_repetition(x, i, seed + static_cast<std::uint64_t>(i), periods, out_dir, o);
      } catch (const std::bad_alloc&) {  // within the estimate, but more than the machine has free
        RepetitionResult& r = result.repetitions[static_cast<std::size_t>(i)];
        r.index = i;
        r.seed = seed + static_cast<std::uint64_t>(i);
        r.failed = true;
        double bytes = 0.0;
        for (const MemoryPart& p : repetition_memory(x)) bytes += p.bytes;
        r.message = fmt::format("out of memory while running repetition {} (estimated {:.3g} GB; fewer jobs need less)",
                                i, bytes / 1e9);
      } catch (const std::exception& e) {  // e.g. a checkpoint that cannot be read: this repetition fails
        RepetitionResult& r = result.repetitions[static_cast<std::size_t>(i)];
        r.index = i;
        r.seed = seed + static_cast<std::uint64_t>(i);
        r.failed = true;
        r.message = e.what();
      }
      const int d = ++done;
      if (o.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        o.progress(d, reps);
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 1; j < jobs; ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  // Only repetitions that started are reported: a stop with many pending ones neither runs nor lists them.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < started.size(); ++i) {
    if (!started[i]) continue;
    if (kept != i) result.repetitions[kept] = std::move(result.repetitions[i]);
    ++kept;
  }
  if (kept < result.repetitions.size()) result.interrupted = true;
  result.repetitions.resize(kept);
  double simulated = 0.0;
  for (const auto& r : result.repetitions) {
    if (r.completed) simulated += x.duration;
    if (!r.completed && !r.diverged && !r.failed && !r.stopped_early) result.interrupted = true;
  }
  result.realtime_factor = result.wall_s > 0.0 ? simulated / (result.wall_s * jobs) : 0.0;
  io::write_file_atomically(out_dir + "/summary.json", summary_json(x, result));
  std::vector<std::string> written{"summary.json"};
  if (std::filesystem::exists(std::filesystem::path(out_dir) / "columns.json")) written.push_back("columns.json");
  for (const auto& r : result.repetitions) {
    const std::string name = fmt::format("run_{}.csv", r.index);
    if (std::filesystem::exists(std::filesystem::path(out_dir) / name)) written.push_back(name);
  }
  write_output_manifest(out_dir, written);
  return result;
}

std::string summary_json(const ExperimentConfig& x, const ExperimentResult& r) {
  nlohmann::json j;
  j["name"] = x.name;
  j["periods"] = r.periods;
  const int N = x.joints;
  const std::size_t P = r.periods.size();
  // joint → period → the values of the completed repetitions, and their statistics
  const auto per_period = [&](std::vector<std::vector<double>> RepetitionResult::*member, const std::string& name,
                              bool with_spread) {
    nlohmann::json values_all = nlohmann::json::array(), mean = values_all, sd = values_all, ci = values_all;
    for (int n = 0; n < N; ++n) {
      nlohmann::json per = nlohmann::json::array(), m = per, s = per, c = per;
      for (std::size_t p = 0; p < P; ++p) {
        std::vector<double> values;
        for (const auto& rep : r.repetitions) {
          if (rep.completed) values.push_back((rep.*member)[static_cast<std::size_t>(n)][p]);
        }
        const SampleStatistics st = sample_statistics(values);
        per.push_back(values);
        m.push_back(st.mean);
        s.push_back(st.std);
        c.push_back(st.ci95);
      }
      values_all.push_back(per);
      mean.push_back(m);
      sd.push_back(s);
      ci.push_back(c);
    }
    j[name] = values_all;
    j[name + "_mean"] = mean;
    if (with_spread) {
      j[name + "_std"] = sd;
      j[name + "_ci95"] = ci;
    }
  };
  per_period(&RepetitionResult::mae, "mae", true);
  per_period(&RepetitionResult::dtau_c, "dtau_c", false);
  per_period(&RepetitionResult::torque_change, "torque_change", false);
  nlohmann::json fields = nlohmann::json::object();
  for (const auto& [name, member] : {std::pair{"inverse", &RepetitionResult::fields_inverse},
                                     std::pair{"forward", &RepetitionResult::fields_forward}}) {
    nlohmann::json per = nlohmann::json::array();
    for (const auto& rep : r.repetitions) {
      if (!(rep.*member).empty()) per.push_back(rep.*member);
    }
    if (!per.empty()) fields[name] = per;
  }
  j["receptive_fields"] = fields;
  nlohmann::json reps = nlohmann::json::array();
  for (const auto& rep : r.repetitions) {
    nlohmann::json signals = nlohmann::json::object();
    for (const auto& [name, value] : rep.plant_signals) signals[name] = value;
    reps.push_back(
        {{"index", rep.index},
         {"auto_settings", rep.auto_settings.empty() ? nlohmann::json() : nlohmann::json::parse(rep.auto_settings)},
         {"seed", rep.seed},
         {"completed", rep.completed},
         {"diverged", rep.diverged},
         {"stopped_early", rep.stopped_early},
         {"message", rep.message},
         {"wall_s", rep.wall_s},
         {"realtime_factor", rep.completed && rep.wall_s > 0.0 ? x.duration / rep.wall_s : 0.0},
         {"granular_growths", rep.granular_growths},
         {"first_growth_s", rep.granular_growths > 0 ? nlohmann::json(rep.first_growth_s) : nlohmann::json()},
         {"plant_final", signals}});
  }
  j["repetitions"] = reps;
  j["interrupted"] = r.interrupted;
  j["wall_s"] = r.wall_s;
  j["realtime_factor"] = r.realtime_factor;
  j["jobs"] = r.jobs;
  nlohmann::json cfg;
  cfg["file"] = x.source;
  cfg["yaml"] = x.resolved_yaml;
  cfg["architecture"] = control::to_string(x.controller.architecture);
  cfg["mode"] = x.controller.automatic ? "auto" : "thesis";
  cfg["duration"] = x.duration;
  cfg["dt"] = x.dt;
  cfg["period"] = x.period;
  cfg["joints"] = N;
  // The plant's effort limits [N·m] (empty: none), the scale of torque_change.
  cfg["effort_limit"] = std::vector<double>(x.effort_limit.data(), x.effort_limit.data() + x.effort_limit.size());
  if (x.controller.uses(control::CircuitRole::inverse))
    cfg["inverse_circuit"] = nlohmann::json::parse(cerebellum::circuit_parameters_json(x.controller.inverse_circuit));
  if (x.controller.uses(control::CircuitRole::forward))
    cfg["forward_circuit"] = nlohmann::json::parse(cerebellum::circuit_parameters_json(x.controller.forward_circuit));
  j["config"] = cfg;
  return j.dump(1) + "\n";
}

}  // namespace mcnn::experiments
