// The tuned position-PID baseline (docs/model.md §9.4): the rule's gains against the closed loop they
// are meant to place, the inertia read from a plant's inverse dynamics against the hand value, zero
// steady-state error under gravity, the anti-windup, checkpoints and bad settings.
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/inverse_model.hpp"
#include "mcnn/control/position_pid.hpp"
#include "mcnn/control/presets.hpp"
#include "mcnn/plants/pendulum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <memory>
#include <stdexcept>

namespace mcnn::control {
namespace {

TEST(PositionPid, TheRulePlacesATriplePoleAndSpendsThePhaseBudgetOnTheDeadTime) {
  PositionPidParameters p;
  p.phase_budget = 0.5;
  p.inertia = Eigen::Vector2d(2.0, 0.5);
  p.inertia_ratio = Eigen::Vector2d(1.0, 4.0);
  p.delay = 2;
  const double dt = 0.01;
  const PositionPidGains g = tune_position_pid(p, dt);
  const double tau_d = 3 * dt;  // two sensor ticks and one to actuation
  for (int n = 0; n < 2; ++n) {
    const double J = p.inertia[n], w = g.bandwidth[n];
    // J s³ + KD s² + KP s + KI and its first two derivatives vanish at s = −ω: a triple pole.
    const double s = -w;
    EXPECT_NEAR(J * s * s * s + g.kd[n] * s * s + g.kp[n] * s + g.ki[n], 0.0, 1e-9 * J * w * w * w);
    EXPECT_NEAR(3 * J * s * s + 2 * g.kd[n] * s + g.kp[n], 0.0, 1e-9 * J * w * w);
    EXPECT_NEAR(6 * J * s + 2 * g.kd[n], 0.0, 1e-9 * J * w);
    // At the lightest inertia J / r the open loop crosses over where the dead time costs the budget
    // (within the 3 % the high-frequency approximation of the crossover allows).
    const double light = J / p.inertia_ratio[n];
    const auto L = [&](double x) {
      const std::complex<double> jx(0.0, x);
      return std::abs((g.kd[n] * jx * jx + g.kp[n] * jx + g.ki[n]) / (light * jx * jx * jx));
    };
    double lo = w, hi = 100.0 * w;  // |L| falls monotonically here: bisect for |L| = 1
    for (int i = 0; i < 200; ++i) (L(0.5 * (lo + hi)) > 1.0 ? lo : hi) = 0.5 * (lo + hi);
    EXPECT_NEAR(lo * tau_d, p.phase_budget, 0.03 * p.phase_budget) << "joint " << n + 1;
  }
  EXPECT_NEAR(g.bandwidth[0] / g.bandwidth[1], 4.0, 1e-12) << "a 4× lighter pose: a 4× lower bandwidth";
}

TEST(PositionPid, BadInputsAreErrorsNamingThem) {
  PositionPidParameters p;
  EXPECT_THROW(tune_position_pid(p, 0.02), std::invalid_argument) << "no inertia";
  p.inertia = Eigen::Vector2d(1.0, -1.0);
  EXPECT_THROW(tune_position_pid(p, 0.02), std::invalid_argument);
  p.inertia = Eigen::Vector2d(1.0, 1.0);
  p.inertia_ratio = Eigen::Vector2d(1.0, 0.5);
  try {
    tune_position_pid(p, 0.02);
    ADD_FAILURE() << "a ratio below 1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inertia_ratio"), std::string::npos) << e.what();
  }
  ControllerParameters c = arm2_spec_setting(Architecture::feedback_only);
  c.position_pid = PositionPidParameters{};
  c.computed_torque = ComputedTorqueParameters{};
  EXPECT_THROW(c.validate(), std::invalid_argument) << "position PID and computed torque together";
}

/// A pendulum (m = 1 kg, l = 0.5 m, armature 0.05 kg·m²) under the position PID, its inertia read from
/// its inverse dynamics, following `reference`; with an effort limit when limit > 0.
struct PendulumLoop {
  plants::Pendulum plant;
  std::unique_ptr<CerebellarController> controller;
  PendulumLoop(std::shared_ptr<const Planner> reference, double q0, double limit)
      : plant([&] {
          plants::PendulumParameters p;
          p.mass = 1.0;
          p.length = 0.5;
          p.damping = 0.05;
          p.armature = 0.05;
          p.q0 = q0;
          return p;
        }()) {
    ControllerParameters c;
    c.architecture = Architecture::feedback_only;
    c.pid.kp = c.pid.ki = c.pid.kd = Eigen::VectorXd::Zero(1);
    c.pid.dt = 0.02;
    PositionPidParameters pp;
    const InverseModel model = [this](const auto& q, const auto& v, const auto& a, auto t) {
      return plant.inverse_dynamics(q, v, a, t);
    };
    pp.inertia = joint_inertia(model, plant.q());
    if (limit > 0.0) pp.effort_limit = Eigen::VectorXd::Constant(1, limit);
    c.position_pid = pp;
    controller = std::make_unique<CerebellarController>(c, std::move(reference));
  }
  /// Ticks from k0 to k1 − 1 (t = 0.02 k); returns the largest |ε| over the last `tail` ticks.
  double run(int k0, int k1, int tail, double limit) {
    Eigen::VectorXd tau(1);
    double worst = 0.0;
    for (int k = k0; k < k1; ++k) {
      EXPECT_EQ(controller->update(0.02 * k, plant.q(), plant.qdot(), tau), ControllerStatus::ok);
      if (limit > 0.0) tau = tau.cwiseMax(-limit).cwiseMin(limit);
      plant.step(tau, 0.02);
      if (k >= k1 - tail) worst = std::max(worst, std::abs(controller->signals().epsilon[0]));
    }
    return worst;
  }
};

std::shared_ptr<const Planner> hold(double q) {
  return std::make_shared<MinimumJerkPlanner>(Eigen::VectorXd::Constant(1, q), Eigen::VectorXd::Constant(1, q), 0.0,
                                              1.0);
}

TEST(PositionPid, TheInertiaComesFromTheInverseDynamicsAndTheIntegralRemovesTheGravityOffset) {
  PendulumLoop loop(hold(0.6), 0.6, 0.0);
  // m l² + armature, by hand.
  EXPECT_NEAR(loop.controller->parameters().position_pid->inertia[0], 1.0 * 0.25 + 0.05, 1e-6);
  // Gravity pulls with m g l sin 0.6 = 2.77 N·m: a PD alone would leave 2.77 / KP ≈ 0.046 rad.
  const PositionPidGains& g = loop.controller->position_pid_gains();
  EXPECT_GT(1.0 * 9.81 * 0.5 * std::sin(0.6) / g.kp[0], 0.04);
  EXPECT_LT(loop.run(0, 1000, 100, 0.0), 1e-3) << "after 20 s the integral holds the pendulum on the reference";
}

TEST(PositionPid, TheIntegralDoesNotWindUpWhileTheCommandIsAtTheEffortLimitAndCheckpointsAreExact) {
  // 1.2 rad for 10 s, then 0.5 rad. With 0.8 m g l the pendulum cannot go above asin 0.8 = 0.93 rad:
  // ε stays near 0.27 rad for 9 s. A wound-up integral (0.27 rad × 9 s) would hold the command at the
  // limit for seconds after the switch; the conditional integral settles within 3 s.
  Eigen::MatrixXd table(4, 3);
  table << 0.0, 1.2, 0.0, 10.0, 1.2, 0.0, 10.02, 0.5, 0.0, 100.0, 0.5, 0.0;
  const double limit = 0.8 * 1.0 * 9.81 * 0.5;
  const auto reference = std::make_shared<TableTrajectoryPlanner>(table);
  PendulumLoop loop(reference, 0.0, limit);
  EXPECT_GT(loop.run(0, 500, 50, limit), 0.2) << "the target is out of reach";
  EXPECT_LT(loop.run(500, 651, 1, limit), 0.01) << "3 s after the switch the pendulum is on the new reference";
  // A checkpoint mid-run: the copy continues bit for bit.
  PendulumLoop copy(reference, 0.0, limit);
  copy.controller->restore_state(loop.controller->save_state(), "test");
  copy.plant.restore_state(loop.plant.save_state(), "test");
  loop.run(651, 700, 1, limit);
  copy.run(651, 700, 1, limit);
  EXPECT_EQ(loop.controller->signals().tau_tot[0], copy.controller->signals().tau_tot[0]);
  EXPECT_EQ(loop.plant.q()[0], copy.plant.q()[0]);
}

}  // namespace
}  // namespace mcnn::control
