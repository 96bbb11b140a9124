// The MuJoCo iCub wrist task (the shipped Appendix-C files, case A: ball) at 50 Hz: real-time factor
// on one thread and the split of each tick between the controller (architectures I–IV, LWPR
// included) and the plant (20 MuJoCo steps of 1 ms with the ball); the controller's mean and
// 99th-percentile tick against the 20 ms budget. Best of `runs` runs of 80 s, no logging.
// Usage: mcnn_bench_icub [runs=3]
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/experiments/experiment_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

using namespace mcnn;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  const int runs = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  fmt::print("iCub wrist + tray + ball (MuJoCo 2.2.2, Euler 1 ms), 50 Hz, 80 s per run, best of {} runs, one thread\n",
             runs);
  fmt::print("{:<5} {:>17} {:>20} {:>20} {:>20} {:>16}\n", "arch", "real-time factor", "controller µs/tick",
             "controller p99 µs", "plant µs/tick", "fields/output");
  for (const char* a : {"I", "II", "III", "IV"}) {
    const experiments::ExperimentConfig x =
        experiments::load_experiment(std::string(MCNN_SOURCE_DIR "/examples/icub/appendix_c/arch") + a + "_caseA.yaml");
    const int ticks = static_cast<int>(x.duration / x.dt + 0.5);
    double best_total = 1e300, best_ctrl = 1e300, best_plant = 1e300, best_p99 = 1e300;
    int fields = 0;
    for (int r = 0; r < runs; ++r) {
      auto plant = x.make_plant();
      plant->reset(1);
      control::CerebellarController c(x.controller, x.reference);
      Eigen::VectorXd tau(plant->joints());
      std::vector<double> tick_s(static_cast<std::size_t>(ticks));
      double plant_s = 0.0;
      const auto t0 = Clock::now();
      for (int k = 0; k < ticks; ++k) {
        const auto a0 = Clock::now();
        if (!control::succeeded(c.update(k * x.dt, plant->q(), plant->qdot(), tau))) return 1;
        const auto a1 = Clock::now();
        plant->step(tau, x.dt);
        const auto a2 = Clock::now();
        tick_s[static_cast<std::size_t>(k)] = std::chrono::duration<double>(a1 - a0).count();
        plant_s += std::chrono::duration<double>(a2 - a1).count();
      }
      best_total = std::min(best_total, std::chrono::duration<double>(Clock::now() - t0).count());
      double ctrl_s = 0.0;
      for (const double s : tick_s) ctrl_s += s;
      std::sort(tick_s.begin(), tick_s.end());
      best_ctrl = std::min(best_ctrl, ctrl_s);
      best_p99 = std::min(best_p99, tick_s[static_cast<std::size_t>(0.99 * (ticks - 1))]);
      best_plant = std::min(best_plant, plant_s);
      const cerebellum::Circuit* circuit = c.forward_circuit() ? c.forward_circuit() : c.inverse_circuit();
      fields = circuit ? circuit->state().units[0] : 0;
    }
    fmt::print("{:<5} {:>16.0f}x {:>20.2f} {:>20.2f} {:>20.1f} {:>16}\n", a, x.duration / best_total,
               1e6 * best_ctrl / ticks, 1e6 * best_p99, 1e6 * best_plant / ticks, fields);
  }
  return 0;
}
