// Closed loop on the 2-link arm with docs/model.md §7's setting: the cerebellum must correct the weak PID.
// (docs/model.md §7's prototype: final-period MAE after 100 s, I 0.571 / 0.500, IV 0.092 / 0.057 rad.)
#include "mcnn/control/presets.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <gtest/gtest.h>

namespace mcnn::control {
namespace {

/// MAE of |ε| per joint over the last 4 s period of a `seconds`-long run.
Eigen::VectorXd final_period_mae(Architecture a, double seconds) {
  plants::TwoLinkArm arm(arm2_spec_plant());
  CerebellarController c(arm2_spec_setting(a), arm2_spec_reference());
  Eigen::VectorXd tau(2), sum = Eigen::VectorXd::Zero(2);
  const int ticks = static_cast<int>(seconds / 0.02 + 0.5), last_period = 200;
  for (int k = 0; k < ticks; ++k) {
    EXPECT_TRUE(succeeded(c.update(k * 0.02, arm.q(), arm.qdot(), tau)));
    arm.step(tau, 0.02);
    if (k >= ticks - last_period) sum += c.signals().epsilon.cwiseAbs();
  }
  return sum / last_period;
}

TEST(ClosedLoop, TandemCerebellumHalvesThePidErrorOnEveryJointOfTheTwoLinkArm) {
  const Eigen::VectorXd pid_only = final_period_mae(Architecture::feedback_only, 100.0);
  const Eigen::VectorXd tandem = final_period_mae(Architecture::tandem, 100.0);
  EXPECT_NEAR(pid_only[0], 0.571, 0.01) << "the weak PID lets the arm sink (docs/model.md §7)";
  EXPECT_NEAR(pid_only[1], 0.500, 0.01);
  for (int n = 0; n < 2; ++n) EXPECT_LT(tandem[n], 0.5 * pid_only[n]) << "joint " << n + 1;
  EXPECT_LT(final_period_mae(Architecture::inverse, 100.0).sum(), pid_only.sum());
  EXPECT_LT(final_period_mae(Architecture::forward, 100.0).sum(), pid_only.sum());
}

}  // namespace
}  // namespace mcnn::control
