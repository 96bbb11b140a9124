#include "commands.hpp"
#include "progress.hpp"
#include "shared_files.hpp"

#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/experiments/runner.hpp"
#include "mcnn/io/atomic_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcnn::apps {

namespace {

struct ReproduceOptions {
  std::string appendix;  // appendix-b | appendix-c | suite
  std::string out = "out/reproduce";
  std::string preset = "quarter_ranges";
  std::string mode = "auto";        ///< suite: auto | thesis
  double duration = 0.0;            ///< suite: > 0 overrides the files' duration
  std::vector<std::string> plants;  ///< suite: a subset of examples/suite/ by name
  int reps = 0, jobs = 0;
  std::string csv = "1";  ///< none | N | all
  bool studies = false, no_report = false;
};

/// One experiment of a reproduction: a shipped variant file plus optional overrides (YAML text).
struct Experiment {
  std::string name, variant, overrides;
  int joints = 0;  ///< suite: the plant's joint count (for the thesis setting's per-joint ranges)
};

/// The 2-link-arm setting of docs/model.md §7 on every one of N joints (the suite's `--mode thesis`):
/// error ranges ±0.2 rad / ±0.8 rad/s, inverse signal range ±10 and gain 5 N·m, forward ±1 and 3 rad/s.
std::string thesis_setting(int joints) {
  std::vector<std::string> ranges(static_cast<std::size_t>(joints), "[[-0.2, 0.2], [-0.8, 0.8]]");
  const std::string r = fmt::format("[{}]", fmt::join(ranges, ", "));
  return fmt::format(
      "  mode: thesis\n  inverse: {{range_io: {0}, range_signal: [-10, 10], output_gain: 5}}\n"
      "  forward: {{range_io: {0}, range_signal: [-1, 1], output_gain: 3}}\n",
      r);
}

/// The plant suite (docs/model.md §9): every examples/suite/*.yaml (or the named ones) under each of
/// the architectures I–IV, the computed-torque floor (CT) and iterative learning control (ILC).
std::vector<Experiment> suite(const ReproduceOptions& o) {
  const std::string dir = find_example("suite");
  if (dir.empty()) throw std::runtime_error("reproduce: the shipped suite folder examples/suite not found");
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  for (const std::string& wanted : o.plants) {
    if (std::find(names.begin(), names.end(), wanted) == names.end())
      throw std::invalid_argument(
          fmt::format("reproduce: --plants: no suite plant '{}' (known: {})", wanted, fmt::join(names, ", ")));
  }
  std::vector<Experiment> list;
  for (const std::string& plant : names) {
    // Every file is read, the unselected too, so that a broken suite file is reported at once.
    const std::string file = "suite/" + plant + ".yaml";
    const int joints = experiments::load_experiment(find_example(file)).joints;
    if (!o.plants.empty() && std::find(o.plants.begin(), o.plants.end(), plant) == o.plants.end()) continue;
    // One run of the plant: its controller section (architecture I for the baselines), the duration.
    const auto add = [&](const std::string& name, const std::string& architecture, const std::string& settings) {
      std::string text = fmt::format("controller:\n  architecture: {}\n{}", architecture, settings);
      if (o.duration > 0.0) text += fmt::format("duration: {}\n", o.duration);
      list.push_back({fmt::format("{}_{}", plant, name), file, text, joints});
    };
    for (const char* a : {"I", "II", "III", "IV"})
      add(a, a, o.mode == "thesis" ? thesis_setting(joints) : "  mode: auto\n");
    // The baselines of docs/model.md §9.4: computed torque with the plant's exact inverse dynamics
    // (the floor), iterative learning control on the weak PID from learn_start, and a position PID
    // tuned by its pole-placement rule.
    add("CT", "I", "  computed_torque: {bandwidth: 2, phase_budget: 0.5}\n");
    add("ILC", "I", "  ilc: {gain: 0.05, lead: 1}\n");
    add("PID", "I", "  position_pid: {phase_budget: 0.5}\n");
  }
  return list;
}

std::vector<Experiment> appendix_b() {
  std::vector<Experiment> list;
  for (const char* e : {"I", "II", "III", "IV"})
    list.push_back({fmt::format("exp{}", e), fmt::format("icub/appendix_b/exp{}.yaml", e), ""});
  return list;
}

std::vector<Experiment> appendix_c(bool studies) {
  std::vector<Experiment> list;
  for (const char* a : {"I", "II", "III", "IV"}) {
    for (const char* c : {"A", "B"}) {
      list.push_back({fmt::format("arch{}_case{}", a, c), fmt::format("icub/appendix_c/arch{}_case{}.yaml", a, c), ""});
    }
  }
  if (!studies) return list;
  // Ablation of the tandem scheme: one DCN input off in both circuits.
  for (const char* input : {"pc", "mf", "io"}) {
    list.push_back({fmt::format("archIV_caseA_no_{}", input), "icub/appendix_c/archIV_caseA.yaml",
                    fmt::format("controller: {{inverse: {{{0}_on: false}}, forward: {{{0}_on: false}}}}\n", input)});
  }
  // Receptive-field counts against Table C.2: the mossy fibres scaled before the granular layer
  // (LWPR norm_in: inverse inputs q̇_r, q̇ divided by 0.1 rad/s; forward inputs q̇_r, τ by 0.03).
  // And the per-joint, per-channel plasticity of the thesis's Table C.1 instead of docs/model.md §3.5's.
  for (const char* a : {"II", "III", "IV"}) {
    for (const char* c : {"A", "B"}) {
      const std::string variant = fmt::format("icub/appendix_c/arch{}_case{}.yaml", a, c);
      list.push_back({fmt::format("arch{}_case{}_scaled", a, c), variant,
                      "controller: {inverse: {lwpr: {norm_in: 0.1}}, forward: {lwpr: {norm_in: 0.03}}}\n"});
      list.push_back({fmt::format("arch{}_case{}_table_c1", a, c), variant,
                      "controller: {inverse: {preset: table_c1_inverse}, forward: {preset: table_c1_forward}}\n"});
    }
  }
  return list;
}

int reproduce(const ReproduceOptions& o) {
  if (o.appendix != "appendix-b" && o.appendix != "appendix-c" && o.appendix != "suite") {
    throw std::invalid_argument(
        fmt::format("reproduce: expected appendix-b, appendix-c or suite (got '{}')", o.appendix));
  }
  const bool is_suite = o.appendix == "suite";
  const std::string preset = is_suite ? "" : find_example(fmt::format("icub/presets/{}.yaml", o.preset));
  if (!is_suite && preset.empty())
    throw std::invalid_argument(
        fmt::format("reproduce: no preset '{}' (expected quarter_ranges or thesis_ranges)", o.preset));
  if (o.studies && o.appendix != "appendix-c")
    throw std::invalid_argument("reproduce: --studies applies to appendix-c only");
  if (!is_suite && (o.duration > 0.0 || !o.plants.empty()))
    throw std::invalid_argument("reproduce: --duration and --plants apply to the suite only");
  if (o.mode != "auto" && o.mode != "thesis")
    throw std::invalid_argument(fmt::format("reproduce: --mode must be auto or thesis (got '{}')", o.mode));
  const std::vector<Experiment> list = is_suite                     ? suite(o)
                                       : o.appendix == "appendix-b" ? appendix_b()
                                                                    : appendix_c(o.studies);
  std::filesystem::create_directories(o.out);
  const InterruptScope interrupt;
  double wall = 0.0;
  for (const Experiment& e : list) {
    const std::string variant = find_example(e.variant);
    if (variant.empty())
      throw std::runtime_error(fmt::format("reproduce: shipped experiment file examples/{} not found", e.variant));
    // Each folder records exactly what ran: the variant, the preset over it, the study's overrides.
    const std::string dir = o.out + "/" + e.name;
    std::filesystem::create_directories(dir);
    const std::string file = dir + "/experiment.yaml";
    const auto absolute = [](const std::string& f) { return std::filesystem::absolute(f).lexically_normal().string(); };
    const std::string extends = is_suite ? fmt::format("['{}']", absolute(variant))
                                         : fmt::format("['{}', '{}']", absolute(variant), absolute(preset));
    io::write_file_atomically(file, fmt::format("# written by `mcnn reproduce {}`\nextends: {}\nname: {}\n{}",
                                                o.appendix, extends, e.name, e.overrides));
    const experiments::ExperimentConfig x = experiments::load_experiment(file);
    experiments::RunOptions ro;
    ro.repetitions = o.reps;
    ro.jobs = o.jobs;
    ro.csv_repetitions = *parse_csv_count(o.csv);  // checked by the option
    ro.write_csv = ro.csv_repetitions != 0;
    ro.stop = &InterruptScope::flag();
    ro.progress = progress_printer(e.name);
    const experiments::ExperimentResult r = experiments::run_experiment(x, dir, ro);
    wall += r.wall_s;
    fmt::print("{}: {} repetitions in {:.1f} s ({:.0f}x real time per thread)\n", e.name, r.repetitions.size(),
               r.wall_s, r.realtime_factor);
    if (r.interrupted) {
      const int total = o.reps > 0 ? o.reps : x.repetitions;
      const auto completed = std::count_if(r.repetitions.begin(), r.repetitions.end(),
                                           [](const experiments::RepetitionResult& rep) { return rep.completed; });
      fmt::print("interrupted: {} has {} of {} repetitions complete{}\n", dir, completed, total,
                 &e == &list.front() ? "" : "; the experiments before it are complete");
      return 130;
    }
  }
  fmt::print("{} experiments in {:.1f} s of wall time; results in {}\n", list.size(), wall, o.out);
  if (o.no_report) return 0;
  const ScriptResult report = is_suite ? run_python_script("suite_report.py", {o.out, o.mode})
                                       : run_python_script("reproduction_report.py", {o.appendix, o.out, o.preset});
  if (!report.ok()) {
    fmt::print(stderr, "mcnn: no report: {}\n", report.problem);
    return 1;
  }
  fmt::print("report: {}/report/report.md\n", o.out);
  return 0;
}

}  // namespace

std::function<int()> add_reproduce_command(CLI::App& app) {
  auto o = std::make_shared<ReproduceOptions>();
  CLI::App* cmd = app.add_subcommand("reproduce",
                                     "Run the thesis's experiments on the MuJoCo iCub task, or the plant suite, and "
                                     "write a report");
  cmd->add_option("appendix", o->appendix,
                  "appendix-b (experiments I-IV, architecture II), appendix-c (architectures I-IV x cases A, B) or "
                  "suite (examples/suite/ x architectures I-IV)")
      ->required();
  cmd->add_option("--mode", o->mode, "suite: auto (derived settings) or thesis (the 2-link-arm setting on every joint)")
      ->capture_default_str();
  cmd->add_option("--duration", o->duration, "suite: run every plant for this long [s] instead of the files' 1200 s")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--plants", o->plants, "suite: only these plants (file names in examples/suite/ without .yaml)")
      ->delimiter(',');
  cmd->add_option("--out", o->out, "Output folder: one result folder per experiment, and report/")
      ->capture_default_str();
  cmd->add_option("--reps", o->reps, "Repetitions per experiment (default: as in the files, 20)")->check(at_least(1));
  cmd->add_option("--jobs", o->jobs, "Threads (default: all cores)")->check(at_least(1));
  cmd->add_option("--preset", o->preset, "Circuit setting: quarter_ranges (headline) or thesis_ranges")
      ->capture_default_str();
  cmd->add_option("--csv", o->csv, "Per-tick CSV of none, the first N or all repetitions of each experiment")
      ->capture_default_str()
      ->check(CLI::Validator(check_csv_count, "none|N|all"));
  cmd->add_flag("--studies", o->studies,
                "appendix-c: also the ablation of IV (PC, MF, IO off), the input scaling of Table C.2 and the "
                "plasticity of Table C.1");
  cmd->add_flag("--no-report", o->no_report, "Do not write the report");
  return [o] { return reproduce(*o); };
}

}  // namespace mcnn::apps
