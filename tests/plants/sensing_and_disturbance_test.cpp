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
