#include "mcnn/control/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace mcnn::control {
namespace {

TEST(SinusoidPlanner, ValuesAndDerivativeOfTheThesisReference) {
  // docs/model.md §6.1: f = 0.25 Hz, A = [0.1727, 0.1363, 0.0345], φ = [π/2, π/2, 0].
  const SinusoidPlanner p(Eigen::Vector3d(0.1727, 0.1363, 0.0345), 0.25,
                          Eigen::Vector3d(0.5 * std::numbers::pi, 0.5 * std::numbers::pi, 0.0),
                          Eigen::Vector3d::Zero());
  Eigen::VectorXd q(3), v(3);
  p.sample(0.0, q, v);
  EXPECT_NEAR(q[0], 0.1727, 1e-15);  // sin(π/2)
  EXPECT_NEAR(v[0], 0.0, 1e-15);
  EXPECT_NEAR(q[2], 0.0, 1e-15);
  EXPECT_NEAR(v[2], 2 * std::numbers::pi * 0.25 * 0.0345, 1e-15);
  p.sample(1.0, q, v);  // quarter period
  EXPECT_NEAR(q[1], 0.0, 1e-15);
  EXPECT_NEAR(v[1], -2 * std::numbers::pi * 0.25 * 0.1363, 1e-15);
  EXPECT_EQ(p.period(), 4.0);
  EXPECT_THROW((void)SinusoidPlanner(Eigen::Vector2d(1, 1), 0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
}

TEST(SinusoidPlanner, AChangeScalesAmplitudeAndFrequencyWithAContinuousPhase) {
  SinusoidPlanner p(Eigen::VectorXd::Constant(1, 0.4), 0.25, Eigen::VectorXd::Zero(1),
                    Eigen::VectorXd::Constant(1, 1.0));
  p.set_change(4.0, 1.5, 2.0);
  Eigen::VectorXd q(1), v(1), q2(1), v2(1);
  p.sample(3.0, q, v);  // before: 1 + 0.4 sin(1.5π) = 0.6
  EXPECT_NEAR(q[0], 0.6, 1e-12);
  p.sample(4.0 - 1e-9, q, v);
  p.sample(4.0, q2, v2);
  EXPECT_NEAR(q[0], q2[0], 1e-8) << "continuous at the change (a zero crossing here)";
  // After: 1 + 0.6 sin(π (t − 4) + 2π); at t = 4.5: 1 + 0.6, speed 0.
  p.sample(4.5, q, v);
  EXPECT_NEAR(q[0], 1.6, 1e-12);
  EXPECT_NEAR(v[0], 0.0, 1e-12);
  p.sample(5.0, q, v);  // q̇ = 0.6 π cos(3π) = −0.6 π
  EXPECT_NEAR(v[0], -0.6 * std::numbers::pi, 1e-12);
  EXPECT_THROW(p.set_change(1.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(p.set_change(1.0, 1.0, 0.0), std::invalid_argument);
}

TEST(MinimumJerkPlanner, StartsAndEndsAtRestAndIsHalfwayAtMidTime) {
  const MinimumJerkPlanner p(Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(1.0, -1.0), 2.0, 4.0);
  Eigen::VectorXd q(2), v(2);
  p.sample(1.0, q, v);
  EXPECT_EQ(q[0], 0.0);
  EXPECT_EQ(v[0], 0.0);
  p.sample(4.0, q, v);
  EXPECT_NEAR(q[0], 0.5, 1e-15);
  EXPECT_NEAR(q[1], 0.0, 1e-15);
  EXPECT_NEAR(v[0], 1.875 / 4.0, 1e-15);  // peak velocity 15/8 · Δ / T
  p.sample(6.5, q, v);
  EXPECT_EQ(q[1], -1.0);
  EXPECT_EQ(v[1], 0.0);
  // q̇ is the derivative of q.
  Eigen::VectorXd qa(2), qb(2), va(2);
  p.sample(3.1, q, va);
  p.sample(3.1 + 1e-6, qa, v);
  p.sample(3.1 - 1e-6, qb, v);
  EXPECT_NEAR((qa[0] - qb[0]) / 2e-6, va[0], 1e-8);
}

TEST(TableTrajectoryPlanner, InterpolatesLinearlyAndHoldsTheEnds) {
  Eigen::MatrixXd t(3, 3);
  t << 0.0, 0.0, 1.0,  //
      1.0, 2.0, 3.0,   //
      3.0, 4.0, -1.0;
  const TableTrajectoryPlanner p(t);
  Eigen::VectorXd q(1), v(1);
  p.sample(0.5, q, v);
  EXPECT_DOUBLE_EQ(q[0], 1.0);
  EXPECT_DOUBLE_EQ(v[0], 2.0);
  p.sample(2.0, q, v);
  EXPECT_DOUBLE_EQ(q[0], 3.0);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  p.sample(10.0, q, v);
  EXPECT_DOUBLE_EQ(q[0], 4.0);
  EXPECT_DOUBLE_EQ(v[0], 0.0);
  Eigen::MatrixXd bad = t;
  bad(2, 0) = 1.0;
  EXPECT_THROW((void)TableTrajectoryPlanner(bad), std::invalid_argument);
}

}  // namespace
}  // namespace mcnn::control
