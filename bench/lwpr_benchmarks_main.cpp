// Runs the LWPR benchmark problems (cross, 6-input) for several seeds and prints, per problem, the
// median over seeds of test MSE, nMSE, receptive fields, µs per update and µs per predict.
// Usage: mcnn_bench_lwpr [n_seeds=3] [--json]
#include "mcnn/learning/lwpr_benchmarks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace mcnn::learning;

namespace {
constexpr int kRepetitions = 5;  // timing passes per seed; the fastest counts

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Summary {
  std::string name;
  double mse, nmse, rfs, update_us, predict_us;
};

Summary run(const std::string& name, int seeds, const std::function<LwprBenchmarkResult(std::uint64_t)>& f) {
  std::vector<double> mse, nmse, rfs, up, pr;
  for (int s = 1; s <= seeds; ++s) {
    const LwprBenchmarkResult r = f(static_cast<std::uint64_t>(s));
    mse.push_back(r.test_mse);
    nmse.push_back(r.test_nmse);
    rfs.push_back(r.receptive_fields);
    up.push_back(r.update_us);
    pr.push_back(r.predict_us);
  }
  return {name, median(mse), median(nmse), median(rfs), median(up), median(pr)};
}
}  // namespace

int main(int argc, char** argv) {
  int seeds = 3;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else {
      seeds = std::max(1, std::atoi(argv[i]));
    }
  }
  std::vector<Summary> out;
  out.push_back(run("cross", seeds, [](std::uint64_t s) {
    return run_cross_benchmark(s, cross_benchmark_parameters(), nullptr, kRepetitions);
  }));
  out.push_back(run("six_input", seeds, [](std::uint64_t s) {
    return run_six_input_benchmark(s, six_input_benchmark_parameters(), 50000, nullptr, kRepetitions);
  }));
  if (json) {
    fmt::print("{{");
    for (std::size_t i = 0; i < out.size(); ++i) {
      const auto& r = out[i];
      fmt::print(
          "{}\"{}\": {{\"test_mse\": {:.6g}, \"test_nmse\": {:.6g}, \"receptive_fields\": {}, \"update_us\": {:.4g}, "
          "\"predict_us\": {:.4g}}}",
          i ? ", " : "", r.name, r.mse, r.nmse, r.rfs, r.update_us, r.predict_us);
    }
    fmt::print(", \"seeds\": {}}}\n", seeds);
    return 0;
  }
  fmt::print("median over {} seeds (timings: fastest of {} passes per seed)\n{:<10} {:>10} {:>8} {:>6} {:>11} {:>12}\n",
             seeds, kRepetitions, "problem", "test MSE", "nMSE", "RFs", "update µs", "predict µs");
  for (const auto& r : out) {
    fmt::print("{:<10} {:>10.5f} {:>8.4f} {:>6} {:>11.3f} {:>12.3f}\n", r.name, r.mse, r.nmse, r.rfs, r.update_us,
               r.predict_us);
  }
  return 0;
}
