// Using the cerebellar controller from your own control loop, without the experiment runner:
// a planar 2-link arm under gravity (docs/model.md §7's setting) tracks 0.25 Hz sinusoids at 50 Hz with the
// weak PID of the thesis, in architectures I–IV; prints the MAE of the position error per 4 s period.
//   build/examples/mcnn_example_arm2 [seconds=100]
#include <mcnn/control/cerebellar_controller.hpp>
#include <mcnn/control/presets.hpp>
#include <mcnn/plants/two_link_arm.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

using namespace mcnn;

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 100.0;
  const double dt = 0.02, period = 4.0;
  const auto planner = control::arm2_spec_reference();
  std::printf("2-link arm, %.0f s, final-period MAE [rad] (joint 1 / joint 2 / sum)\n", duration);
  for (auto a : {control::Architecture::feedback_only, control::Architecture::inverse, control::Architecture::forward,
                 control::Architecture::tandem}) {
    plants::TwoLinkArm arm(control::arm2_spec_plant());  // at q = (−1.0, 0.5), at rest
    control::CerebellarController controller(control::arm2_spec_setting(a), planner);
    Eigen::VectorXd tau(2), err_sum = Eigen::VectorXd::Zero(2), last = err_sum;
    int in_period = 0;
    const int ticks = static_cast<int>(std::lround(duration / dt));
    for (int k = 0; k < ticks; ++k) {
      const double t = k * dt;
      // Your robot loop: read the sensors, ask the controller, send the torques.
      const control::ControllerStatus s = controller.update(t, arm.q(), arm.qdot(), tau);
      if (!control::succeeded(s)) {
        std::printf("tick %d: %s\n", k, control::describe(s));
        return 1;
      }
      arm.step(tau, dt);
      err_sum += controller.signals().epsilon.cwiseAbs();
      if (++in_period == static_cast<int>(std::lround(period / dt))) {
        last = err_sum / in_period;
        err_sum.setZero();
        in_period = 0;
      }
    }
    std::printf("  %-4s %.3f / %.3f / %.3f\n", control::to_string(a).c_str(), last[0], last[1], last.sum());
  }
  return 0;
}
