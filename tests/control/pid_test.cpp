// The PID of docs/model.md §4 against outputs computed by hand, including the sliding-window trapezoid.
#include "mcnn/control/pid.hpp"

#include <gtest/gtest.h>

namespace mcnn::control {
namespace {

PidParameters one_joint(int window) {
  PidParameters p;
  p.kp = Eigen::VectorXd::Constant(1, 2.0);
  p.ki = Eigen::VectorXd::Constant(1, 3.0);
  p.kd = Eigen::VectorXd::Constant(1, 0.5);
  p.window = window;
  p.dt = 0.1;
  return p;
}

TEST(Pid, HandComputedOutputsWithTheWindowIntegral) {
  // W = 3, dt = 0.1, errors 1, 2, 4, 8, e(−1) = 0:
  //  k=0: I = 0.1·(1+0)/2 = 0.05;            D = 10; τ = 2 + 0.15 + 5  = 7.15
  //  k=1: I = 0.1·((2+1)/2 + (1+0)/2) = 0.2;  D = 10; τ = 4 + 0.6 + 5   = 9.6
  //  k=2: I = 0.1·((4+2)/2 + (2+1)/2) = 0.45; D = 20; τ = 8 + 1.35 + 10 = 19.35   (window full: 3 samples, 2 intervals)
  //  k=3: I = 0.1·((8+4)/2 + (4+2)/2) = 0.9;  D = 40; τ = 16 + 2.7 + 20 = 38.7    (e = 1 has left the window)
  Pid pid(one_joint(3));
  Eigen::VectorXd e(1), tau(1);
  const double errors[] = {1, 2, 4, 8}, integrals[] = {0.05, 0.2, 0.45, 0.9}, taus[] = {7.15, 9.6, 19.35, 38.7};
  for (int k = 0; k < 4; ++k) {
    e << errors[k];
    pid.step(e, tau);
    EXPECT_NEAR(pid.integral()[0], integrals[k], 1e-14) << k;
    EXPECT_NEAR(tau[0], taus[k], 1e-12) << k;
  }
}

TEST(Pid, ConstantErrorIntegratesOverAtMostWMinusOneIntervals) {
  PidParameters p = one_joint(10);
  p.kp.setZero();
  p.kd.setZero();
  Pid pid(p);
  Eigen::VectorXd e = Eigen::VectorXd::Constant(1, 1.0), tau(1);
  for (int k = 0; k < 50; ++k) pid.step(e, tau);
  EXPECT_NEAR(pid.integral()[0], 0.1 * 9.0, 1e-14);  // 9 intervals of width dt, height 1
  EXPECT_NEAR(tau[0], 3.0 * 0.9, 1e-14);
}

TEST(Pid, SaturationResetAndValidation) {
  PidParameters p = one_joint(3);
  p.limit = Eigen::VectorXd::Constant(1, 5.0);
  Pid pid(p);
  Eigen::VectorXd e = Eigen::VectorXd::Constant(1, 100.0), tau(1);
  pid.step(e, tau);
  EXPECT_EQ(tau[0], 5.0);
  e << -100.0;
  pid.step(e, tau);
  EXPECT_EQ(tau[0], -5.0);
  pid.reset();
  e << 1.0;
  pid.step(e, tau);
  EXPECT_NEAR(tau[0], 5.0, 1e-12);  // 7.15 without the limit, as on the first step
  PidParameters bad = one_joint(1);
  EXPECT_THROW((void)Pid(bad), std::invalid_argument);
  bad = one_joint(3);
  bad.ki = Eigen::VectorXd::Zero(2);
  EXPECT_THROW((void)Pid(bad), std::invalid_argument);
  const PidParameters thesis = PidParameters::thesis_wrist();
  EXPECT_EQ(thesis.kp[1], 2.3);
  EXPECT_EQ(thesis.window, 10);
}

}  // namespace
}  // namespace mcnn::control
