// The analytic plants against analytic properties: energy conservation, and the 2-link arm's
// dynamics against the Euler–Lagrange equations of its own kinetic and potential energy, which the
// test derives numerically from the arm's geometry (independently of the plant's closed-form matrices).
#include "mcnn/plants/joint_chain.hpp"
#include "mcnn/plants/pendulum.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mcnn::plants {
namespace {

TEST(Pendulum, EnergyIsConservedWithoutFrictionOrTorque) {
  PendulumParameters p;
  p.q0 = 1.2;
  Pendulum pend(p);
  const double e0 = pend.energy();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 500; ++k) pend.step(zero, 0.02);  // 10 s, RK4 at 1 ms
  EXPECT_NEAR(pend.time(), 10.0, 1e-9);
  EXPECT_NEAR(pend.energy(), e0, 1e-8 * e0);
  EXPECT_GT(std::abs(pend.q()[0]), 0.0);
}

TEST(Pendulum, AnEffortLimitSaturatesTheCommandAsTheLimitItselfWould) {
  PendulumParameters p;
  p.damping = 0.3;
  Pendulum limited(p), at_limit(p);
  limited.set_effort_limit(Eigen::VectorXd::Constant(1, 2.0));
  for (int k = 0; k < 50; ++k) {
    limited.step(Eigen::VectorXd::Constant(1, k % 2 == 0 ? 50.0 : -7.0), 0.02);
    at_limit.step(Eigen::VectorXd::Constant(1, k % 2 == 0 ? 2.0 : -2.0), 0.02);
  }
  EXPECT_EQ(limited.q()[0], at_limit.q()[0]);
  EXPECT_EQ(limited.qdot()[0], at_limit.qdot()[0]);
  EXPECT_THROW(limited.set_effort_limit(Eigen::VectorXd::Constant(1, 0.0)), std::invalid_argument);
  EXPECT_THROW(limited.set_effort_limit(Eigen::VectorXd::Constant(2, 1.0)), std::invalid_argument);
}

TEST(Pendulum, SmallOscillationsHaveThePeriodTwoPiSqrtLOverG) {
  PendulumParameters p;
  p.q0 = 1e-3;
  Pendulum pend(p);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  // q(t) = q0 cos(ω t): the first downward zero crossing is at a quarter period.
  double previous = pend.q()[0], crossing = -1.0;
  for (int k = 0; k < 2000 && crossing < 0; ++k) {
    pend.step(zero, 0.0005);
    if (previous > 0 && pend.q()[0] <= 0) {
      const double a = previous / (previous - pend.q()[0]);  // linear interpolation inside the step
      crossing = pend.time() - 0.0005 + a * 0.0005;
    }
    previous = pend.q()[0];
  }
  EXPECT_NEAR(4.0 * crossing, 2.0 * M_PI * std::sqrt(p.length / p.gravity), 1e-5);
}

/// Lagrangian of the arm from its geometry (centres of mass, link rotations, rotor inertias).
double lagrangian(const TwoLinkArmParameters& a, const Eigen::Vector2d& q, const Eigen::Vector2d& v) {
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  const Eigen::Vector2d v1 = a.lc1 * v[0] * Eigen::Vector2d(-s1, c1);
  const Eigen::Vector2d v2 =
      a.l1 * v[0] * Eigen::Vector2d(-s1, c1) + a.lc2 * (v[0] + v[1]) * Eigen::Vector2d(-s12, c12);
  const double T = 0.5 * a.m1 * v1.squaredNorm() + 0.5 * a.I1 * v[0] * v[0] + 0.5 * a.m2 * v2.squaredNorm() +
                   0.5 * a.I2 * (v[0] + v[1]) * (v[0] + v[1]) + 0.5 * a.armature1 * v[0] * v[0] +
                   0.5 * a.armature2 * v[1] * v[1];
  const double V = a.gravity * (a.m1 * a.lc1 * s1 + a.m2 * (a.l1 * s1 + a.lc2 * s12));
  return T - V;
}

/// τ = d/dt ∂L/∂q̇ − ∂L/∂q + b q̇, by central differences (∂L/∂q̇ differentiated along (q̇, q̈)).
Eigen::Vector2d euler_lagrange_torque(const TwoLinkArmParameters& a, const Eigen::Vector2d& q, const Eigen::Vector2d& v,
                                      const Eigen::Vector2d& acc) {
  const double h = 1e-5, H = 1e-4;
  const auto dL_dv = [&](const Eigen::Vector2d& qq, const Eigen::Vector2d& vv, int i) {
    Eigen::Vector2d vp = vv, vm = vv;
    vp[i] += h;
    vm[i] -= h;
    return (lagrangian(a, qq, vp) - lagrangian(a, qq, vm)) / (2 * h);
  };
  Eigen::Vector2d tau;
  for (int i = 0; i < 2; ++i) {
    const double ddt = (dL_dv(q + H * v, v + H * acc, i) - dL_dv(q - H * v, v - H * acc, i)) / (2 * H);
    Eigen::Vector2d qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const double dL_dq = (lagrangian(a, qp, v) - lagrangian(a, qm, v)) / (2 * h);
    tau[i] = ddt - dL_dq + (i == 0 ? a.friction1 : a.friction2) * v[i];
  }
  return tau;
}

TEST(TwoLinkArm, ForwardDynamicsSatisfyTheEulerLagrangeEquations) {
  TwoLinkArmParameters a;  // docs/model.md §7 arm
  const TwoLinkArm arm(a);
  for (const auto& [q, v, tau] :
       {std::tuple{Eigen::Vector2d(-1.0, 0.5), Eigen::Vector2d(0.3, -0.7), Eigen::Vector2d(1.0, 0.2)},
        std::tuple{Eigen::Vector2d(0.4, 2.0), Eigen::Vector2d(-2.0, 1.5), Eigen::Vector2d(-0.5, 0.8)},
        std::tuple{Eigen::Vector2d(2.5, -1.2), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.0, 0.0)}}) {
    Eigen::Vector2d acc;
    arm.forward_dynamics(q, v, tau, acc);
    const Eigen::Vector2d el = euler_lagrange_torque(a, q, v, acc);
    EXPECT_LT((el - tau).norm(), 1e-6 * (1.0 + tau.norm()))
        << "q = " << q.transpose() << ", τ = " << tau.transpose() << ", Euler-Lagrange τ = " << el.transpose();
  }
}

TEST(TwoLinkArm, EnergyIsConservedWithoutFrictionOrTorque) {
  TwoLinkArmParameters a;
  a.friction1 = a.friction2 = 0.0;
  a.qdot1 = 1.0;
  a.qdot2 = -2.0;
  TwoLinkArm arm(a);
  const auto energy = [&] {
    const Eigen::Vector2d q = arm.q(), v = arm.qdot();
    const double L = lagrangian(a, q, v);
    const double V =
        a.gravity * (a.m1 * a.lc1 * std::sin(q[0]) + a.m2 * (a.l1 * std::sin(q[0]) + a.lc2 * std::sin(q[0] + q[1])));
    return L + 2.0 * V;  // T + V = (T − V) + 2V
  };
  const double e0 = energy();
  for (int k = 0; k < 250; ++k) arm.step(Eigen::Vector2d::Zero(), 0.02);
  EXPECT_NEAR(energy(), e0, 1e-7 * std::abs(e0) + 1e-9);
  EXPECT_NEAR(arm.energy(), e0, 1e-7 * std::abs(e0) + 1e-9);
}

TEST(TwoLinkArm, ScheduledPayloadChangesDuringARunAndResetRestoresIt) {
  TwoLinkArmParameters a;
  TwoLinkArm arm(a);
  arm.schedule_change(1.0, "payload", 1.0);
  Eigen::VectorXd s(2);
  arm.step(Eigen::Vector2d::Zero(), 0.98);
  arm.signals(s);
  EXPECT_EQ(s[0], 0.0);
  arm.step(Eigen::Vector2d::Zero(), 0.04);
  arm.signals(s);
  EXPECT_EQ(s[0], 1.0);
  arm.reset(7);
  arm.signals(s);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(arm.q()[0], a.q1);
  EXPECT_THROW(arm.schedule_change(2.0, "mass3", 1.0), std::invalid_argument);
}

TEST(TwoLinkArm, ResetWithTheSameSeedGivesTheSameInitialState) {
  TwoLinkArm arm(TwoLinkArmParameters{});
  arm.set_initial_spread(0.05, 0.01);
  arm.reset(42);
  const Eigen::VectorXd q1 = arm.q();
  arm.reset(43);
  EXPECT_NE(arm.q(), q1);
  arm.reset(42);
  EXPECT_EQ(arm.q(), q1);
  EXPECT_LE((q1 - Eigen::Vector2d(-1.0, 0.5)).cwiseAbs().maxCoeff(), 0.05);
}

TEST(JointChain, GravityLoadEquilibriumAndSymmetricCoupling) {
  JointChainParameters p = JointChainParameters::uniform(3);
  p.load << 2.0, 2.0, 2.0;
  p.q0 << 0.3, 0.0, 0.0;
  JointChain chain(p);
  // A held torque equal to the load at q = 0.3 keeps joint 1 there (coupling 0).
  Eigen::Vector3d tau(2.0 * std::sin(0.3), 0.0, 0.0);
  for (int k = 0; k < 100; ++k) chain.step(tau, 0.02);
  EXPECT_NEAR(chain.q()[0], 0.3, 1e-12);
  // With coupling, an offset of the middle joint pulls both neighbours equally.
  p = JointChainParameters::uniform(3);
  p.coupling = 1.0;
  p.q0 << 0.0, 0.2, 0.0;
  JointChain coupled(p);
  coupled.step(Eigen::Vector3d::Zero(), 0.1);
  EXPECT_GT(coupled.q()[0], 0.0);
  EXPECT_NEAR(coupled.q()[0], coupled.q()[2], 1e-15);
  EXPECT_LT(coupled.q()[1], 0.2);
}

}  // namespace
}  // namespace mcnn::plants
