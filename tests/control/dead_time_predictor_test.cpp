// The dead-time predictor (docs/model.md §9.5) against a plant whose velocity change per tick is known
// exactly, seen through a sensor delay: after learning it must recover the plant's constants and the
// velocity the delay hides; in the closed loop it must stop the delayed 2-link arm's ringing.
#include "mcnn/control/dead_time_predictor.hpp"
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/controller_config_yaml.hpp"
#include "mcnn/control/presets.hpp"
#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/plants/two_link_arm.hpp"
#include "control/suite_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <random>
#include <stdexcept>
#include <string>

namespace mcnn::control {
namespace {

// Two joints, q̇(k + 1) = q̇(k) + β_n τ(k) + γ_n (rad/s, N·m), measured d ticks late, the predictor told
// at most D; scales T = [2, 0.5] N·m, v = [0.8, 3] rad/s. In unit scales b_n = β_n T_n / v_n and
// c_n = γ_n / v_n. With white torques only the true delay's fit is exact, so it must be the one chosen.
void expect_learns_the_delayed_plant(int d, int D) {
  SCOPED_TRACE(testing::Message() << "true delay " << d << ", at most " << D);
  const Eigen::Vector2d beta(0.05, 0.3), gamma(-0.01, 0.004), T(2.0, 0.5), v(0.8, 3.0);
  DeadTimePredictor predictor(2, D, 0.99);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> torque(-1.0, 1.0);
  std::deque<Eigen::Vector2d> history;  // true velocities, newest last
  Eigen::Vector2d qdot = Eigen::Vector2d::Zero(), tau = Eigen::Vector2d::Zero(), prediction;
  for (int k = 0; k < 400; ++k) {
    history.push_back(qdot);
    if (history.size() > static_cast<std::size_t>(d) + 1) history.pop_front();
    const Eigen::Vector2d measured =
        history.size() == static_cast<std::size_t>(d) + 1 ? history.front() : Eigen::Vector2d::Zero();
    predictor.step(measured, tau, T, v, true, prediction);
    if (k >= 300) {
      // The predicted change is what the measurement lags behind: measured − prediction = true q̇(k), up to
      // the prior's bias, its weight β^k / P₀ against Σ β^i x²: about 10⁻⁶ relative at k = 300.
      for (int n = 0; n < 2; ++n) {
        ASSERT_EQ(predictor.delay(n), d) << "tick " << k;
        ASSERT_NEAR(measured[n] - prediction[n], qdot[n], 1e-5) << "tick " << k;
      }
    }
    tau = Eigen::Vector2d(torque(rng), torque(rng)).cwiseProduct(T);
    qdot += beta.cwiseProduct(tau) + gamma;
  }
  for (int n = 0; n < 2; ++n) {
    EXPECT_NEAR(predictor.model(n)[0], beta[n] * T[n] / v[n], 1e-6);
    EXPECT_NEAR(predictor.model(n)[1], gamma[n] / v[n], 1e-6);
  }
  // Without learning nothing moves; reset() forgets the model and returns to the declared delay.
  const Eigen::Vector2d model = predictor.model(0);
  predictor.step(qdot, tau, T, v, false, prediction);
  EXPECT_EQ(predictor.model(0), model);
  predictor.reset();
  EXPECT_EQ(predictor.model(0), Eigen::Vector2d::Zero());
  EXPECT_EQ(predictor.delay(0), D);
  predictor.step(qdot, tau, T, v, true, prediction);
  EXPECT_EQ(prediction, Eigen::Vector2d::Zero()) << "an empty model predicts no change";
}

TEST(DeadTimePredictor, LearnsTheTorqueResponseAndTheDelayAndPredictsWhatTheDelayHides) {
  expect_learns_the_delayed_plant(3, 3);
  expect_learns_the_delayed_plant(3, 5);
  expect_learns_the_delayed_plant(0, 2);
}

TEST(DeadTimePredictor, RejectsWhatItCannotBe) {
  EXPECT_THROW(DeadTimePredictor(0, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(DeadTimePredictor(2, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(DeadTimePredictor(2, 1, 0.0), std::invalid_argument);
  EXPECT_THROW(DeadTimePredictor(2, 1, 1.5), std::invalid_argument);
  DeadTimePredictor none;
  Eigen::VectorXd out = Eigen::VectorXd::Ones(2);
  none.step(Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 4), Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 1), true, out);
  EXPECT_FALSE(none.active());
  EXPECT_EQ(out, Eigen::Vector2d::Zero());
}

// The suite's 2-link arm seen 3 ticks late (docs/model.md §9.5): its weak velocity PID rings, and the
// tandem controller in automatic mode rings with it unless the predictor removes the delay from e_tot.
// Final 8 s of 200 s, mean |ε| over both joints; the checkpoint of the predictor is exact.
TEST(DeadTimePredictor, StopsTheDelayedArmRingingAndIsCheckpointed) {
  constexpr int d = 3;
  const auto run = [&](bool predict, bool checkpoint) {
    // The suite's controller section (examples/suite/shared/common.yaml), told the delay as a runner tells it.
    const ControllerParameters p = test_support::suite_controller(
        std::string("{dead_time_predictor: ") + (predict ? "true" : "false") + "}", 2, 0.02, Eigen::Vector2d(8, 3), d);
    CerebellarController c(p, arm2_spec_reference());
    plants::TwoLinkArm arm(arm2_spec_plant());
    std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> seen;
    Eigen::VectorXd tau(2);
    double error = 0.0;
    for (int k = 0; k < 10000; ++k) {
      seen.emplace_back(arm.q(), arm.qdot());
      if (seen.size() > d + 1) seen.pop_front();
      if (checkpoint && k == 5000) {
        CerebellarController copy(p, arm2_spec_reference());
        copy.restore_state(c.save_state(), "memory");
        c = copy;
      }
      EXPECT_TRUE(succeeded(c.update(0.02 * k, 0.02, seen.front().first, seen.front().second, tau)));
      arm.step(tau.cwiseMax(-Eigen::Vector2d(8, 3)).cwiseMin(Eigen::Vector2d(8, 3)), 0.02);
      if (k >= 9600) error += c.signals().epsilon.cwiseAbs().mean() / 400.0;
    }
    return error;
  };
  const double without = run(false, false), with = run(true, false);
  EXPECT_LT(with, 0.5 * without) << "with " << with << " rad, without " << without << " rad";
  EXPECT_EQ(run(true, true), with) << "a restored checkpoint continues bit for bit";
}

}  // namespace
}  // namespace mcnn::control
