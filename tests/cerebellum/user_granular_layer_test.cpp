// A user's granular layer (linear RLS, examples/cpp/rls_granular_layer.hpp) registered by name and used
// from circuit files, the controller and an experiment file end to end.
#include "cpp/rls_granular_layer.hpp"
#include "../test_temp.hpp"

#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/experiments/runner.hpp"
#include "mcnn/io/atomic_file.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

namespace mcnn::cerebellum {
namespace {

std::string temp(const std::string& name) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_user_granular_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(UserGranularLayer, RlsLearnsALinearMapExactlyThroughACircuitFile) {
  example::RlsGranularLayer::register_once();
  const CircuitParameters p = circuit_parameters_from_yaml(
      YAML::Load("joints: 2\nchannels: 2\ninputs: 3\ngranular: {type: rls, forgetting: 1.0, delta: 1.0e6}\n"),
      "c.yaml");
  EXPECT_EQ(p.granular, "rls");
  Circuit c(p);
  ASSERT_NE(c.granular_layer(), nullptr);
  EXPECT_EQ(c.granular_layer()->type(), "rls");
  EXPECT_EQ(c.granular_layer()->unit_name(), "features");
  // teach = A mf + b, noise-free: RLS with λ = 1 recovers it; x̂_pf then predicts it.
  Eigen::MatrixXd A(2, 3);
  A << 0.5, -1.0, 2.0, 0.25, 0.0, -0.75;
  const Eigen::Vector2d b(0.1, -0.2);
  Eigen::VectorXd mf(3), y(2);
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(2, 2);
  for (int t = 0; t < 200; ++t) {
    mf << std::sin(0.1 * t), std::cos(0.37 * t), std::sin(0.05 * t + 1.0);
    const Eigen::VectorXd teach = A * mf + b;
    ASSERT_TRUE(succeeded(c.tick(mf, teach, e, y)));
  }
  mf << 0.3, -0.4, 0.2;
  const Eigen::VectorXd teach = A * mf + b;
  ASSERT_TRUE(succeeded(c.tick(mf, teach, e, y)));
  EXPECT_NEAR(c.state().x_pf[0], teach[0], 1e-6);
  EXPECT_NEAR(c.state().x_pf[1], teach[1], 1e-6);
  EXPECT_EQ(c.state().units[0], 4);  // D + 1 weights per output
}

TEST(UserGranularLayer, BadNamesAndSettingsAreReportedAtTheirKey) {
  example::RlsGranularLayer::register_once();
  const auto error_of = [](const std::string& yaml) {
    try {
      (void)circuit_parameters_from_yaml(YAML::Load("joints: 1\nchannels: 2\ninputs: 2\n" + yaml), "c.yaml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(
      error_of("granular: {type: svm}\n"),
      "c.yaml:4: key 'granular.type': no granular layer of this name (known: external, lwpr, rff_rls, rls) (got svm)");
  EXPECT_EQ(error_of("granular: {type: rls, forgeting: 0.9}\n")
                .rfind("c.yaml:4: key 'granular': granular layer 'rls': unknown setting 'forgeting' (expected "
                       "forgetting, delta)",
                       0),
            0u);
  EXPECT_EQ(error_of("granular: {type: rls, forgetting: 2}\n")
                .rfind("c.yaml:4: key 'granular': rls: forgetting must be in (0, 1]", 0),
            0u);
  EXPECT_EQ(error_of("granular: {type: lwpr, w_gen: 2}\n"),
            "c.yaml:4: key 'granular.w_gen': must be in (0, 1) (got 2)");
  EXPECT_THROW(register_granular_layer("rls", "again", [](const CircuitParameters&) { return nullptr; }),
               std::invalid_argument);
  EXPECT_THROW(register_granular_layer("external", "", [](const CircuitParameters&) { return nullptr; }),
               std::invalid_argument);
}

TEST(UserGranularLayer, StateFilesRoundTripThroughTheLayersBytes) {
  example::RlsGranularLayer::register_once();
  CircuitParameters p = CircuitParameters::make(1, 2, 2);
  p.granular = "rls";
  Circuit a(p);
  Eigen::VectorXd mf(2), teach(1), y(1);
  Eigen::MatrixXd e = Eigen::MatrixXd::Constant(1, 2, 0.05);
  const auto drive = [&](Circuit& c, int from, int to) {
    for (int t = from; t < to; ++t) {
      mf << std::sin(0.1 * t), std::cos(0.2 * t);
      teach << 0.3 * mf[0] - 0.1;
      ASSERT_TRUE(succeeded(c.tick(mf, teach, e, y)));
    }
  };
  drive(a, 0, 100);
  Circuit b(p);
  b.load_state_bytes(a.state_bytes(), "memory");
  drive(a, 100, 200);
  drive(b, 100, 200);
  EXPECT_EQ(a.state().x_pf, b.state().x_pf);
  EXPECT_EQ(a.state().weight<IoDcnRule>(), b.state().weight<IoDcnRule>());
}

TEST(UserGranularLayer, AnExperimentFileRunsTheControllerWithIt) {
  example::RlsGranularLayer::register_once();
  const std::string dir = MCNN_SOURCE_DIR "/examples/";
  io::write_file_atomically(temp("rls.yaml"), "extends: " + dir + "arm2_IV_rls.yaml\nduration: 60\nrepetitions: 1\n");
  io::write_file_atomically(temp("pid.yaml"), "extends: " + dir + "arm2_I.yaml\nduration: 60\nrepetitions: 1\n");
  const experiments::ExperimentConfig x = experiments::load_experiment(temp("rls.yaml"));
  EXPECT_EQ(x.controller.inverse_circuit.granular, "rls");
  EXPECT_EQ(x.controller.forward_circuit.granular_settings, R"({"delta":100,"forgetting":0.999})");
  experiments::RunOptions o;
  o.write_csv = false;
  const experiments::ExperimentResult with_rls = experiments::run_experiment(x, temp("rls_out"), o);
  const experiments::ExperimentResult pid =
      experiments::run_experiment(experiments::load_experiment(temp("pid.yaml")), temp("pid_out"), o);
  ASSERT_TRUE(with_rls.repetitions[0].completed) << with_rls.repetitions[0].message;
  // The summary names the layer and its settings; IV with the RLS layer beats the PID alone.
  const nlohmann::json s = nlohmann::json::parse(io::read_file(temp("rls_out") + "/summary.json"));
  EXPECT_EQ(s["config"]["inverse_circuit"]["granular"], "rls");
  EXPECT_EQ(s["config"]["inverse_circuit"]["granular_settings"]["forgetting"], 0.999);
  const auto last = [](const experiments::ExperimentResult& r, int joint) {
    return r.repetitions[0].mae[joint].back();
  };
  EXPECT_LT(last(with_rls, 0) + last(with_rls, 1), 0.8 * (last(pid, 0) + last(pid, 1)));
}

}  // namespace
}  // namespace mcnn::cerebellum
