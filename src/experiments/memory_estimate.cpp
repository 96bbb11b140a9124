#include "mcnn/experiments/memory_estimate.hpp"

#include "mcnn/cerebellum/circuit_parameters.hpp"
#include "mcnn/control/architecture.hpp"
#include "mcnn/learning/lwpr.hpp"

#include <fmt/format.h>

#include <stdexcept>
#include <tuple>

namespace mcnn::experiments {

std::vector<MemoryPart> repetition_memory(const ExperimentConfig& x) {
  const double N = x.joints, d = sizeof(double);
  std::vector<MemoryPart> parts;
  for (const auto& [role, key, circuit] :
       {std::tuple{control::CircuitRole::inverse, "controller.inverse", &x.controller.inverse_circuit},
        std::tuple{control::CircuitRole::forward, "controller.forward", &x.controller.forward_circuit}}) {
    if (!x.controller.uses(role)) continue;
    double bytes = 32.0 * circuit->joints * circuit->channels * d;  // weights, signals
    std::string what = fmt::format("a circuit of {} joints", circuit->joints);
    if (circuit->granular == cerebellum::kLwprGranular) {
      bytes += learning::Lwpr::preallocated_bytes(circuit->lwpr);
      what = fmt::format("an LWPR granular layer of {} inputs × {} outputs × {} receptive fields", circuit->lwpr.n_in,
                         circuit->lwpr.n_out, circuit->lwpr.capacity);
    }
    parts.push_back({key, bytes, what});
  }
  parts.push_back({"controller.pid.window", 2.0 * N * x.controller.pid.window * d,
                   fmt::format("a PID integral window of {} samples × {} joints", x.controller.pid.window, x.joints)});
  parts.push_back({"sensors.delay", 2.0 * N * (x.sensors.delay + 1.0) * d,
                   fmt::format("a delay line of {} ticks × {} signals", x.sensors.delay + 1, 2 * x.joints)});
  parts.push_back(
      {"plant.joints", 16.0 * N * N * d, fmt::format("the plant's matrices of {} × {}", x.joints, x.joints)});
  return parts;
}

std::string memory_problem(const ExperimentConfig& x, int repetitions, std::string& key) {
  const std::vector<MemoryPart> parts = repetition_memory(x);
  double total = 0.0;
  const MemoryPart* largest = &parts.front();
  for (const MemoryPart& p : parts) {
    total += p.bytes;
    if (p.bytes > largest->bytes) largest = &p;
  }
  if (total > kMaxRepetitionBytes) {
    key = largest->key;
    return fmt::format("the experiment would need {:.3g} GB per repetition ({}: {:.3g} GB); at most {:g} GB",
                       total / 1e9, largest->what, largest->bytes / 1e9, kMaxRepetitionBytes / 1e9);
  }
  const double results = result_bytes(x, repetitions);
  if (results > kMaxResultBytes) {
    key = "repetitions";
    return fmt::format("{} repetitions of {} joints × {} MAE periods would keep {:.3g} GB of results; at most {:g} GB",
                       repetitions, x.joints, mae_periods(x), results / 1e9, kMaxResultBytes / 1e9);
  }
  return "";
}

void check_memory(const ExperimentConfig& x, int repetitions) {
  std::string key;
  const std::string problem = memory_problem(x, repetitions, key);
  if (!problem.empty()) throw std::invalid_argument(key + ": " + problem);
}

double result_bytes(const ExperimentConfig& x, int repetitions) {
  return 2.0 * repetitions * x.joints * mae_periods(x) * static_cast<double>(sizeof(double));
}

}  // namespace mcnn::experiments
