// The PID ring guard (docs/model.md §9.8): its scale against hand-computed energies, and in the closed
// loop on a joint so light that the suite's weak PID is unstable at 50 Hz.
#include "mcnn/control/pid_ring_guard.hpp"
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/plants/pendulum.hpp"
#include "control/suite_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>

namespace mcnn::control {
namespace {

// W = 2, ρ = 2, a = 0.1, T = 1, the command alternating ±1 from a previous command of 0:
//   tick 1 (+1): change 1, sum 1: H = 0.5, L = 0.5; H ≤ ρL, not ringing, σ = 1.
//   tick 2 (−1): change −2, sum 0: H = 0.5 + (4 − 0.5)/2 = 2.25, L = 0.25; H > ρL = 0.5 and H > (2aT)² = 0.04:
//                ringing, σ = 1 · (1 − 1/2) = 0.5.
//   tick 3 (+1): H = 2.25 + (4 − 2.25)/2 = 3.125, L = 0.125: ringing, σ = 0.25.
//   tick 4 (+1, held): change 0, sum 2: H = 1.5625, L = 0.125 + (4 − 0.125)/2 = 2.0625: not ringing, σ recovers
//                by (1 − σ)/R with R = 4: 0.25 + 0.75/4 = 0.4375.
TEST(PidRingGuard, ItsScaleFallsWhileTheCommandAlternatesAndRecoversAfter) {
  PidRingGuard guard(1, 0.1, 2.0, 2.0, 4.0);
  const Eigen::VectorXd T = Eigen::VectorXd::Ones(1);
  const double commands[] = {1.0, -1.0, 1.0, 1.0};
  const double expected[] = {1.0, 0.5, 0.25, 0.4375};
  for (int k = 0; k < 4; ++k) {
    guard.observe(Eigen::VectorXd::Constant(1, commands[k]), T, true);
    EXPECT_DOUBLE_EQ(guard.scale()[0], expected[k]) << "tick " << k + 1;
  }
  Eigen::VectorXd e = Eigen::VectorXd::Constant(1, 2.0);
  guard.apply(e);
  EXPECT_DOUBLE_EQ(e[0], 2.0 * 0.4375);
  EXPECT_TRUE(guard.consistent());
  guard.reset();
  EXPECT_EQ(guard.scale()[0], 1.0);
}

TEST(PidRingGuard, SmallOrSlowCommandsAndTicksWithoutAdaptationLeaveTheScaleAt1) {
  const Eigen::VectorXd T = Eigen::VectorXd::Ones(1);
  // An alternation of amplitude 0.05 < aT = 0.1: H tends to 4 · 0.05² = 0.01 < (2aT)² = 0.04.
  PidRingGuard small(1, 0.1, 2.0, 2.0, 4.0), slow(1, 0.1, 2.0, 2.0, 4.0), frozen(1, 0.1, 2.0, 2.0, 4.0);
  for (int k = 0; k < 200; ++k) {
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    small.observe(Eigen::VectorXd::Constant(1, 0.05 * sign), T, true);
    slow.observe(Eigen::VectorXd::Constant(1, 5.0 * std::sin(0.05 * k)), T, true);  // large, but 126 ticks a period
    frozen.observe(Eigen::VectorXd::Constant(1, sign), T, false);
  }
  EXPECT_EQ(small.scale()[0], 1.0);
  EXPECT_EQ(slow.scale()[0], 1.0);
  EXPECT_EQ(frozen.scale()[0], 1.0);
}

// The second pair (lag m = 2) on the period-4 cycle +1, +1, −1, −1, … (W = 2, ρ = 2, a = 0.1, T = 1, R = 4).
// The first pair never rings on it: its H and L move towards 8/3 each, H at most ρL − 1/8, 1/32, 1/128,
// 1/512 on ticks 3, 5, 7, 9 (it cannot tell the cycle from white noise, H = L). The lag-2 pair:
//   ticks 1, 2: τ(k − 2) = 0, change = sum = 1: H′ = 0.5, 0.75, L′ = 0.5, 0.75;
//   tick 3 on: τ(k) − τ(k − 2) = ∓2, sum 0: H′ = 2.375, 3.1875, …, L′ = 0.375, 0.1875, …: H′ > ρL′.
// Eight ticks without adaptation (the PID-only phase): ticks 3–8 vote, 6 of 6 for the band, so the pair is on.
// Then four adapting ticks of the same cycle: ringing every tick, σ = 0.5, 0.25, 0.125, 0.0625. Without the
// second lag, σ stays 1.
TEST(PidRingGuard, TheSecondPairSeesThePeriodFourCycleThePidShowedAlone) {
  const Eigen::VectorXd T = Eigen::VectorXd::Ones(1);
  const auto cycle = [](int k) { return (k / 2) % 2 == 0 ? 1.0 : -1.0; };  // k = 0, 1, 2, …: +1 +1 −1 −1
  PidRingGuard lagged(1, 0.1, 2.0, 2.0, 4.0, 2), plain(1, 0.1, 2.0, 2.0, 4.0);
  for (int k = 0; k < 8; ++k) {
    lagged.observe(Eigen::VectorXd::Constant(1, cycle(k)), T, false);
    plain.observe(Eigen::VectorXd::Constant(1, cycle(k)), T, false);
  }
  EXPECT_TRUE(lagged.second_pair_on(0));
  EXPECT_FALSE(plain.second_pair_on(0));
  const double expected[] = {0.5, 0.25, 0.125, 0.0625};
  for (int k = 8; k < 12; ++k) {
    lagged.observe(Eigen::VectorXd::Constant(1, cycle(k)), T, true);
    plain.observe(Eigen::VectorXd::Constant(1, cycle(k)), T, true);
    EXPECT_DOUBLE_EQ(lagged.scale()[0], expected[k - 8]) << "tick " << k + 1;
    EXPECT_EQ(plain.scale()[0], 1.0) << "tick " << k + 1;
  }
  EXPECT_TRUE(lagged.consistent());
  lagged.reset();
  EXPECT_FALSE(lagged.second_pair_on(0));
}

// Without the PID-only phase's evidence the second pair stays off: a constant or a white-noise command
// before adaptation, then the period-4 cycle (which the first pair does not see), leaves σ at 1.
TEST(PidRingGuard, TheSecondPairNeedsThePidsOwnCycleBeforeAdaptation) {
  const Eigen::VectorXd T = Eigen::VectorXd::Ones(1);
  const auto cycle = [](int k) { return (k / 2) % 2 == 0 ? 1.0 : -1.0; };
  PidRingGuard steady(1, 0.1, 2.0, 2.0, 4.0, 2), noisy(1, 0.1, 2.0, 50.0, 4.0, 2);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int k = 0; k < 400; ++k) {
    steady.observe(Eigen::VectorXd::Constant(1, 1.0), T, false);
    noisy.observe(Eigen::VectorXd::Constant(1, noise(rng)), T, false);  // H′ ≈ L′: the band does not dominate
  }
  EXPECT_FALSE(steady.second_pair_on(0));
  EXPECT_FALSE(noisy.second_pair_on(0));
  for (int k = 0; k < 4; ++k) steady.observe(Eigen::VectorXd::Constant(1, cycle(k)), T, true);
  EXPECT_EQ(steady.scale()[0], 1.0);
  EXPECT_TRUE(steady.consistent() && noisy.consistent());
}

TEST(PidRingGuard, RejectsWhatItCannotBe) {
  EXPECT_THROW(PidRingGuard(0, 0.2, 2.0, 50.0, 2500.0), std::invalid_argument);
  EXPECT_THROW(PidRingGuard(1, 0.0, 2.0, 50.0, 2500.0), std::invalid_argument);
  EXPECT_THROW(PidRingGuard(1, 0.2, -1.0, 50.0, 2500.0), std::invalid_argument);
  EXPECT_THROW(PidRingGuard(1, 0.2, 2.0, 1.0, 2500.0), std::invalid_argument);
  EXPECT_THROW(PidRingGuard(1, 0.2, 2.0, 50.0, 0.5), std::invalid_argument);
  EXPECT_THROW(PidRingGuard(1, 0.2, 2.0, NAN, 2500.0), std::invalid_argument);
  EXPECT_THROW(PidRingGuard(1, 0.2, 2.0, 50.0, 2500.0, 1), std::invalid_argument);
  EXPECT_THROW(PidRingGuard(1, 0.2, 2.0, 50.0, 2500.0, -2), std::invalid_argument);
  PidRingGuard none;
  Eigen::VectorXd e = Eigen::VectorXd::Constant(2, 3.0);
  none.apply(e);
  EXPECT_FALSE(none.active());
  EXPECT_EQ(e, Eigen::VectorXd::Constant(2, 3.0));
}

// A pendulum of 0.5 kg at 0.2 m (inertia 0.02 kg·m²) under the suite's weak PID at 50 Hz: the per-tick
// loop gain is about (KP + KD/h) · h / I = 3.15 · 0.02 / 0.02 ≈ 3 > 2, so the PID alone rings at the tick
// rate at its 2 N·m limit. IV in automatic mode, 200 s, with the guard and without (pid_ring_guard: false).
struct LoopResult {
  double error = 0.0;        // mean |ε| over the last 8 s [rad]
  double alternation = 0.0;  // mean |τ_tot(k) − τ_tot(k−1)| over the last 8 s [N·m]
  double scale = 0.0;        // σ at the end
};

LoopResult run_light_pendulum(bool guard, bool checkpoint) {
  const double limit = 2.0, dt = 0.02;
  const ControllerParameters p = test_support::suite_controller(
      std::string("{pid_ring_guard: ") + (guard ? "true" : "false") + "}", 1, dt, Eigen::VectorXd::Constant(1, limit));
  const auto reference = std::make_shared<SinusoidPlanner>(Eigen::VectorXd::Constant(1, 0.3), 0.25,
                                                           Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
  CerebellarController c(p, reference);
  plants::PendulumParameters pp;
  pp.mass = 0.5;
  pp.length = 0.2;
  pp.damping = 0.01;
  plants::Pendulum pendulum(pp);
  Eigen::VectorXd tau(1), previous = Eigen::VectorXd::Zero(1);
  LoopResult r;
  const int ticks = 10000, tail = 400;
  for (int k = 0; k < ticks; ++k) {
    if (checkpoint && k == 6000) {
      CerebellarController copy(p, reference);
      copy.restore_state(c.save_state(), "memory");
      c = copy;
    }
    EXPECT_TRUE(succeeded(c.update(dt * k, dt, pendulum.q(), pendulum.qdot(), tau)));
    pendulum.step(tau.cwiseMax(-limit).cwiseMin(limit), dt);
    if (k >= ticks - tail) {
      r.error += std::abs(c.signals().epsilon[0]) / tail;
      r.alternation += std::abs(c.signals().tau_tot[0] - previous[0]) / tail;
    }
    previous = c.signals().tau_tot;
  }
  r.scale = c.signals().pid_scale[0];
  return r;
}

TEST(PidRingGuard, OnAJointTooLightForTheWeakPidItStopsTheRingingAndTheTrackingFollows) {
  const LoopResult without = run_light_pendulum(false, false), with = run_light_pendulum(true, false);
  // Without the guard the command alternates by several times the 2 N·m limit every tick (measured 7.8 N·m,
  // error 0.082 rad; with it 0.52 N·m and 0.035 rad, σ 0.25), and σ is 1.
  EXPECT_GT(without.alternation, 2.0) << "the weak PID should ring on this joint";
  EXPECT_EQ(without.scale, 1.0);
  EXPECT_LT(with.scale, 1.0);
  EXPECT_LT(with.alternation, 0.25 * without.alternation)
      << "with " << with.alternation << ", without " << without.alternation << " N·m per tick";
  EXPECT_LT(with.error, 0.6 * without.error) << "with " << with.error << " rad, without " << without.error << " rad";
  const LoopResult restored = run_light_pendulum(true, true);
  EXPECT_EQ(restored.error, with.error) << "a restored checkpoint continues bit for bit";
  EXPECT_EQ(restored.scale, with.scale);
}

}  // namespace
}  // namespace mcnn::control
