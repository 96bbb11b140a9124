#pragma once
/// @file
/// The standard benchmark problems of the LWPR literature, as reusable functions: used by the
/// benchmark program (bench/), the accuracy tests and the demo. Every random number comes from a
/// std::mt19937_64 seeded with `seed`.

#include "mcnn/learning/lwpr.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace mcnn::learning {

/// The 2-D "cross": y = max(exp(−10 x1²), exp(−50 x2²), 1.25 exp(−5 (x1² + x2²))).
double cross_function(double x1, double x2);

/// The 6-input test function: y = sin(x1) cos(x2) + 0.5 x3 x4 − 0.3 x5² + 0.2 sin(3 x6).
double six_input_function(const Eigen::Ref<const Eigen::VectorXd>& x);

/// Parameters of the reference library's own cross example: init_D = 50·I, init_alpha = 250,
/// w_gen = 0.2, everything else at the defaults (update_D on, diagonal metric, meta off).
LwprParameters cross_benchmark_parameters();

/// Library defaults for 6 inputs, 1 output, except init_D = 2·I.
LwprParameters six_input_benchmark_parameters();

/// Outcome of one benchmark run.
struct LwprBenchmarkResult {
  double test_mse = 0.0;     ///< mean squared error on the clean test set
  double test_nmse = 0.0;    ///< test_mse / variance of the clean test targets
  int receptive_fields = 0;  ///< fields at the end of training
  double update_us = 0.0;    ///< mean wall time of one update over the training stream (µs), fastest repetition
  double predict_us = 0.0;   ///< mean wall time of one predict over the test set (µs), fastest repetition
};

/// Cross: 20 rounds of 1000 samples, x ~ U[−1, 1]², noise ~ U[−0.05, 0.05]; test on the clean
/// 41 × 41 grid of step 0.05. `model`, if given, receives the trained model. The whole training and
/// test is run `repetitions` times from scratch on the same data; timings are the fastest repetition.
LwprBenchmarkResult run_cross_benchmark(std::uint64_t seed, const LwprParameters& params, Lwpr* model = nullptr,
                                        int repetitions = 1);

/// 6-input: `n_train` online updates, x ~ U[−1, 1]⁶, noise ~ N(0, 0.05²); test on 5000 fresh clean points.
LwprBenchmarkResult run_six_input_benchmark(std::uint64_t seed, const LwprParameters& params, int n_train = 50000,
                                            Lwpr* model = nullptr, int repetitions = 1);

}  // namespace mcnn::learning
