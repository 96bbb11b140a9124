// Per-call latency of the LWPR hot paths with Google Benchmark, on models trained on the benchmark
// problems (cross: ~56 fields, 2 inputs; 6-input: ~260 fields). The update benchmarks keep learning
// from the same distribution, so the model stays in its trained regime.
// Usage: mcnn_bench_lwpr_micro [--benchmark_repetitions=5 ...]
#include "mcnn/learning/lwpr_benchmarks.hpp"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

using namespace mcnn::learning;

namespace {

struct Problem {
  Lwpr model;
  std::vector<Eigen::VectorXd> x;
  std::vector<Eigen::VectorXd> y;
};

Problem make_problem(bool cross) {
  Problem p{cross ? Lwpr(cross_benchmark_parameters()) : Lwpr(six_input_benchmark_parameters()), {}, {}};
  if (cross) {
    (void)run_cross_benchmark(1, cross_benchmark_parameters(), &p.model);
  } else {
    (void)run_six_input_benchmark(1, six_input_benchmark_parameters(), 50000, &p.model);
  }
  std::mt19937_64 rng(1234);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = cross ? 2 : 6;
  for (int i = 0; i < 4096; ++i) {
    Eigen::VectorXd x(n), y(1);
    for (int j = 0; j < n; ++j) x[j] = u(rng);
    y[0] = cross ? cross_function(x[0], x[1]) : six_input_function(x);
    p.x.push_back(x);
    p.y.push_back(y);
  }
  return p;
}

Problem& problem(bool cross) {
  static Problem c = make_problem(true);
  static Problem s = make_problem(false);
  return cross ? c : s;
}

void BM_Update(benchmark::State& state) {
  Problem& p = problem(state.range(0) == 2);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.model.update(p.x[i], p.y[i]));
    i = (i + 1) & 4095;
  }
  state.counters["fields"] = p.model.num_receptive_fields(0);
}

void BM_Predict(benchmark::State& state) {
  Problem& p = problem(state.range(0) == 2);
  Eigen::VectorXd y(1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.model.predict(p.x[i], y));
    benchmark::DoNotOptimize(y.data());
    i = (i + 1) & 4095;
  }
}

void BM_PredictWithConfidence(benchmark::State& state) {
  Problem& p = problem(state.range(0) == 2);
  Eigen::VectorXd y(1), s(1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.model.predict_with_confidence(p.x[i], y, s));
    i = (i + 1) & 4095;
  }
}

void BM_PredictWithJacobian(benchmark::State& state) {
  Problem& p = problem(state.range(0) == 2);
  Eigen::VectorXd y(1);
  Eigen::MatrixXd J(1, state.range(0));
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.model.predict_with_jacobian(p.x[i], y, J));
    i = (i + 1) & 4095;
  }
}

}  // namespace

// Argument: input dimension (2 = cross, 6 = six-input problem).
BENCHMARK(BM_Update)->Arg(2)->Arg(6);
BENCHMARK(BM_Predict)->Arg(2)->Arg(6);
BENCHMARK(BM_PredictWithConfidence)->Arg(2)->Arg(6);
BENCHMARK(BM_PredictWithJacobian)->Arg(2)->Arg(6);
BENCHMARK_MAIN();
