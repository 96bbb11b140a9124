// Experiment files and the runner: errors that name the key, determinism, divergence, interruption.
#include "mcnn/experiments/experiment_config.hpp"
#include "../test_temp.hpp"
#include "mcnn/experiments/memory_estimate.hpp"
#include "mcnn/experiments/output_manifest.hpp"
#include "mcnn/experiments/runner.hpp"
#include "mcnn/experiments/statistics.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/csv_table.hpp"
#include "mcnn/learning/lwpr.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <fstream>
#include <sstream>

namespace mcnn::experiments {
namespace {

const std::string kExamples = MCNN_DATA_DIR "/../examples/";

std::string temp(const std::string& name) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_experiment_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/// Replaces every occurrence of `from` in `text` by `to`; `from` must occur.
void replace_all(std::string& text, const std::string& from, const std::string& to) {
  ASSERT_NE(text.find(from), std::string::npos) << from;
  for (std::size_t pos = text.find(from); pos != std::string::npos; pos = text.find(from, pos + to.size()))
    text.replace(pos, from.size(), to);
}

/// The arm2_IV example with literal replacements applied, shortened to `seconds`.
std::string variant(const std::string& name, double seconds,
                    const std::vector<std::pair<std::string, std::string>>& replace = {}) {
  std::string text = io::read_file(kExamples + "arm2_IV.yaml");
  replace_all(text, "duration: 100", "duration: " + std::to_string(seconds));
  for (const auto& [from, to] : replace) replace_all(text, from, to);
  const std::string path = temp(name);
  io::write_file_atomically(path, text);
  return path;
}

std::string error_of(const std::string& path) {
  try {
    (void)load_experiment(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Statistics, MeanStdAndStudentConfidenceInterval) {
  const SampleStatistics s = sample_statistics({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.std, std::sqrt(5.0 / 3.0), 1e-15);
  EXPECT_NEAR(s.ci95, 3.182 * std::sqrt(5.0 / 3.0) / 2.0, 1e-12);
  EXPECT_EQ(sample_statistics({7.0}).ci95, 0.0);
  const SampleStatistics none = sample_statistics({});
  EXPECT_TRUE(std::isnan(none.mean) && std::isnan(none.std) && std::isnan(none.ci95)) << "no data is not a zero error";
  EXPECT_NEAR(student_t975(100), 1.984, 0.003);
}

TEST(ExperimentConfig, ShippedExamplesLoad) {
  for (const char* a : {"I", "II", "III", "IV"}) {
    const ExperimentConfig x = load_experiment(kExamples + "arm2_" + a + ".yaml");
    EXPECT_EQ(x.joints, 2);
    EXPECT_EQ(x.repetitions, 10);
    EXPECT_EQ(control::to_string(x.controller.architecture), a);
    EXPECT_EQ(x.controller.inverse_circuit.joint[1].output_gain, 5.0);
    EXPECT_EQ(x.controller.forward_circuit.at(1, 1).range_io.hi, 0.8);
    EXPECT_EQ(x.period, 4.0);
  }
  const ExperimentConfig clipped = load_experiment(kExamples + "arm2_IV_300s_clipped.yaml");
  EXPECT_TRUE(clipped.controller.inverse_circuit.clip_weights);
  EXPECT_EQ(clipped.controller.forward_circuit.weight_max, 0.5);
  EXPECT_EQ(clipped.duration, 300.0);
  EXPECT_EQ(load_experiment(kExamples + "pendulum_IV.yaml").joints, 1);
  EXPECT_EQ(load_experiment(kExamples + "chain3_IV.yaml").joints, 3);
}

TEST(ExperimentConfig, ShippedIcubFilesLoadWithTheirVariantsAndPresets) {
  // Appendix C: architecture from the variant, the case-B noise, the preset's per-joint ranges.
  for (const char* a : {"I", "II", "III", "IV"}) {
    for (const char* c : {"A", "B"}) {
      const ExperimentConfig x = load_experiment(kExamples + "icub/appendix_c/arch" + a + "_case" + c + ".yaml");
      EXPECT_EQ(x.joints, 3);
      EXPECT_EQ(x.repetitions, 20);
      EXPECT_EQ(x.duration, 80.0);
      EXPECT_EQ(control::to_string(x.controller.architecture), a);
      EXPECT_EQ(x.sensors.noise == plants::NoiseKind::uniform, std::string(c) == "B");
      EXPECT_EQ(x.controller.learn_start, 20.0);
      EXPECT_EQ(x.controller.correct_start, 28.0);
      EXPECT_EQ(x.controller.inverse_circuit.at(1, 0).range_io.hi, 0.075);  // quarter ranges, yaw position
      EXPECT_EQ(x.controller.forward_circuit.joint[2].output_gain, 0.1);
      EXPECT_EQ(x.controller.forward_circuit.lwpr.w_prune, 0.98);
    }
  }
  // Appendix B: 180 s, cerebellum from 40 s, the ball only in III and IV.
  for (const char* e : {"I", "II", "III", "IV"}) {
    const ExperimentConfig x = load_experiment(kExamples + "icub/appendix_b/exp" + e + ".yaml");
    EXPECT_EQ(x.duration, 180.0);
    EXPECT_EQ(x.controller.learn_start, 40.0);
    EXPECT_EQ(control::to_string(x.controller.architecture),
              std::string(e) == "II" || std::string(e) == "IV" ? "II" : "I");
  }
  // The thesis-ranges preset over a variant: only the error ranges change.
  const std::string both = temp("thesis_over_variant.yaml");
  io::write_file_atomically(both, "extends: ['" + kExamples + "icub/appendix_c/archIV_caseA.yaml', '" + kExamples +
                                      "icub/presets/thesis_ranges.yaml']\n");
  const ExperimentConfig t = load_experiment(both);
  EXPECT_EQ(t.controller.inverse_circuit.at(1, 0).range_io.hi, 0.3);
  EXPECT_EQ(t.controller.forward_circuit.at(2, 1).range_io.hi, 0.1);
  EXPECT_EQ(t.controller.inverse_circuit.joint[1].output_gain, 0.65);
  EXPECT_EQ(control::to_string(t.controller.architecture), "IV");
}

TEST(ExperimentConfig, CircuitKeyErrorsNameTheirLineAlsoThroughExtends) {
  // The line of a bad circuit value, counted in the file itself.
  const std::string path = variant("bad_gain.yaml", 12, {{"output_gain: 5 ", "output_gain: slow "}});
  const std::string text = io::read_file(path);
  const auto line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(text.find("output_gain: slow")), '\n');
  EXPECT_NE(
      error_of(path).find(fmt::format(":{}: key 'controller.inverse.output_gain': expected a number (got slow)", line)),
      std::string::npos)
      << error_of(path);
  // In an extending file, values and keys of that file keep their lines.
  (void)variant("good_base.yaml", 12);
  io::write_file_atomically(temp("ext_bad.yaml"),
                            "extends: good_base.yaml\nname: x\ncontroller:\n  forward: {outptu_gain: 3}\n");
  EXPECT_NE(error_of(temp("ext_bad.yaml")).find(":4: key 'controller.forward.outptu_gain': unknown key"),
            std::string::npos)
      << error_of(temp("ext_bad.yaml"));
}

TEST(ExperimentConfig, ExtendsMergesMapsInOrderAndReportsItsErrors) {
  const std::string base = variant("base.yaml", 12);
  io::write_file_atomically(temp("gain.yaml"), "controller: {inverse: {output_gain: 7}}\nrepetitions: 4\n");
  io::write_file_atomically(
      temp("child.yaml"),
      "extends: [base.yaml, gain.yaml]\nname: child\nrepetitions: 3\ncontroller: {architecture: II}\n");
  const ExperimentConfig x = load_experiment(temp("child.yaml"));
  EXPECT_EQ(x.name, "child");
  EXPECT_EQ(x.repetitions, 3);                                        // own key over both bases
  EXPECT_EQ(x.duration, 12.0);                                        // from base.yaml
  EXPECT_EQ(control::to_string(x.controller.architecture), "II");     // own key inside a merged map
  EXPECT_EQ(x.controller.inverse_circuit.joint[0].output_gain, 7.0);  // gain.yaml over base.yaml
  EXPECT_EQ(x.controller.inverse_circuit.at(0, 1).range_io.hi, 0.8);  // untouched keys of base.yaml stay
  EXPECT_NE(x.resolved_yaml.find("child.yaml (extending"), std::string::npos);
  // A reference of another type replaces the base's (its amplitude, frequency, ... are not carried
  // over, which would be unknown keys of a minimum-jerk reference); one of the same type merges.
  io::write_file_atomically(
      temp("jerk.yaml"),
      "extends: base.yaml\nreference: {type: minimum_jerk, start: [-1.0, 0.5], goal: [-0.6, 0.9], "
      "t0: 2, duration: 4}\n");
  const ExperimentConfig jerk = load_experiment(temp("jerk.yaml"));
  EXPECT_EQ(jerk.resolved_yaml.find("frequency"), std::string::npos) << jerk.resolved_yaml;
  EXPECT_NE(jerk.resolved_yaml.find("minimum_jerk"), std::string::npos);
  io::write_file_atomically(temp("slower.yaml"), "extends: base.yaml\nreference: {type: sinusoid, frequency: 0.1}\n");
  const ExperimentConfig slower = load_experiment(temp("slower.yaml"));
  EXPECT_NE(slower.resolved_yaml.find("amplitude"), std::string::npos) << slower.resolved_yaml;
  // Errors: a missing base names the extending file and line; a cycle is reported; a bad key in the
  // merged document names the files.
  io::write_file_atomically(temp("orphan.yaml"), "name: x\nextends: nowhere.yaml\n");
  EXPECT_NE(error_of(temp("orphan.yaml")).find("orphan.yaml:2: key 'extends': file not found"), std::string::npos)
      << error_of(temp("orphan.yaml"));
  io::write_file_atomically(temp("loop_a.yaml"), "extends: loop_b.yaml\n");
  io::write_file_atomically(temp("loop_b.yaml"), "extends: loop_a.yaml\n");
  EXPECT_NE(error_of(temp("loop_a.yaml")).find("'extends' forms a cycle"), std::string::npos)
      << error_of(temp("loop_a.yaml"));
  io::write_file_atomically(temp("typo.yaml"), "extends: base.yaml\ndurashun: 3\n");
  const std::string typo = error_of(temp("typo.yaml"));
  EXPECT_NE(typo.find("typo.yaml (extending "), std::string::npos) << typo;
  EXPECT_NE(typo.find("key 'durashun': unknown key"), std::string::npos) << typo;
}

TEST(ExperimentConfig, ErrorsNameTheKeyAndWhatWasExpected) {
  const auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  std::string e = error_of(variant("e1.yaml", 1, {{"name: arm2_IV", "name: x\nspeed: 3"}}));
  EXPECT_TRUE(has(e, "key 'speed': unknown key")) << e;
  e = error_of(variant("e2.yaml", 1, {{"m1: 1.0", "m1: heavy"}}));
  EXPECT_TRUE(has(e, "key 'plant.m1': expected a number (got heavy)")) << e;
  e = error_of(variant("e3.yaml", 1, {{"amplitude: [0.4, 0.5]", "amplitude: [0.4, 0.5, 0.6]"}}));
  EXPECT_TRUE(has(e, "key 'reference.amplitude': expected a number or a list of 2 numbers")) << e;
  e = error_of(variant("e4.yaml", 1, {{"architecture: IV", "architecture: V"}}));
  EXPECT_TRUE(has(e, "key 'controller.architecture': expected I, II, III or IV (got V)")) << e;
  e = error_of(variant("e5.yaml", 1, {{"kp: [2.9, 2.3]", "kp: [2.9]"}}));
  EXPECT_TRUE(has(e, "key 'controller.pid.kp': expected a number or a list of 2 numbers")) << e;
  e = error_of(variant("e6.yaml", 1, {{"output_gain: 5", "output_gain: [5, 5, 5]"}}));
  EXPECT_TRUE(has(e, "output_gain': expected one value or a list of 2 (one per joint)")) << e;
  e = error_of(
      variant("e7.yaml", 1,
              {{"type: two_link_arm", "type: two_link_arm\n  changes: [{time: 1, parameter: mass9, value: 1}]"}}));
  EXPECT_TRUE(has(e, "no parameter 'mass9'")) << e;
  e = error_of(variant("e8.yaml", 1,
                       {{"type: sinusoid", "type: table\n  file: missing.txt"},
                        {"  amplitude: [0.4, 0.5]\n  frequency: 0.25\n  offset: [-1.0, 0.5]\n", ""}}));
  EXPECT_TRUE(has(e, "key 'reference.file'") && has(e, "missing.txt: cannot open")) << e;
  e = error_of(variant("e9.yaml", 1, {{"name: arm2_IV", "name: x\nactuators: {time_constant: -0.1}"}}));
  EXPECT_TRUE(has(e, "key 'actuators.time_constant'")) << e;
  EXPECT_TRUE(has(error_of(temp("does_not_exist.yaml")), "cannot open"));
}

TEST(ExperimentConfig, SizesOutOfRangeAreRefusedAtTheirKey) {
  // period 1e-9 once overflowed the period count (a crash); .inf and 1e300 ran 0 ticks "successfully".
  const auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  std::string e = error_of(variant("s1.yaml", 1, {{"period: 4", "period: 1e-9"}}));
  EXPECT_TRUE(has(e, "key 'period': gives 1e+09 MAE periods over the duration (at most 1e+06)")) << e;
  e = error_of(variant("s2.yaml", 1, {{"duration: 1.000000", "duration: .inf"}}));
  EXPECT_TRUE(has(e, "key 'duration': must be > 0 and at most 1e+09 s")) << e;
  e = error_of(variant("s3.yaml", 1, {{"duration: 1.000000", "duration: 1e300"}}));
  EXPECT_TRUE(has(e, "key 'duration': must be > 0 and at most 1e+09 s")) << e;
  e = error_of(variant("s4.yaml", 1, {{"dt: 0.02", "dt: 1e-13"}}));
  EXPECT_TRUE(has(e, "key 'dt': gives 1e+13 ticks over the duration (at most 1e+12)")) << e;
  e = error_of(variant("s5.yaml", 1, {{"repetitions: 10", "repetitions: 50000000"}}));
  EXPECT_TRUE(has(e, "key 'repetitions': must be in [1, 100000]")) << e;
  e = error_of(variant("s6.yaml", 1, {{"period: 4", "period: .nan"}}));
  EXPECT_TRUE(has(e, "key 'period': must be finite and > 0")) << e;
  e = error_of(variant(
      "s13.yaml", 1, {{"type: two_link_arm", "type: two_link_arm\n  changes: [{time: 1, parameter: m1, value: -1}]"}}));
  EXPECT_TRUE(has(e, "the change of 'm1' to -1 at t = 1 s: plant.m1 must be finite and > 0 (got -1)")) << e;
  e = error_of(variant("s12.yaml", 1, {{"window: 10", "window: 1000000000"}}));
  EXPECT_TRUE(has(e,
                  "key 'controller.pid.window': must be an integer in [2, 100000] (1e+09 samples for 2 joints "
                  "would need 1.6e+04 MB)"))
      << e;
  // Seeds: 0 ... 2^64-1 exactly; -1 wrapped to 2^64-1 and larger values were clamped.
  e = error_of(variant("s8.yaml", 1, {{"seed: 1", "seed: -1"}}));
  EXPECT_TRUE(has(e, "key 'seed': expected a seed: an integer in [0, 18446744073709551615] (got -1)")) << e;
  e = error_of(variant("s9.yaml", 1, {{"seed: 1", "seed: 18446744073709551616"}}));
  EXPECT_TRUE(has(e, "key 'seed': expected a seed")) << e;
  e = error_of(variant("s10.yaml", 1, {{"seed: 1", "seed: 1e3"}}));
  EXPECT_TRUE(has(e, "key 'seed': expected a seed")) << e;
  EXPECT_EQ(experiments::load_experiment(variant("s11.yaml", 1, {{"seed: 1", "seed: 18446744073709551615"}})).seed,
            UINT64_MAX);
  experiments::ExperimentConfig x = experiments::load_experiment(variant("s7.yaml", 1, {}));
  experiments::RunOptions o;
  o.repetitions = 200000;  // --reps beyond the limit
  EXPECT_THROW((void)experiments::run_experiment(x, temp("s7_out"), o), std::invalid_argument);
}

/// A joint chain of `joints` joints, one value for every joint, with `extra` appended.
std::string chain(const std::string& name, int joints, const std::string& architecture, const std::string& extra) {
  const std::string path = temp(name);
  io::write_file_atomically(
      path, fmt::format("duration: 1\ndt: 0.02\nplant: {{type: joint_chain, joints: {}, inertia: 0.1, load: 0.5}}\n"
                        "reference: {{type: sinusoid, amplitude: 0.3, frequency: 0.25}}\n"
                        "controller:\n  architecture: {}\n  mode: thesis\n  pid: {{kp: 2, ki: 1, kd: 0.01}}\n{}",
                        joints, architecture, extra));
  return path;
}

TEST(ExperimentConfig, MemoryIsEstimatedBeforeAllocatingAndRefusedAtTheKeyToBlame) {
  const auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  // Small ones load; their estimate is the sum of the parts (memory_estimate.hpp).
  const ExperimentConfig small = load_experiment(chain("m0.yaml", 3, "IV", ""));
  double total = 0.0;
  for (const MemoryPart& p : repetition_memory(small)) total += p.bytes;
  EXPECT_GT(total, learning::Lwpr::preallocated_bytes(small.controller.inverse_circuit.lwpr));
  EXPECT_LT(total, 1e8);
  // 300 joints: each circuit's LWPR sees 600 inputs; 64 fields × 300 outputs × (4 · 600²) doubles.
  std::string e = error_of(chain("m1.yaml", 300, "IV", ""));
  EXPECT_TRUE(has(e, "m1.yaml:6: key 'controller.inverse': the experiment would need ")) << e;
  EXPECT_TRUE(has(e, "GB per repetition (an LWPR granular layer of 600 inputs × 300 outputs × 64 receptive fields"))
      << e;
  EXPECT_FALSE(has(e, "(got")) << "a whole section is not repeated: " << e;
  // Without circuits, a long delay line of many joints is what is too large.
  e = error_of(chain("m2.yaml", 300, "I", "sensors: {delay: 1000000}\n"));
  EXPECT_TRUE(has(e,
                  "m2.yaml:9: key 'sensors.delay': the experiment would need 4.81 GB per repetition (a delay line "
                  "of 1000001 ticks × 600 signals: 4.8 GB); at most 4 GB"))
      << e;
  // Results: repetitions × joints × periods.
  e = error_of(chain("m3.yaml", 3, "I", "repetitions: 100000\nperiod: 0.0001\n"));
  EXPECT_TRUE(has(e,
                  "m3.yaml:9: key 'repetitions': 100000 repetitions of 3 joints × 10000 MAE periods would keep "
                  "48 GB of results; at most 2 GB"))
      << e;
}

TEST(OutputManifest, OnlyPlainListedFilesAreRemovedAndABadManifestStopsEverything) {
  const std::string dir = temp("manifest");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/sub");
  for (const char* f : {"a.csv", "b.csv", "mine.txt"}) io::write_file_atomically(dir + "/" + f, "x");
  write_output_manifest(dir, {"a.csv", "b.csv", "gone.csv"});
  EXPECT_EQ(read_output_manifest(dir), (std::vector<std::string>{"a.csv", "b.csv", "gone.csv"}));
  remove_listed_outputs(dir);
  EXPECT_FALSE(std::filesystem::exists(dir + "/a.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/b.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/mine.txt"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/manifest.json"));
  EXPECT_THROW(write_output_manifest(dir, {"../x"}), std::invalid_argument);
  // A listed directory is not removed, and says so.
  write_output_manifest(dir, {"sub"});
  EXPECT_THROW(remove_listed_outputs(dir), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_directory(dir + "/sub"));
  io::write_file_atomically(dir + "/manifest.json", R"({"written_by": "someone", "files": ["mine.txt"]})");
  EXPECT_THROW(remove_listed_outputs(dir), std::runtime_error);
  EXPECT_TRUE(std::filesystem::exists(dir + "/mine.txt"));
}

TEST(ExperimentConfig, DuplicateKeysSecondDocumentsAndNonTextAreErrors) {
  const auto has = [](const std::string& msg, const std::string& part) { return msg.find(part) != std::string::npos; };
  // yaml-cpp keeps one of two equal keys silently; a second document was ignored.
  std::string e = error_of(variant("d1.yaml", 1, {{"gravity: 9.81", "gravity: 9.81\n  m1: 2.0"}}));
  EXPECT_TRUE(has(e, "d1.yaml:") && has(e, "key 'plant.m1': appears twice in the same map")) << e;
  e = error_of(variant("d2.yaml", 1, {{"seed: 1", "seed: 1\n---\nseed: 2"}}));
  EXPECT_TRUE(has(e, "a second YAML document")) << e;
  io::write_file_atomically(temp("nul.yaml"), std::string("name: x\0\n", 9));
  e = error_of(temp("nul.yaml"));
  EXPECT_TRUE(has(e, "nul.yaml: a NUL byte at offset 7: not a text file")) << e;
  std::filesystem::create_directories(temp("a_folder.yaml"));
  e = error_of(temp("a_folder.yaml"));
  EXPECT_TRUE(has(e, "a_folder.yaml: not a regular file")) << e;
  e = error_of("/dev/zero");
  EXPECT_TRUE(has(e, "/dev/zero: not a regular file")) << e;
  io::write_file_atomically(temp("huge.yaml"), "name: x\n" + std::string(17u << 20, '#'));
  e = error_of(temp("huge.yaml"));
  EXPECT_TRUE(has(e, "configuration files are limited to 16 MiB")) << e;
}

TEST(ExperimentConfig, MujocoPlantRunsFromAnExperimentFile) {
  io::write_file_atomically(temp("pendulum.xml"), R"(<mujoco><option timestep="0.001" integrator="RK4"/><worldbody>
    <body name="link"><joint name="swing" type="hinge" axis="0 1 0" damping="0.05" armature="0.05"/>
    <geom type="sphere" size="0.01" pos="0 0 -0.5" mass="1"/></body></worldbody></mujoco>)");
  const std::string yaml = R"(name: mujoco_pendulum
duration: 8
repetitions: 1
plant: {type: mujoco, model: pendulum.xml, joints: [swing], effort_limit: [5]}
reference: {type: sinusoid, amplitude: [0.3], frequency: 0.25}
controller:
  architecture: I
  pid: {kp: [2.9], ki: [1.94], kd: [0.005]}
)";
  io::write_file_atomically(temp("mujoco.yaml"), yaml);
  const ExperimentConfig x = load_experiment(temp("mujoco.yaml"));
  EXPECT_EQ(x.joints, 1);
  const ExperimentResult r = run_experiment(x, temp("mujoco_out"));
  ASSERT_TRUE(r.repetitions[0].completed) << r.repetitions[0].message;
  EXPECT_GT(r.repetitions[0].mae[0][1], 0.0);
  EXPECT_LT(r.repetitions[0].mae[0][1], 0.3);  // the PID tracks, badly but boundedly
  std::string bad = yaml;
  bad.replace(bad.find("[swing]"), 7, "[elbow]");
  io::write_file_atomically(temp("mujoco_bad.yaml"), bad);
  EXPECT_NE(error_of(temp("mujoco_bad.yaml")).find("no joint named 'elbow'"), std::string::npos)
      << error_of(temp("mujoco_bad.yaml"));
  // A control period of 2.5 physics steps would run the plant's clock apart from the controller's.
  io::write_file_atomically(temp("mujoco_dt.yaml"), yaml + "dt: 0.0025\n");
  const std::string e = error_of(temp("mujoco_dt.yaml"));
  EXPECT_NE(e.find("mujoco_dt.yaml:9: key 'dt': must be a whole multiple of the plant's physics step 0.001 s"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("0.0025 s is 2.5 steps"), std::string::npos) << e;
  io::write_file_atomically(temp("mujoco_dt.yaml"), yaml + "dt: 0.003\n");  // 3 steps: accepted
  EXPECT_EQ(load_experiment(temp("mujoco_dt.yaml")).dt, 0.003);
}

TEST(ExperimentConfig, AMujocoModelsActuatorsGiveTheEffortLimitsTheControllerScalesBy) {
  // models/scara_lift.xml: a 60 N motor on the lift, a 4 N·m motor with gear 2 on the shoulder, a servo
  // with forcerange ±3 on the elbow; the file sets no effort_limit.
  const ExperimentConfig x = load_experiment(kExamples + "mujoco_scara_lift.yaml");
  EXPECT_EQ(x.effort_limit, Eigen::Vector3d(60.0, 8.0, 3.0));
  ASSERT_TRUE(x.controller.automatic.has_value());
  EXPECT_EQ(x.controller.automatic->effort_limit, Eigen::Vector3d(60.0, 8.0, 3.0));
}

TEST(Runner, SameFileAndSeedGiveTheSameSummaryExceptWallTime) {
  const ExperimentConfig x = load_experiment(
      variant("det.yaml", 12, {{"learn_start: 20", "learn_start: 2"}, {"correct_start: 28", "correct_start: 4"}}));
  RunOptions o;
  o.repetitions = 3;
  o.jobs = 2;
  const ExperimentResult a = run_experiment(x, temp("det_a"), o);
  o.jobs = 1;
  const ExperimentResult b = run_experiment(x, temp("det_b"), o);
  nlohmann::json ja = nlohmann::json::parse(summary_json(x, a)), jb = nlohmann::json::parse(summary_json(x, b));
  for (auto* j : {&ja, &jb}) {
    j->erase("wall_s");
    j->erase("realtime_factor");
    j->erase("jobs");
    for (auto& rep : (*j)["repetitions"]) {  // timings of each repetition
      rep.erase("wall_s");
      rep.erase("realtime_factor");
    }
  }
  EXPECT_EQ(ja, jb);
  EXPECT_EQ(io::read_file(temp("det_a") + "/run_2.csv"), io::read_file(temp("det_b") + "/run_2.csv"));
  // Different repetitions differ (initial state and noise are seeded per repetition).
  EXPECT_NE(ja["mae"][0][2][0], ja["mae"][0][2][1]);
  EXPECT_EQ(ja["periods"].size(), 3u);
  EXPECT_EQ(ja["receptive_fields"]["inverse"].size(), 3u);
}

TEST(Runner, TheMujocoIcubTaskIsBitForBitReproducibleAcrossThreadCounts) {
  // 8 s of the shipped Appendix-C task with the ball (dropped at 5 s), 3 repetitions, on 2 threads
  // and on 1: the same seeds give the same MAE and the same per-tick logs; repetitions differ.
  ExperimentConfig x = load_experiment(kExamples + "icub/appendix_c/archIV_caseB.yaml");
  x.duration = 8.0;
  RunOptions o;
  o.repetitions = 3;
  o.jobs = 2;
  const ExperimentResult a = run_experiment(x, temp("icub_det_a"), o);
  o.jobs = 1;
  const ExperimentResult b = run_experiment(x, temp("icub_det_b"), o);
  ASSERT_EQ(a.repetitions.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(a.repetitions[i].completed);
    EXPECT_EQ(a.repetitions[i].mae, b.repetitions[i].mae);
    EXPECT_EQ(a.repetitions[i].plant_signals, b.repetitions[i].plant_signals);
    EXPECT_EQ(io::read_file(temp("icub_det_a") + "/run_" + std::to_string(i) + ".csv"),
              io::read_file(temp("icub_det_b") + "/run_" + std::to_string(i) + ".csv"));
  }
  EXPECT_NE(a.repetitions[0].mae[1][1], a.repetitions[1].mae[1][1]);
  EXPECT_EQ(a.repetitions[0].plant_signals.back().first, "ball_drops");
  EXPECT_GE(a.repetitions[0].plant_signals.back().second, 1.0);
}

TEST(Runner, ADivergingRepetitionStopsWithAMessage) {
  // Gains of the wrong sign drive the arm away; the limit |q| ≤ 3 rad stops each repetition.
  const ExperimentConfig x = load_experiment(variant("div.yaml", 20,
                                                     {{"kp: [2.9, 2.3]", "kp: [0, 0]"},
                                                      {"seed: 1", "seed: 1\ndivergence_limit: 3"},
                                                      {"ki: [1.94, 1.9]", "ki: [0, 0]"},
                                                      {"q0: [-1.0, 0.5]", "q0: [1.4, 0.5]"},
                                                      {"gravity: 9.81", "gravity: 200"}}));
  RunOptions o;
  o.repetitions = 2;
  const ExperimentResult r = run_experiment(x, temp("div"), o);
  for (const auto& rep : r.repetitions) {
    EXPECT_TRUE(rep.diverged);
    EXPECT_FALSE(rep.completed);
    EXPECT_NE(rep.message.find("diverged at t ="), std::string::npos) << rep.message;
  }
  const nlohmann::json j = nlohmann::json::parse(io::read_file(temp("div") + "/summary.json"));
  EXPECT_TRUE(j["repetitions"][0]["diverged"].get<bool>());
  EXPECT_EQ(j["mae"][0][0].size(), 0u) << "diverged repetitions are not averaged";
}

TEST(Runner, GranularGrowthBeyondTheCapacityIsCountedInTheSummary) {
  // Room for one receptive field per output: the inverse circuit's LWPR must grow once learning starts
  // (20 s); with the default capacity the same 24 s need no growth.
  const ExperimentConfig tight = load_experiment(
      variant("grow.yaml", 24, {{"    output_gain: 5       # N·m", "    output_gain: 5\n    lwpr: {capacity: 1}"}}));
  const ExperimentConfig roomy = load_experiment(variant("no_grow.yaml", 24));
  RunOptions o;
  o.repetitions = 1;
  o.write_csv = false;
  const ExperimentResult grew = run_experiment(tight, temp("grow"), o);
  const ExperimentResult fits = run_experiment(roomy, temp("no_grow"), o);
  ASSERT_TRUE(grew.repetitions[0].completed);
  EXPECT_GT(grew.repetitions[0].granular_growths, 0);
  EXPECT_GE(grew.repetitions[0].first_growth_s, 20.0);  // nothing learns before learn_start
  EXPECT_LT(grew.repetitions[0].first_growth_s, 24.0);
  EXPECT_EQ(fits.repetitions[0].granular_growths, 0);
  const nlohmann::json a = nlohmann::json::parse(io::read_file(temp("grow") + "/summary.json"));
  const nlohmann::json b = nlohmann::json::parse(io::read_file(temp("no_grow") + "/summary.json"));
  EXPECT_EQ(a["repetitions"][0]["granular_growths"].get<int>(), grew.repetitions[0].granular_growths);
  EXPECT_DOUBLE_EQ(a["repetitions"][0]["first_growth_s"].get<double>(), grew.repetitions[0].first_growth_s);
  EXPECT_EQ(b["repetitions"][0]["granular_growths"].get<int>(), 0);
  EXPECT_TRUE(b["repetitions"][0]["first_growth_s"].is_null());
}

TEST(Runner, StopAboveEndsARepetitionWhenAPeriodsSummedMaeExceedsItsLimit) {
  // 12 s in periods of 4 s. A free run gives the per-period sums; a limit just below the sum of
  // period 1 (and none for period 0) stops the repetition when period 1 ends: period 2 is NaN,
  // periods 0 and 1 equal the free run's, and nothing is reported as interrupted or diverged.
  const ExperimentConfig x = load_experiment(variant("stop_above.yaml", 12));
  RunOptions o;
  o.repetitions = 1;
  o.write_csv = false;
  const ExperimentResult free_run = run_experiment(x, temp("stop_free"), o);
  ASSERT_EQ(free_run.periods.size(), 3u);
  const auto& m = free_run.repetitions[0].mae;
  const double sum1 = m[0][1] + m[1][1];
  o.stop_above = {std::numeric_limits<double>::infinity(), std::nextafter(sum1, 0.0)};
  const ExperimentResult stopped = run_experiment(x, temp("stop_above"), o);
  const RepetitionResult& r = stopped.repetitions[0];
  EXPECT_TRUE(r.stopped_early);
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.diverged);
  EXPECT_FALSE(stopped.interrupted);
  EXPECT_NE(r.message.find("stopped early at t = 8.00 s: the MAE of period 1"), std::string::npos) << r.message;
  for (int n = 0; n < 2; ++n) {
    EXPECT_EQ(r.mae[n][0], m[n][0]);
    EXPECT_EQ(r.mae[n][1], m[n][1]);
    EXPECT_TRUE(std::isnan(r.mae[n][2]));
  }
  // The limit exactly at the sum does not stop it (strictly above), nor does an inf.
  o.stop_above = {std::numeric_limits<double>::infinity(), sum1};
  EXPECT_TRUE(run_experiment(x, temp("stop_at"), o).repetitions[0].completed);
  const nlohmann::json j = nlohmann::json::parse(io::read_file(temp("stop_above") + "/summary.json"));
  EXPECT_TRUE(j["repetitions"][0]["stopped_early"].get<bool>());
}

TEST(Runner, TheCorrectionEffortAndTheAppliedTorqueChangePerPeriodAreTheMeansOfTheLoggedColumns) {
  // Architecture IV correcting from 4 s: mean |Δτ_c| per 4-s period equals the mean of the logged
  // dtau_c column over that period's rows; period 0 (before the corrections) is exactly 0.
  const ExperimentConfig x = load_experiment(
      variant("effort.yaml", 12, {{"learn_start: 20", "learn_start: 2"}, {"correct_start: 28", "correct_start: 4"}}));
  RunOptions o;
  o.repetitions = 1;
  const ExperimentResult r = run_experiment(x, temp("effort"), o);
  const auto& d = r.repetitions[0].dtau_c;
  ASSERT_EQ(d.size(), 2u);
  const io::CsvTable csv = io::read_csv_table(temp("effort") + "/run_0.csv");
  const int time = csv.column("time");
  for (int n = 0; n < 2; ++n) {
    const int col = csv.column(fmt::format("dtau_c_{}", n + 1));
    for (int p = 0; p < 3; ++p) {
      double sum = 0.0;
      int count = 0;
      for (Eigen::Index i = 0; i < csv.data.rows(); ++i) {
        const double t = csv.data(i, time);
        if (t >= 4.0 * p - 1e-9 && t < 4.0 * (p + 1) - 1e-9) sum += std::abs(csv.data(i, col)), ++count;
      }
      ASSERT_EQ(count, 200);
      // the CSV prints 9 significant digits
      EXPECT_NEAR(d[n][p], sum / count, 1e-8 * (1.0 + sum / count)) << "joint " << n << " period " << p;
    }
    EXPECT_EQ(d[n][0], 0.0);
    EXPECT_GT(d[n][2], 0.0);
  }
  const nlohmann::json j = nlohmann::json::parse(io::read_file(temp("effort") + "/summary.json"));
  EXPECT_EQ(j["dtau_c_mean"][1][2].get<double>(), d[1][2]);
  // The applied torque's change per tick: with no actuator lag and no effort limit (this file has none)
  // the motors apply τ_tot, so it is the mean |τ_tot(k) − τ_tot(k−1)| of the logged rows, 0 on the first.
  ASSERT_EQ(x.effort_limit.size(), 0);
  const auto& u = r.repetitions[0].torque_change;
  for (int n = 0; n < 2; ++n) {
    const int col = csv.column(fmt::format("tau_tot_{}", n + 1));
    for (int p = 0; p < 3; ++p) {
      double sum = 0.0;
      for (Eigen::Index i = 200 * p; i < 200 * (p + 1); ++i)
        if (i > 0) sum += std::abs(csv.data(i, col) - csv.data(i - 1, col));
      EXPECT_NEAR(u[n][p], sum / 200, 1e-7 * (1.0 + std::abs(csv.data(0, col)))) << "joint " << n << " period " << p;
    }
    EXPECT_GT(u[n][0], 0.0);  // the PID's own command moves from the start
  }
  EXPECT_EQ(j["torque_change_mean"][0][1].get<double>(), u[0][1]);
}

TEST(Runner, AStopWithManyPendingRepetitionsNeitherRunsNorReportsThem) {
  // Ctrl-C at --reps 1000000 took 49 s and reported every unstarted repetition as done.
  const experiments::ExperimentConfig x = experiments::load_experiment(variant("many.yaml", 1));
  std::atomic<bool> stop{true};
  experiments::RunOptions o;
  o.repetitions = 100000;
  o.jobs = 2;
  o.stop = &stop;
  int progress_calls = 0;
  o.progress = [&](int, int) { ++progress_calls; };
  const auto t0 = std::chrono::steady_clock::now();
  const experiments::ExperimentResult r = experiments::run_experiment(x, temp("many_out"), o);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.repetitions.empty());
  EXPECT_EQ(progress_calls, 0);
  const std::string summary = io::read_file(temp("many_out") + "/summary.json");
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary.substr(0, 200);
}

TEST(Runner, AnInterruptedRunKeepsOnlyCompleteFiles) {
  const ExperimentConfig x = load_experiment(variant("stop.yaml", 5));
  std::atomic<bool> stop{true};  // stopped before any repetition could finish
  RunOptions o;
  o.repetitions = 2;
  o.stop = &stop;
  const ExperimentResult r = run_experiment(x, temp("stop"), o);
  EXPECT_TRUE(r.interrupted);
  EXPECT_FALSE(std::filesystem::exists(temp("stop") + "/run_0.csv"));
  const nlohmann::json j = nlohmann::json::parse(io::read_file(temp("stop") + "/summary.json"));
  EXPECT_TRUE(j["interrupted"].get<bool>());
}

}  // namespace
}  // namespace mcnn::experiments

namespace mcnn::experiments {
namespace {

/// summary.json without the timings.
nlohmann::json summary_without_timings(const std::string& folder) {
  nlohmann::json j = nlohmann::json::parse(io::read_file(folder + "/summary.json"));
  j.erase("wall_s");
  j.erase("realtime_factor");
  for (auto& rep : j["repetitions"]) {
    rep.erase("wall_s");
    rep.erase("realtime_factor");
  }
  return j;
}

std::vector<std::string> lines(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream in(io::read_file(path));
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

/// Runs `file` straight through, and again paused at `until` with checkpoints and resumed: the
/// resumed CSV rows and summary must equal the straight run's.
void expect_resume_is_exact(const std::string& file, const std::string& tag, double until) {
  const ExperimentConfig x = load_experiment(file);
  RunOptions o;
  o.repetitions = 2;
  const ExperimentResult straight = run_experiment(x, temp(tag + "_straight"), o);
  ASSERT_TRUE(straight.repetitions[1].completed) << straight.repetitions[1].message;
  RunOptions pause = o;
  pause.until = until;
  pause.save_state = temp(tag + "_ck/rep.state");
  const ExperimentResult paused = run_experiment(x, temp(tag + "_paused"), pause);
  EXPECT_FALSE(paused.repetitions[0].completed);
  EXPECT_NE(paused.repetitions[0].message.find("paused at t = "), std::string::npos) << paused.repetitions[0].message;
  EXPECT_TRUE(std::filesystem::exists(temp(tag + "_ck/rep.1.state")));
  RunOptions resume = o;
  resume.resume = pause.save_state;
  const ExperimentResult resumed = run_experiment(x, temp(tag + "_resumed"), resume);
  ASSERT_TRUE(resumed.repetitions[1].completed) << resumed.repetitions[1].message;
  EXPECT_EQ(summary_without_timings(temp(tag + "_resumed")), summary_without_timings(temp(tag + "_straight")));
  for (int i = 0; i < 2; ++i) {
    const auto a = lines(temp(tag + "_straight") + fmt::format("/run_{}.csv", i));
    const auto b = lines(temp(tag + "_resumed") + fmt::format("/run_{}.csv", i));
    ASSERT_GT(b.size(), 10u);
    ASSERT_LT(b.size(), a.size());
    EXPECT_EQ(a[0], b[0]) << "header";
    for (std::size_t r = 1; r < b.size(); ++r) ASSERT_EQ(a[a.size() - b.size() + r], b[r]) << tag << " row " << r;
  }
}

TEST(Checkpoints, AResumedTwoLinkArmRunEqualsTheUninterruptedOne) {
  // With sensor noise (its generator is part of the checkpoint), an actuator lag (its torque too) and
  // learning under way at 37 s.
  expect_resume_is_exact(
      variant("ck_arm.yaml", 60, {{"name: arm2_IV", "name: arm2_IV\nactuators: {time_constant: 0.05}"}}), "arm", 37.02);
}

TEST(Checkpoints, AResumedMujocoIcubRunWithTheBallEqualsTheUninterruptedOne) {
  // Case B: sensor noise, whose generator is part of the checkpoint.
  io::write_file_atomically(temp("ck_icub.yaml"),
                            "extends: " + kExamples + "icub/appendix_c/archIV_caseB.yaml\nduration: 32\n");
  expect_resume_is_exact(temp("ck_icub.yaml"), "icub", 24.5);  // the ball is on, learning since 20 s
}

TEST(Checkpoints, ACheckpointOfAnotherExperimentIsRefusedAndTheRepetitionFails) {
  const ExperimentConfig a = load_experiment(variant("ck_a.yaml", 20));
  RunOptions pause;
  pause.repetitions = 1;
  pause.until = 10;
  pause.save_state = temp("ck_other/a.state");
  (void)run_experiment(a, temp("ck_a_out"), pause);
  const ExperimentConfig b = load_experiment(variant("ck_b.yaml", 20, {{"output_gain: 5", "output_gain: 4"}}));
  RunOptions resume;
  resume.repetitions = 1;
  resume.resume = pause.save_state;
  const ExperimentResult r = run_experiment(b, temp("ck_b_out"), resume);
  EXPECT_TRUE(r.repetitions[0].failed);
  EXPECT_NE(r.repetitions[0].message.find("cannot resume from '" + temp("ck_other/a.0.state") + "'"), std::string::npos)
      << r.repetitions[0].message;
  EXPECT_EQ(repetition_state_path("x/ck.state", 3), "x/ck.3.state");
  EXPECT_EQ(repetition_state_path("ck", 0), "ck.0");
}

}  // namespace
}  // namespace mcnn::experiments
