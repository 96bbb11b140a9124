// The four worked examples of docs/extending.md, compiled and run: a new plasticity rule, a new
// plant, a new granular layer and a new architecture.
#include "cpp/homeostatic_rule.hpp"
#include "../test_temp.hpp"
#include "cpp/rls_granular_layer.hpp"
#include "cpp/spring_plant.hpp"

#include "mcnn/cerebellum/microcircuit.hpp"
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/presets.hpp"
#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/experiments/runner.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/field_yaml.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

namespace {

using namespace mcnn;

std::string temp(const std::string& name) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_extending_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(Extending, AFifthPlasticityRuleJoinsTheRuleListWithItsTable) {
  using FiveRules = cerebellum::RuleList<cerebellum::PfPcRule, cerebellum::PcDcnRule, cerebellum::MfDcnRule,
                                         cerebellum::IoDcnRule, example::HomeostaticRule>;
  static_assert(FiveRules::size == 5);
  static_assert(FiveRules::index<example::HomeostaticRule>() == 4);
  std::vector<std::string> names, weights;
  FiveRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
    names.emplace_back(R::name);
    weights.emplace_back(R::weight);
  });
  EXPECT_EQ(names, (std::vector<std::string>{"pf_pc", "pc_dcn", "mf_dcn", "io_dcn", "homeostasis"}));
  EXPECT_EQ(weights.back(), "w_home");
  // Its parameters read from a file through its table, with bounds.
  FiveRules::Parameters rules;
  const io::YamlReader rd("rules.yaml");
  io::read_fields(rd, YAML::Load("rate: 0.01\nalpha: 1"), "plasticity.homeostasis.", std::get<4>(rules));
  EXPECT_EQ(std::get<example::HomeostaticRule>(rules).rate, 0.01);
  EXPECT_THROW(io::read_fields(rd, YAML::Load("rate: -1"), "plasticity.homeostasis.", std::get<4>(rules)),
               io::ConfigError);
  // Δw = −rate · w · |d|^α: w = 0.5, d = −0.4, α = 1 → −0.01 · 0.5 · 0.4 = −0.002.
  EXPECT_DOUBLE_EQ(std::get<4>(rules).delta(0.5, -0.4), -0.002);
}

TEST(Extending, ANewPlantRunsFromAnExperimentFile) {
  example::SpringPlant::register_once();
  const experiments::ExperimentConfig x = experiments::load_experiment(MCNN_SOURCE_DIR "/examples/spring_IV.yaml");
  EXPECT_EQ(x.joints, 1);
  experiments::RunOptions o;
  o.write_csv = false;
  const experiments::ExperimentResult iv = experiments::run_experiment(x, temp("spring_IV"), o);
  ASSERT_TRUE(iv.repetitions[0].completed) << iv.repetitions[0].message;
  experiments::ExperimentConfig pid = x;
  pid.controller.architecture = control::Architecture::feedback_only;
  const experiments::ExperimentResult i = experiments::run_experiment(pid, temp("spring_I"), o);
  // The cerebellar correction beats the weak PID on the user's plant, also after the stiffness change.
  EXPECT_LT(iv.repetitions[0].mae[0].back(), 0.7 * i.repetitions[0].mae[0].back());
  // Unknown keys of the new plant name their line and key.
  io::write_file_atomically(temp("bad_spring.yaml"), "extends: " MCNN_SOURCE_DIR
                                                     "/examples/spring_IV.yaml\n"
                                                     "plant: {type: spring, stifness: 3}\n");
  try {
    (void)experiments::load_experiment(temp("bad_spring.yaml"));
    FAIL() << "no error";
  } catch (const io::ConfigError& e) {
    EXPECT_EQ(e.key, "plant.stifness");
    EXPECT_EQ(e.line, 2);
  }
}

TEST(Extending, ANewGranularLayerIsSelectedByName) {
  example::RlsGranularLayer::register_once();
  control::ControllerParameters p = control::arm2_spec_setting(control::Architecture::tandem);
  p.inverse_circuit.granular = "rls";
  control::CerebellarController c(p, control::arm2_spec_reference());
  ASSERT_NE(c.inverse_circuit()->granular_layer(), nullptr);
  EXPECT_EQ(c.inverse_circuit()->granular_layer()->type(), "rls");
  EXPECT_EQ(c.forward_circuit()->granular_layer()->type(), "lwpr");
}

TEST(Extending, ANewArchitectureIsARowOfTheWiringTable) {
  // "Parallel": both circuits see the feedback error e_fb (the inverse circuit does not see the
  // forward circuit's correction, unlike IV); the PID acts on e_tot as in IV.
  using S = control::LoopSignal;
  control::ArchitectureWiring parallel = control::wiring(control::Architecture::tandem);
  parallel.circuit[1].errors = {S::epsilon, S::e_fb};
  control::ControllerParameters p = control::arm2_spec_setting(control::Architecture::tandem);
  p.custom_wiring = parallel;
  const auto final_mae = [](const control::ControllerParameters& params) {
    plants::TwoLinkArm arm(control::arm2_spec_plant());
    control::CerebellarController c(params, control::arm2_spec_reference());
    Eigen::VectorXd tau(2);
    double sum = 0.0;
    for (int k = 0; k < 5000; ++k) {
      EXPECT_TRUE(control::succeeded(c.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau)));
      arm.step(tau, 0.02);
      if (k >= 4800) sum += c.signals().epsilon.cwiseAbs().sum();
    }
    return sum / 200;
  };
  control::ControllerParameters iv = control::arm2_spec_setting(control::Architecture::tandem);
  control::ControllerParameters pid = control::arm2_spec_setting(control::Architecture::feedback_only);
  const double e_parallel = final_mae(p), e_iv = final_mae(iv), e_pid = final_mae(pid);
  EXPECT_NE(e_parallel, e_iv);         // the row changes the loop
  EXPECT_LT(e_parallel, 0.5 * e_pid);  // and it still corrects the weak PID
  // A wiring with two circuits in the same role is refused.
  control::ControllerParameters bad = p;
  bad.custom_wiring->circuit[1].role = control::CircuitRole::forward;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

}  // namespace
