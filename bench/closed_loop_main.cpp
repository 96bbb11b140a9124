// Real-time factor of the 2-link-arm experiment (docs/model.md §7 setting) at 50 Hz, and the controller's
// share of each tick: per architecture, `runs` runs of `seconds` simulated seconds on one thread.
// Usage: mcnn_bench_closed_loop [seconds=100] [runs=5]
#include "mcnn/control/presets.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <vector>

using namespace mcnn;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 100.0;
  const int runs = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const int ticks = static_cast<int>(seconds / 0.02 + 0.5);
  fmt::print("2-link arm at 50 Hz, RK4 at 1 ms, {:.0f} s per run, best of {} runs\n", seconds, runs);
  fmt::print("{:<5} {:>18} {:>22} {:>22}\n", "arch", "real-time factor", "controller µs/tick", "plant µs/tick");
  for (auto a : {control::Architecture::feedback_only, control::Architecture::inverse, control::Architecture::forward,
                 control::Architecture::tandem}) {
    double best_total = 1e300, best_ctrl = 1e300, best_plant = 1e300;
    for (int r = 0; r < runs; ++r) {
      plants::TwoLinkArm arm(control::arm2_spec_plant());
      control::CerebellarController c(control::arm2_spec_setting(a), control::arm2_spec_reference());
      Eigen::VectorXd tau(2);
      double ctrl = 0.0, plant = 0.0;
      const auto t0 = Clock::now();
      for (int k = 0; k < ticks; ++k) {
        const auto a0 = Clock::now();
        if (!control::succeeded(c.update(k * 0.02, arm.q(), arm.qdot(), tau))) return 1;
        const auto a1 = Clock::now();
        arm.step(tau, 0.02);
        const auto a2 = Clock::now();
        ctrl += std::chrono::duration<double>(a1 - a0).count();
        plant += std::chrono::duration<double>(a2 - a1).count();
      }
      best_total = std::min(best_total, std::chrono::duration<double>(Clock::now() - t0).count());
      best_ctrl = std::min(best_ctrl, ctrl);
      best_plant = std::min(best_plant, plant);
    }
    fmt::print("{:<5} {:>17.0f}x {:>22.2f} {:>22.2f}\n", control::to_string(a), seconds / best_total,
               1e6 * best_ctrl / ticks, 1e6 * best_plant / ticks);
  }
  return 0;
}
