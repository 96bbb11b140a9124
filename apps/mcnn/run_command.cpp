#include "commands.hpp"
#include "progress.hpp"
#include "shared_files.hpp"

#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/experiments/runner.hpp"

#include "mcnn/io/seed.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mcnn::apps {

namespace {

struct RunCommandOptions {
  std::string experiment, out;
  int reps = 0, jobs = 0;
  std::string seed;  ///< "" = as in the file
  bool no_report = false;
  double until = std::numeric_limits<double>::infinity();
  std::string save_state, resume;
  std::string csv = "all";  ///< none | N | all
};

/// A joint's applied torque counts as chattering when its mean change per tick in the final period
/// exceeds this fraction of its effort limit (the suite report's flag, scripts/suite_report.py).
constexpr double kChatterFraction = 0.05;

/// With effort limits: a note naming the joints whose applied torque (summary.json's torque_change, mean
/// of the completed repetitions, final period) changes by more than kChatterFraction of the limit per tick.
void print_torque_chatter_note(const experiments::ExperimentConfig& x, const experiments::ExperimentResult& r) {
  if (x.effort_limit.size() != x.joints) return;
  std::vector<std::string> joints;
  for (int n = 0; n < x.joints; ++n) {
    double sum = 0.0;
    int count = 0;
    for (const auto& rep : r.repetitions) {
      if (!rep.completed || rep.torque_change.empty()) continue;
      sum += rep.torque_change[static_cast<std::size_t>(n)].back();
      ++count;
    }
    const double fraction = count > 0 ? sum / count / x.effort_limit[n] : 0.0;
    if (fraction > kChatterFraction) joints.push_back(fmt::format("{} ({:.0f} %)", n + 1, 100.0 * fraction));
  }
  if (joints.empty()) return;
  fmt::print(stderr,
             "note: the torque the motors apply changes per tick, in the final period, by more than {:.0f} % of the "
             "effort limit on joint(s) {} (summary.json: torque_change); a real actuator would have to follow that\n",
             100.0 * kChatterFraction, fmt::join(joints, ", "));
}

int run(const RunCommandOptions& o) {
  const experiments::ExperimentConfig x = experiments::load_experiment(o.experiment);
  experiments::RunOptions ro;
  ro.repetitions = o.reps;
  ro.jobs = o.jobs;
  if (!o.seed.empty()) ro.seed = *io::parse_seed(o.seed);  // checked by the option
  ro.until = o.until;
  ro.save_state = o.save_state;
  ro.resume = o.resume;
  ro.csv_repetitions = *parse_csv_count(o.csv);  // checked by the option
  ro.write_csv = ro.csv_repetitions != 0;
  ro.stop = &InterruptScope::flag();
  ro.progress = progress_printer();
  const experiments::ExperimentResult r = [&] {
    const InterruptScope interrupt;
    return experiments::run_experiment(x, o.out, ro);
  }();
  int completed = 0;
  for (const auto& rep : r.repetitions) {
    completed += rep.completed;
    if (rep.diverged || rep.failed)
      fmt::print(stderr, "repetition {} (seed {}): {}\n", rep.index, rep.seed, rep.message);
    if (rep.granular_growths > 0)
      fmt::print(stderr,
                 "note: repetition {}: a granular layer outgrew its preallocated capacity on {} tick(s), the first at "
                 "t = {:.2f} s; each is a heap allocation in the control tick (for real-time use set the circuit's "
                 "lwpr capacity, with max_fields at most that)\n",
                 rep.index, rep.granular_growths, rep.first_growth_s);
  }
  print_torque_chatter_note(x, r);
  fmt::print(
      "{}: {} of {} repetitions completed in {:.2f} s on {} thread(s) ({:.0f}x real time per thread); wrote "
      "{}/summary.json\n",
      x.name, completed, r.repetitions.size(), r.wall_s, r.jobs, r.realtime_factor, o.out);
  const bool paused = std::isfinite(o.until) && !InterruptScope::flag().load();
  if (paused && !o.save_state.empty()) {
    fmt::print("paused at t = {} s: state of repetition i in {}\n", o.until,
               experiments::repetition_state_path(o.save_state, 0)
                   .replace(experiments::repetition_state_path(o.save_state, 0).rfind(".0"), 2, ".<i>"));
  } else if (r.interrupted) {
    fmt::print("interrupted: the summary and the files of the finished repetitions are complete\n");
  }
  for (const auto& rep : r.repetitions) {
    if (rep.failed) return 1;
  }
  if (paused) return 0;
  if (!o.no_report && completed > 0) {
    const FileListing before = file_listing(o.out);
    const ScriptResult report = run_python_script("report.py", {o.out});
    add_new_files_to_manifest(o.out, before);  // the report's files, also after a failure
    if (report.ok()) {
      fmt::print("report: {}/report.html\n", o.out);
    } else {
      fmt::print(stderr, "mcnn: no report: {}\n", report.problem);
      return 1;
    }
  }
  return r.interrupted ? 130 : 0;
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "run", "Run an experiment file: repetitions in parallel, per-run CSV, summary.json, report.html");
  cmd->add_option("experiment", o->experiment, "Experiment file (YAML)")->required();
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->add_option("--reps", o->reps, "Repetitions (default: as in the file)")->check(at_least(1));
  cmd->add_option("--seed", o->seed, "Base seed, 0 ... 2^64-1 (default: as in the file)")
      ->check(CLI::Validator(
          [](const std::string& s) {
            return io::parse_seed(s) ? std::string()
                                     : fmt::format("expected a seed: an integer in [0, {}] (got {})", io::kMaxSeed, s);
          },
          "SEED"));
  cmd->add_option("--jobs", o->jobs, "Threads (default: all cores)")->check(at_least(1));
  cmd->add_flag("--no-report", o->no_report, "Do not write report.html");
  cmd->add_option("--csv", o->csv, "Per-tick CSV of none, the first N or all repetitions")
      ->capture_default_str()
      ->check(CLI::Validator(check_csv_count, "none|N|all"));
  cmd->add_option("--until", o->until, "Stop every repetition at this time [s] (with --save-state: a checkpoint)")
      ->check(at_least(0));
  cmd->add_option("--save-state", o->save_state,
                  "With --until: write repetition i's complete state to FILE with .<i> before its extension");
  cmd->add_option("--resume", o->resume,
                  "Continue every repetition from the state files written with --save-state FILE");
  return [o] { return run(*o); };
}

}  // namespace mcnn::apps
