#include "mcnn/plants/actuator_model.hpp"
#include "mcnn/plants/sensor_model.hpp"
#include "mcnn/plants/torque_disturbance.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mcnn::plants {
namespace {

TEST(SensorModel, DelaysByExactlyDTicks) {
  SensorModel s(1, SensorParameters{NoiseKind::none, 0.0, 0.0, 3});
  for (int k = 0; k < 10; ++k) {
    s.sense(Eigen::VectorXd::Constant(1, k), Eigen::VectorXd::Constant(1, -k));
    EXPECT_EQ(s.q()[0], std::max(0, k - 3)) << k;  // the first state repeats until the line is full
    EXPECT_EQ(s.qdot()[0], -std::max(0, k - 3)) << k;
  }
}

TEST(SensorModel, UniformNoiseIsBoundedSeededAndZeroMean) {
  SensorModel s(2, SensorParameters{NoiseKind::uniform, 0.1, 0.0, 0});
  s.reset(5);
  double sum = 0.0, first = 0.0;
  for (int k = 0; k < 20000; ++k) {
    s.sense(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d::Zero());
    const double n = s.q()[0] - 1.0;
    if (k == 0) first = n;
    ASSERT_LE(std::abs(n), 0.1);
    EXPECT_EQ(s.qdot()[0], 0.0);
    sum += n;
  }
  EXPECT_NEAR(sum / 20000, 0.0, 0.002);  // σ of the mean: 0.1/√3/√20000 ≈ 4e−4
  s.reset(5);
  s.sense(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d::Zero());
  EXPECT_EQ(s.q()[0] - 1.0, first);
}

TEST(SensorModel, GaussianNoiseHasTheGivenStandardDeviation) {
  SensorModel s(1, SensorParameters{NoiseKind::gaussian, 0.0, 0.2, 0});
  s.reset(1);
  double sq = 0.0;
  for (int k = 0; k < 20000; ++k) {
    s.sense(Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(1));
    sq += s.qdot()[0] * s.qdot()[0];
  }
  EXPECT_NEAR(std::sqrt(sq / 20000), 0.2, 0.005);
}

TEST(ActuatorModel, AStepCommandRisesAsTheSampledFirstOrderLag) {
  // τ_a = dt / ln 2 gives the pole a = 1/2: a unit step reaches 1/2, 3/4, 7/8, … of itself (1 − 2^−(k+1)).
  const double dt = 0.02;
  ActuatorModel lag(2, ActuatorParameters{dt / std::log(2.0)}, dt);
  EXPECT_NEAR(lag.pole(), 0.5, 1e-15);
  const Eigen::Vector2d u(1.0, -4.0);
  for (int k = 0; k < 6; ++k) {
    const Eigen::VectorXd y = lag.apply(u);
    EXPECT_NEAR(y[0], 1.0 - std::pow(0.5, k + 1), 1e-15) << k;
    EXPECT_NEAR(y[1], -4.0 * (1.0 - std::pow(0.5, k + 1)), 1e-14) << k;
  }
  // Its state round-trips exactly, and the next tick continues from it.
  ActuatorModel copy(2, ActuatorParameters{dt / std::log(2.0)}, dt);
  copy.restore_state(lag.save_state(), "test");
  EXPECT_EQ(copy.apply(Eigen::Vector2d::Zero()), lag.apply(Eigen::Vector2d::Zero()));
  EXPECT_THROW(ActuatorModel(3, {}, dt).restore_state(lag.save_state(), "test"), std::runtime_error);
  // Without a lag the command passes unchanged.
  ActuatorModel none(2, ActuatorParameters{}, dt);
  EXPECT_EQ(none.apply(u), Eigen::VectorXd(u));
  EXPECT_THROW(ActuatorModel(2, ActuatorParameters{-1.0}, dt), std::invalid_argument);
  EXPECT_THROW(ActuatorModel(2, ActuatorParameters{0.1}, 0.0), std::invalid_argument);
}

TEST(TorqueDisturbance, StepsSinusoidsAndSeededRandomTorques) {
  TorqueDisturbance d(2);
  d.add_step(1.0, Eigen::Vector2d(0.5, -0.5));
  d.add_sinusoid(Eigen::Vector2d(0.1, 0.0), 0.25, Eigen::Vector2d(0.5 * M_PI, 0.0));
  EXPECT_NEAR(d.at(0.0)[0], 0.1, 1e-15);
  EXPECT_NEAR(d.at(1.0)[0], 0.5 + 0.1 * std::cos(2 * M_PI * 0.25), 1e-15);
  EXPECT_EQ(d.at(1.0)[1], -0.5);
  TorqueDisturbance r(1);
  r.set_random(Eigen::VectorXd::Constant(1, 0.3), 0.5);
  r.reset(9);
  const double a = r.at(0.0)[0], b = r.at(0.49)[0], c = r.at(0.5)[0];
  EXPECT_EQ(a, b);  // held for 0.5 s
  EXPECT_NE(a, c);
  EXPECT_LE(std::abs(a), 0.3);
  r.reset(9);
  EXPECT_EQ(r.at(0.0)[0], a);
  EXPECT_THROW(d.add_step(0.0, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

}  // namespace
}  // namespace mcnn::plants
