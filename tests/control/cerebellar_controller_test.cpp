// Signal wiring of architectures I–IV (docs/model.md §5), learning and correction start times.
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/presets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

namespace mcnn::control {
namespace {

/// docs/model.md §7's 2-link-arm setting, learning and correcting from the first tick.
ControllerParameters two_joint(Architecture a) {
  ControllerParameters p = arm2_spec_setting(a);
  p.learn_start = 0.0;
  p.correct_start = 0.0;
  return p;
}

std::shared_ptr<const Planner> sine() {
  return std::make_shared<SinusoidPlanner>(Eigen::Vector2d(0.4, 0.5), 0.25, Eigen::Vector2d::Zero(),
                                           Eigen::Vector2d(-1.0, 0.5));
}

/// Drives the controller with a fake measurement that lags the reference; returns the last τ.
Eigen::VectorXd drive(CerebellarController& c, int ticks, double t0 = 0.0) {
  Eigen::VectorXd tau(2), qr(2), vr(2);
  for (int k = 0; k < ticks; ++k) {
    const double t = t0 + 0.02 * k;
    sine()->sample(t - 0.1, qr, vr);
    EXPECT_TRUE(succeeded(c.update(t, qr, 0.9 * vr, tau)));
  }
  return tau;
}

TEST(CerebellarController, ArchitectureIIsThePidOnTheVelocityError) {
  CerebellarController c(two_joint(Architecture::feedback_only), sine());
  EXPECT_EQ(c.inverse_circuit(), nullptr);
  EXPECT_EQ(c.forward_circuit(), nullptr);
  Pid reference(two_joint(Architecture::feedback_only).pid);
  Eigen::VectorXd tau(2), expected(2), qr(2), vr(2);
  for (int k = 0; k < 50; ++k) {
    const double t = 0.02 * k;
    sine()->sample(t - 0.1, qr, vr);
    ASSERT_EQ(c.update(t, qr, 0.9 * vr, tau), ControllerStatus::ok);
    reference.step(c.signals().qdot_r - 0.9 * vr, expected);
    ASSERT_EQ(tau, expected) << k;
  }
}

TEST(CerebellarController, ArchitectureIIIChangesTheErrorNotTheTorque) {
  CerebellarController c(two_joint(Architecture::forward), sine());
  drive(c, 300);
  const ControllerSignals& s = c.signals();
  EXPECT_EQ(s.dtau_c.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(s.dqdot_c.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(s.e_tot, s.e_fb + s.dqdot_c);
  EXPECT_EQ(s.tau_tot, s.tau_fb);
  EXPECT_EQ(s.dqdot_c, c.forward_circuit()->state().output);
  // The forward circuit learns q̇ from [q̇_r, τ_tot(k−1)].
  EXPECT_EQ(c.forward_circuit()->state().ticks, 300);
}

TEST(CerebellarController, ArchitectureIVTicksTheForwardCircuitFirst) {
  CerebellarController c(two_joint(Architecture::tandem), sine());
  drive(c, 300);
  const ControllerSignals& s = c.signals();
  // The inverse circuit's velocity channel saw e_tot of this very tick, i.e. with this tick's Δq̇_c.
  const auto& inv = c.inverse_circuit()->state();
  const auto& range = c.parameters().inverse_circuit.at(0, 1).range_io;
  for (int n = 0; n < 2; ++n) EXPECT_DOUBLE_EQ(inv.io(n, 1), cerebellum::nsym(s.e_fb[n] + s.dqdot_c[n], range));
  EXPECT_GT(s.dqdot_c.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(s.tau_tot, s.tau_fb + s.dtau_c);
  EXPECT_EQ(s.dtau_c, inv.output);
}

TEST(CerebellarController, ArchitectureIIUsesTheFeedbackErrorForItsInverseCircuit) {
  CerebellarController c(two_joint(Architecture::inverse), sine());
  drive(c, 100);
  const ControllerSignals& s = c.signals();
  const auto& range = c.parameters().inverse_circuit.at(1, 1).range_io;
  EXPECT_DOUBLE_EQ(c.inverse_circuit()->state().io(1, 1), cerebellum::nsym(s.e_fb[1], range));
  EXPECT_EQ(s.e_tot, s.e_fb);
  EXPECT_EQ(s.tau_tot, s.tau_fb + s.dtau_c);
}

TEST(CerebellarController, NothingIsLearnedBeforeLearnStartAndNothingAppliedBeforeCorrectStart) {
  ControllerParameters p = two_joint(Architecture::tandem);
  p.learn_start = 2.0;
  p.correct_start = 4.0;
  CerebellarController c(p, sine());
  drive(c, 99);  // t < 2 s
  EXPECT_EQ(c.inverse_circuit()->state().weight<cerebellum::IoDcnRule>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(c.forward_circuit()->state().units.maxCoeff(), 0);
  EXPECT_FALSE(c.signals().learning);
  drive(c, 95, 2.0);  // 2 ≤ t < 4
  EXPECT_GT(c.inverse_circuit()->state().weight<cerebellum::IoDcnRule>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(c.signals().learning);
  EXPECT_FALSE(c.signals().correcting);
  EXPECT_EQ(c.signals().dtau_c.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(c.signals().tau_tot, c.signals().tau_fb);
  drive(c, 10, 4.0);
  EXPECT_TRUE(c.signals().correcting);
  EXPECT_EQ(c.signals().dtau_c, c.inverse_circuit()->state().output);
}

TEST(CerebellarController, RejectsBadMeasurementsAndConfigurations) {
  CerebellarController c(two_joint(Architecture::tandem), sine());
  Eigen::VectorXd tau = Eigen::VectorXd::Constant(2, 7.0), q(2), v(3);
  q << 0.0, std::nan("");
  EXPECT_EQ(c.update(0.0, q, Eigen::Vector2d::Zero(), tau), ControllerStatus::non_finite_measurement);
  EXPECT_EQ(c.update(0.0, Eigen::Vector2d::Zero(), v, tau), ControllerStatus::wrong_size);
  EXPECT_EQ(tau[0], 7.0);
  ControllerParameters bad = two_joint(Architecture::inverse);
  bad.inverse_circuit = cerebellum::CircuitParameters::make(2, 2, 3);
  EXPECT_THROW((void)CerebellarController(bad, sine()), std::invalid_argument);
  bad = two_joint(Architecture::feedback_only);
  bad.inverse_circuit = cerebellum::CircuitParameters::make(2, 2, 3);  // unused by I: accepted
  EXPECT_NO_THROW((void)CerebellarController(bad, sine()));
  EXPECT_EQ(architecture_from_string("III"), Architecture::forward);
  EXPECT_THROW((void)architecture_from_string("V"), std::invalid_argument);
}

}  // namespace
}  // namespace mcnn::control
