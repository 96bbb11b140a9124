#pragma once
/// @file
/// What one repetition of an experiment preallocates, estimated from its configuration before
/// anything is allocated, by the key that sets each size. An experiment whose estimate is above
/// kMaxRepetitionBytes is refused when it is read, naming the key of the largest part and the estimate
/// (e.g. "sensors.delay: the experiment would need 16 GB per repetition").

#include "mcnn/experiments/experiment_config.hpp"

#include <string>
#include <vector>

namespace mcnn::experiments {

/// The most one repetition may preallocate [bytes]: each of `jobs` threads runs one at a time.
inline constexpr double kMaxRepetitionBytes = 4e9;

/// The most the per-repetition results of a run (MAE and |Δτ_c| per joint and period) may hold [bytes].
inline constexpr double kMaxResultBytes = 2e9;

struct MemoryPart {
  std::string key;     ///< the key whose value sets the size, e.g. "sensors.delay"
  double bytes = 0.0;  ///< estimate of the preallocated arrays (in double: any size can be asked about)
  std::string what;    ///< what is that large, e.g. "a delay line of 1e+09 ticks × 4 signals"
};

/// The parts of one repetition of `x` (N joints):
/// - each circuit the architecture uses: its LWPR granular layer (learning::Lwpr::preallocated_bytes),
///   key "controller.inverse" / "controller.forward";
/// - the PID's integral window: 2 N W doubles ("controller.pid.window");
/// - the sensor delay line: 2 N (d + 1) doubles ("sensors.delay");
/// - an analytic rigid-body plant's N × N matrices: 16 N² doubles ("plant.joints").
std::vector<MemoryPart> repetition_memory(const ExperimentConfig& x);

/// The results a run of `repetitions` keeps: 2 × repetitions × N × periods doubles.
double result_bytes(const ExperimentConfig& x, int repetitions);

/// Throws std::invalid_argument when one repetition of `x` would need more than kMaxRepetitionBytes
/// or `repetitions` of it more than kMaxResultBytes of results: "KEY: the experiment would need
/// 16 GB per repetition (WHAT: 16 GB); at most 4 GB". (experiment_from_yaml reports the same at the
/// key's line.)
void check_memory(const ExperimentConfig& x, int repetitions);

/// The message of check_memory for `x`, or "" when it fits; `key` is set to the key to blame.
std::string memory_problem(const ExperimentConfig& x, int repetitions, std::string& key);

}  // namespace mcnn::experiments
