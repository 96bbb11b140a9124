#include "commands.hpp"

#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/experiments/runner.hpp"

#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>

namespace mcnn::apps {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_interrupt(int) { g_stop.store(true); }

struct RunCommandOptions {
  std::string experiment, out;
  int reps = 0, jobs = 0;
  long long seed = -1;
  bool no_report = false;
};

/// Runs scripts/report.py on `dir` (from the source tree or the installed share folder), if Python
/// with matplotlib is there; returns whether the report was written.
bool write_report(const std::string& dir) {
  std::string script;
  for (const std::string& candidate : {std::string(MCNN_SOURCE_SCRIPTS "/report.py"), std::string(MCNN_INSTALLED_SCRIPTS "/report.py")}) {
    if (std::filesystem::exists(candidate)) {
      script = candidate;
      break;
    }
  }
  if (script.empty()) return false;
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = fmt::format("'{}' '{}' '{}'", python, script, dir);
  return std::system(cmd.c_str()) == 0;
}

int run(const RunCommandOptions& o) {
  const experiments::ExperimentConfig x = experiments::load_experiment(o.experiment);
  experiments::RunOptions ro;
  ro.repetitions = o.reps;
  ro.jobs = o.jobs;
  if (o.seed >= 0) ro.seed = static_cast<std::uint64_t>(o.seed);
  ro.stop = &g_stop;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  ro.progress = [tty](int done, int total) {
    if (tty) {
      const int width = 30, filled = width * done / total;
      fmt::print(stderr, "\r[{}{}] {}/{} repetitions", std::string(static_cast<std::size_t>(filled), '#'),
                 std::string(static_cast<std::size_t>(width - filled), ' '), done, total);
      if (done == total) fmt::print(stderr, "\n");
    } else {
      fmt::print(stderr, "repetition {}/{} done\n", done, total);
    }
  };
  std::signal(SIGINT, on_interrupt);
  const experiments::ExperimentResult r = experiments::run_experiment(x, o.out, ro);
  std::signal(SIGINT, SIG_DFL);
  int completed = 0;
  for (const auto& rep : r.repetitions) {
    completed += rep.completed;
    if (rep.diverged) fmt::print(stderr, "repetition {} (seed {}): {}\n", rep.index, rep.seed, rep.message);
  }
  fmt::print("{}: {} of {} repetitions completed in {:.2f} s on {} thread(s) ({:.0f}x real time per thread); wrote {}/summary.json\n",
             x.name, completed, r.repetitions.size(), r.wall_s, r.jobs, r.realtime_factor, o.out);
  if (r.interrupted) fmt::print("interrupted: the summary and the files of the finished repetitions are complete\n");
  if (!o.no_report && completed > 0) {
    if (write_report(o.out)) {
      fmt::print("report: {}/report.html\n", o.out);
    } else {
      fmt::print("no report: scripts/report.py needs python3 with matplotlib (scripts/install-deps --plots)\n");
    }
  }
  return r.interrupted ? 130 : 0;
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  auto o = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run an experiment file: repetitions in parallel, per-run CSV, summary.json, report.html");
  cmd->add_option("experiment", o->experiment, "Experiment file (YAML)")->required();
  cmd->add_option("--out", o->out, "Output folder")->required();
  cmd->add_option("--reps", o->reps, "Repetitions (default: as in the file)")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "Base seed (default: as in the file)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--jobs", o->jobs, "Threads (default: all cores)")->check(CLI::PositiveNumber);
  cmd->add_flag("--no-report", o->no_report, "Do not write report.html");
  return [o] { return run(*o); };
}

}  // namespace mcnn::apps
