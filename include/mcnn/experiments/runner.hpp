#pragma once
/// @file
/// Runs the repetitions of an experiment in parallel (one thread per job, each repetition with its
/// own seed), writes one CSV per repetition and a summary.json, and survives interruption.
///
/// Each tick of a repetition: sense (delay, noise) → controller.update(t, q̃, q̃̇) → τ_tot +
/// τ_disturbance → plant.step(dt). Repetition i uses seeds derived from seed + i for the plant's
/// initial state, the sensor noise and the random disturbance, so the same file and seed give the
/// same results bit for bit.

#include "mcnn/experiments/experiment_config.hpp"

#include <atomic>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mcnn::experiments {

struct RunOptions {
  int repetitions = 0;                ///< 0: as in the file
  std::optional<std::uint64_t> seed;  ///< overrides the file's seed
  int jobs = 0;                       ///< threads; 0: all cores
  bool write_csv = true;              ///< run_<i>.csv per repetition
  int csv_repetitions = -1;           ///< write the CSV of the first this many repetitions only; −1: all
  std::function<void(int done, int total)>
      progress;                             ///< called (from worker threads, serialised) after each repetition
  const std::atomic<bool>* stop = nullptr;  ///< set to true to stop: unfinished repetitions are dropped
  /// Called after every plant step with (repetition, time after the step, plant), from the worker
  /// thread of that repetition — for rendering or inspection; it runs inside the loop, so keep it cheap.
  std::function<void(int, double, const plants::Plant&)> observer;
  /// Stop every repetition at this time [s] (rounded to a tick); ∞: run to the end. The stopped
  /// repetitions are not completed ("paused").
  double until = std::numeric_limits<double>::infinity();
  /// With `until`: write each paused repetition's complete state (controller, plant, sensors,
  /// disturbance, MAE sums) to repetition_state_path(save_state, i), versioned and checksummed.
  std::string save_state;
  /// Continue each repetition from repetition_state_path(resume, i). Its CSV then holds the rows
  /// from the checkpoint on; those rows and summary.json (timings excepted) equal an uninterrupted run's.
  std::string resume;
  /// Early stopping (a tuner's pruning): when period p of a repetition ends and the MAE of that
  /// period summed over the joints exceeds stop_above[p], the repetition stops there (stopped_early:
  /// not completed, not diverged, its MAE of later periods NaN). Empty, ∞ or missing entries: no limit.
  std::vector<double> stop_above;
};

/// The state file of repetition i for the base name `base`: "ck.state" → "ck.<i>.state", "ck" → "ck.<i>".
std::string repetition_state_path(const std::string& base, int repetition);

struct RepetitionResult {
  int index = 0;
  std::uint64_t seed = 0;
  bool completed = false;  ///< ran to the end (not diverged, not interrupted)
  bool diverged = false;
  bool failed = false;                   ///< could not run (e.g. an unreadable checkpoint); `message` says why
  bool stopped_early = false;            ///< stopped by RunOptions::stop_above; `message` says where
  std::string message;                   ///< why it stopped early
  std::vector<std::vector<double>> mae;  ///< joint → period → MAE of |ε| [rad]
  /// joint → period → mean |Δτ_c| [N·m]: the inverse circuit's correction (0 without one), the effort
  /// the cerebellum adds to the PID's
  std::vector<std::vector<double>> dtau_c;
  /// joint → period → mean |u(k) − u(k−1)| [N·m per tick], u the torque the motors apply: the controller's
  /// command after the actuator lag, clamped to the plant's effort limits, without the external
  /// disturbance (the first tick of a run adds 0). It shows a command that chatters from tick to tick
  /// (the weak PID's and the correction's together), which the MAE does not.
  std::vector<std::vector<double>> torque_change;
  std::vector<int> fields_inverse, fields_forward;  ///< final receptive fields per output (empty if unused)
  /// Ticks on which a circuit's granular layer grew its storage beyond its capacity (each a heap
  /// allocation in the control tick; ControllerStatus::granular_capacity_grown), and the time of the first.
  int granular_growths = 0;
  double first_growth_s = std::nan("");
  std::vector<std::pair<std::string, double>>
      plant_signals;  ///< the plant's extra signals at the end (e.g. ball drops)
  /// With automatic settings: the scales derived and their sources (AutoScaling::report_json), else empty.
  std::string auto_settings;
  double wall_s = 0.0;
};

struct ExperimentResult {
  std::vector<double> periods;  ///< start times of the MAE periods
  std::vector<RepetitionResult> repetitions;
  double wall_s = 0.0;
  double realtime_factor = 0.0;  ///< simulated seconds of all completed repetitions / (wall seconds × jobs)
  int jobs = 1;
  bool interrupted = false;
};

/// Runs `config` and writes into `out_dir` (created if needed). Files are written atomically. The
/// files an earlier run listed in out_dir/manifest.json are removed first, and the new manifest lists
/// summary.json, columns.json and the run_<i>.csv written (experiments/output_manifest.hpp).
ExperimentResult run_experiment(const ExperimentConfig& config, const std::string& out_dir,
                                const RunOptions& options = {});

/// summary.json: periods, mae (joint → period → list over completed repetitions), mae_mean, mae_std,
/// mae_ci95 (joint → period), dtau_c and dtau_c_mean (mean |Δτ_c|, the same shapes), receptive_fields, wall_s,
/// realtime_factor, repetitions (per repetition: seed, completed, diverged, message, wall_s, realtime_factor =
/// simulated / wall seconds, granular_growths and first_growth_s = the ticks whose granular layer grew its storage
/// and the first one's time (null if none), plant_final = the plant's extra signals at the end, e.g. ball drops,
/// auto_settings = the automatic settings' scales or null), interrupted, config (with mode: thesis or auto) (the
/// experiment file as given, and every circuit fully resolved).
std::string summary_json(const ExperimentConfig& config, const ExperimentResult& result);

}  // namespace mcnn::experiments
