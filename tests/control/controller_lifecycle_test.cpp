// The controller as a lifecycle block: reset, exact checkpoints, the period argument, failures that
// name their circuit, and the wiring table of the four architectures.
#include "mcnn/cerebellum/granular_layer_registry.hpp"
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/presets.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace mcnn::control {
namespace {

/// Runs architecture `a` on the 2-link arm for `ticks` ticks from tick `from` and returns every τ.
std::vector<Eigen::VectorXd> run(CerebellarController& c, plants::TwoLinkArm& arm, int from, int ticks) {
  std::vector<Eigen::VectorXd> out;
  Eigen::VectorXd tau(2);
  for (int k = from; k < from + ticks; ++k) {
    EXPECT_TRUE(succeeded(c.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau)));
    arm.step(tau, 0.02);
    out.push_back(tau);
  }
  return out;
}

ControllerParameters early(Architecture a) {
  ControllerParameters p = arm2_spec_setting(a);
  p.learn_start = 1.0;
  p.correct_start = 2.0;
  return p;
}

TEST(ControllerLifecycle, ARestoredCheckpointContinuesBitForBit) {
  for (const Architecture a :
       {Architecture::feedback_only, Architecture::inverse, Architecture::forward, Architecture::tandem}) {
    plants::TwoLinkArm arm(arm2_spec_plant());
    CerebellarController c(early(a), arm2_spec_reference());
    (void)run(c, arm, 0, 300);  // 6 s: learning and correcting
    const std::string checkpoint = c.save_state();
    const plants::TwoLinkArm arm_at_checkpoint = arm;
    const std::vector<Eigen::VectorXd> straight = run(c, arm, 300, 300);

    CerebellarController resumed(early(a), arm2_spec_reference());
    resumed.restore_state(checkpoint, "memory");
    plants::TwoLinkArm arm2 = arm_at_checkpoint;
    const std::vector<Eigen::VectorXd> again = run(resumed, arm2, 300, 300);
    ASSERT_EQ(straight.size(), again.size());
    for (std::size_t k = 0; k < straight.size(); ++k) ASSERT_EQ(straight[k], again[k]) << to_string(a) << " tick " << k;
    EXPECT_EQ(c.save_state(), resumed.save_state()) << to_string(a);
  }
}

TEST(ControllerLifecycle, RestoringKeepsTheAddressesOfTheSignalsAndWeights) {
  // Views of the state (e.g. numpy arrays without copies) stay valid across a restore.
  plants::TwoLinkArm arm(arm2_spec_plant());
  CerebellarController c(early(Architecture::tandem), arm2_spec_reference());
  (void)run(c, arm, 0, 200);
  const std::string checkpoint = c.save_state();
  const double* weights = c.inverse_circuit()->state().weight<cerebellum::IoDcnRule>().data();
  const double* x_dcn = c.forward_circuit()->state().x_dcn.data();
  const double* tau = c.signals().tau_tot.data();
  (void)run(c, arm, 200, 50);
  c.restore_state(checkpoint, "memory");
  EXPECT_EQ(c.inverse_circuit()->state().weight<cerebellum::IoDcnRule>().data(), weights);
  EXPECT_EQ(c.forward_circuit()->state().x_dcn.data(), x_dcn);
  EXPECT_EQ(c.signals().tau_tot.data(), tau);
  EXPECT_EQ(c.save_state(), checkpoint);
}

TEST(ControllerLifecycle, ResetStartsOverLikeAFreshController) {
  plants::TwoLinkArm arm(arm2_spec_plant()), arm_fresh(arm2_spec_plant());
  CerebellarController c(early(Architecture::tandem), arm2_spec_reference());
  (void)run(c, arm, 0, 400);
  EXPECT_GT(c.inverse_circuit()->state().weight<cerebellum::IoDcnRule>().cwiseAbs().maxCoeff(), 0.0);
  c.reset();
  arm.reset(0);
  CerebellarController fresh(early(Architecture::tandem), arm2_spec_reference());
  arm_fresh.reset(0);
  EXPECT_EQ(run(c, arm, 0, 300), run(fresh, arm_fresh, 0, 300));
}

TEST(ControllerLifecycle, ACheckpointOfAnotherConfigurationIsRefusedNamingTheDifference) {
  CerebellarController a(early(Architecture::tandem), arm2_spec_reference());
  ControllerParameters other = early(Architecture::tandem);
  other.inverse_circuit.joint[1].output_gain = 4.0;
  CerebellarController b(other, arm2_spec_reference());
  try {
    b.restore_state(a.save_state(), "ck.state");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot restore controller state 'ck.state'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("output_gain"), std::string::npos) << e.what();
  }
  std::string corrupt = a.save_state();
  corrupt[corrupt.size() / 2] ^= 1;
  EXPECT_THROW(a.restore_state(corrupt, "x"), std::runtime_error);
}

TEST(ControllerLifecycle, ThePeriodArgumentDrivesThePid) {
  // With period = dt the PID is the configured one; with 2·dt its derivative term halves and its
  // trapezoids double: the proportional part alone is unchanged.
  ControllerParameters p = early(Architecture::feedback_only);
  p.pid.kp.setZero();
  p.pid.ki.setZero();
  CerebellarController a(p, arm2_spec_reference()), b(p, arm2_spec_reference());
  const Eigen::Vector2d q(-1.0, 0.5), v(0.1, -0.2);
  Eigen::VectorXd ta(2), tb(2);
  ASSERT_TRUE(succeeded(a.update(0.0, 0.02, q, v, ta)));
  ASSERT_TRUE(succeeded(b.update(0.0, 0.04, q, v, tb)));
  EXPECT_NEAR(tb[0], 0.5 * ta[0], 1e-15);
  EXPECT_EQ(a.update(0.02, 0.0, q, v, ta), ControllerStatus::bad_period);
  EXPECT_EQ(a.update(0.02, std::nan(""), q, v, ta), ControllerStatus::bad_period);
}

/// A granular layer that refuses every tick.
class Refusing final : public cerebellum::GranularLayer {
 public:
  cerebellum::GranularStatus step(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                                  bool, Eigen::Ref<Eigen::VectorXd>) noexcept override {
    return cerebellum::GranularStatus::rejected;
  }
  int units(int) const override { return 0; }
  std::string_view type() const override { return "refusing"; }
  std::unique_ptr<GranularLayer> clone() const override { return std::make_unique<Refusing>(); }
  std::string save_bytes() const override { return ""; }
  void load_bytes(const std::string&, const std::string&) override {}
  void reset() override {}
};

TEST(ControllerLifecycle, AFailedTickNamesTheCircuitAndWhy) {
  if (!cerebellum::granular_layer_registered("refusing")) {
    cerebellum::register_granular_layer(
        "refusing", "test layer", [](const cerebellum::CircuitParameters&) { return std::make_unique<Refusing>(); });
  }
  ControllerParameters p = early(Architecture::tandem);
  p.inverse_circuit.granular = "refusing";
  CerebellarController c(p, arm2_spec_reference());
  Eigen::VectorXd tau = Eigen::VectorXd::Constant(2, 7.0);
  EXPECT_EQ(c.update(0.0, Eigen::Vector2d(-1.0, 0.5), Eigen::Vector2d::Zero(), tau),
            ControllerStatus::circuit_rejected);
  EXPECT_STREQ(c.failure().circuit, "inverse");
  EXPECT_EQ(c.failure().status, cerebellum::CircuitStatus::granular_rejected);
  EXPECT_EQ(tau, Eigen::VectorXd::Constant(2, 7.0)) << "τ unchanged on a rejection";
}

TEST(ControllerLifecycle, TheWiringTableIsTheThesisSchemes) {
  // docs/model.md §5: I has no circuit; II an inverse model on e_fb; III a forward model whose
  // correction enters the PID's error; IV the forward model first, then the inverse model on e_tot.
  EXPECT_EQ(wiring(Architecture::feedback_only).circuits, 0);
  EXPECT_EQ(wiring(Architecture::feedback_only).pid_error, LoopSignal::e_fb);
  const ArchitectureWiring& ii = wiring(Architecture::inverse);
  ASSERT_EQ(ii.circuits, 1);
  EXPECT_EQ(ii.circuit[0].role, CircuitRole::inverse);
  EXPECT_EQ(ii.circuit[0].errors[1], LoopSignal::e_fb);
  EXPECT_EQ(ii.circuit[0].teach, LoopSignal::tau_prev);
  EXPECT_EQ(ii.pid_error, LoopSignal::e_fb);
  const ArchitectureWiring& iv = wiring(Architecture::tandem);
  ASSERT_EQ(iv.circuits, 2);
  EXPECT_EQ(iv.circuit[0].role, CircuitRole::forward);
  EXPECT_EQ(iv.circuit[0].mossy[1], LoopSignal::tau_prev);
  EXPECT_EQ(iv.circuit[0].teach, LoopSignal::qdot);
  EXPECT_EQ(iv.circuit[0].output, LoopSignal::dqdot_c);
  EXPECT_EQ(iv.circuit[1].errors[1], LoopSignal::e_tot);
  EXPECT_EQ(iv.circuit[1].output, LoopSignal::dtau_c);
  EXPECT_EQ(iv.pid_error, LoopSignal::e_tot);
  EXPECT_TRUE(uses_forward(Architecture::forward));
  EXPECT_FALSE(uses_inverse(Architecture::forward));
}

}  // namespace
}  // namespace mcnn::control
