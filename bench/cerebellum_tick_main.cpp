// Latency of one tick of the two-circuit tandem network (a forward and an inverse circuit, each with
// its LWPR granular layer; docs/model.md §5): N joints, C = 2 channels, D = 2N mossy fibres per circuit,
// fed with 0.25 Hz sinusoidal joint signals sampled at 50 Hz. Each tick of the network is one tick
// of the forward circuit followed by one of the inverse circuit, as in scheme IV.
// Reports median, 99th percentile and mean over `ticks` timed ticks after a warm-up.
// Usage: mcnn_bench_cerebellum [ticks=20000] [--json]
#include "mcnn/cerebellum/network.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <vector>

using namespace mcnn::cerebellum;

namespace {

struct Result {
  int joints;
  double median_us, p99_us, mean_us;
  int fields_forward, fields_inverse;
};

Result run(int N, int ticks) {
  CircuitParameters forward = CircuitParameters::make(N, 2, 2 * N);
  // Input scale and metric chosen so that each output grows ≈ 30 receptive fields on this stream.
  forward.lwpr.set_init_D_spherical(90.0);
  forward.lwpr.capacity = 128;
  for (auto& j : forward.joint) j.range_signal = {-1.2, 1.2};
  CircuitParameters inverse = forward;
  for (auto& j : inverse.joint) j.range_signal = {-0.065, 0.065};
  Network net({forward, inverse});
  Eigen::VectorXd mf_f(2 * N), mf_i(2 * N), teach_f(N), teach_i(N), dq(N), tau(N);
  Eigen::MatrixXd e_f(N, 2), e_i(N, 2);
  const double dt = 0.02, w = 2.0 * M_PI * 0.25;
  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(ticks));
  const int warmup = 3000;
  for (int k = 0; k < warmup + ticks; ++k) {
    const double t = k * dt;
    for (int n = 0; n < N; ++n) {
      const double qdot_r = 0.3 * w * std::cos(w * t + n);
      const double qdot = qdot_r + 0.05 * std::sin(3.0 * w * t + 0.5 * n);
      const double tau_prev = 0.2 * std::sin(w * t + 0.3 * n);
      mf_f[n] = qdot_r;
      mf_f[N + n] = tau_prev;
      teach_f[n] = qdot;
      mf_i[n] = qdot_r;
      mf_i[N + n] = qdot;
      teach_i[n] = tau_prev;
      e_f(n, 0) = e_i(n, 0) = 0.1 * std::sin(w * t + n);  // position error
      e_f(n, 1) = e_i(n, 1) = qdot_r - qdot;              // velocity error
    }
    const auto t0 = std::chrono::steady_clock::now();
    const CircuitStatus a = net.circuit(0).tick(mf_f, teach_f, e_f, dq);
    e_i.col(1) += dq;  // the inverse circuit sees e_tot = e_fb + Δq̇_c
    const CircuitStatus b = net.circuit(1).tick(mf_i, teach_i, e_i, tau);
    const auto t1 = std::chrono::steady_clock::now();
    if (!succeeded(a) || !succeeded(b)) {
      fmt::print(stderr, "tick {} rejected: {} / {}\n", k, describe(a), describe(b));
      std::exit(1);
    }
    if (k >= warmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
  }
  std::vector<double> sorted = us;
  std::sort(sorted.begin(), sorted.end());
  double mean = 0.0;
  for (double v : us) mean += v;
  mean /= static_cast<double>(us.size());
  return {N,
          sorted[sorted.size() / 2],
          sorted[static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1))],
          mean,
          net.circuit(0).state().units.maxCoeff(),
          net.circuit(1).state().units.maxCoeff()};
}

}  // namespace

int main(int argc, char** argv) {
  int ticks = 20000;
  bool json = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--json") == 0) {
      json = true;
    } else {
      ticks = std::max(100, std::atoi(argv[i]));
    }
  }
  std::vector<Result> results;
  for (int N : {3, 7, 14}) results.push_back(run(N, ticks));
  if (json) {
    fmt::print("[");
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      fmt::print(
          "{}{{\"joints\": {}, \"median_us\": {:.3f}, \"p99_us\": {:.3f}, \"mean_us\": {:.3f}, \"fields_forward\": {}, "
          "\"fields_inverse\": {}}}",
          i ? ", " : "", r.joints, r.median_us, r.p99_us, r.mean_us, r.fields_forward, r.fields_inverse);
    }
    fmt::print("]\n");
    return 0;
  }
  fmt::print("tandem network tick (forward + inverse circuit, C = 2, D = 2N, LWPR granular layers), {} timed ticks\n",
             ticks);
  fmt::print("{:>6} {:>12} {:>10} {:>10} {:>22}\n", "joints", "median µs", "p99 µs", "mean µs",
             "fields/output fwd, inv");
  for (const Result& r : results) {
    fmt::print("{:>6} {:>12.2f} {:>10.2f} {:>10.2f} {:>14}, {}\n", r.joints, r.median_us, r.p99_us, r.mean_us,
               r.fields_forward, r.fields_inverse);
  }
  return 0;
}
