// Latency of one tick of the two-circuit tandem network (a forward and an inverse circuit, each with
// its LWPR granular layer; docs/model.md §5): N joints, C = 2 channels, D = 2N mossy fibres per circuit,
// fed with 0.25 Hz sinusoidal joint signals sampled at 50 Hz. Each tick of the network is one tick
// of the forward circuit followed by one of the inverse circuit, as in scheme IV.
// Reports median, 99th percentile and mean over `ticks` timed ticks after a warm-up, for each granular
// layout (all_inputs: one layer sees all 2N inputs; per_joint: joint n's layer sees inputs n and N + n)
// and regressor (lwpr; rff_rls with F features per layer, default rule).
// Usage: mcnn_bench_cerebellum [ticks=20000] [--json] [--joints 3,7,14] [--layout all_inputs|per_joint|both]
//                              [--granular lwpr|rff_rls|both] [--features 100]
#include "mcnn/cerebellum/network.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace mcnn::cerebellum;

namespace {

struct Setup {
  GranularLayout layout = GranularLayout::all_inputs;
  std::string granular = "lwpr";
  int features = 100;
};

struct Result {
  Setup setup;
  int joints;
  double median_us, p99_us, mean_us;
  int fields_forward, fields_inverse;
};

Result run(int N, int ticks, const Setup& setup) {
  CircuitParameters forward = CircuitParameters::make(N, 2, 2 * N);
  forward.granular = setup.granular;
  forward.granular_layout = setup.layout;
  if (setup.granular == "rff_rls") forward.granular_settings = fmt::format(R"({{"features": {}}})", setup.features);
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
  return {setup,
          N,
          sorted[sorted.size() / 2],
          sorted[static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1))],
          mean,
          net.circuit(0).state().units.maxCoeff(),
          net.circuit(1).state().units.maxCoeff()};
}

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    out.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int ticks = 20000, features = 100;
  bool json = false;
  std::string joints = "3,7,14", layouts = "all_inputs", granulars = "lwpr";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--json") {
      json = true;
    } else if (a == "--joints" && has_value) {
      joints = argv[++i];
    } else if (a == "--layout" && has_value) {
      layouts = argv[++i];
      if (layouts == "both") layouts = "all_inputs,per_joint";
    } else if (a == "--granular" && has_value) {
      granulars = argv[++i];
      if (granulars == "both") granulars = "lwpr,rff_rls";
    } else if (a == "--features" && has_value) {
      features = std::max(2, std::atoi(argv[++i]) / 2 * 2);
    } else {
      ticks = std::max(100, std::atoi(argv[i]));
    }
  }
  std::vector<Result> results;
  for (const std::string& g : split(granulars)) {
    for (const std::string& l : split(layouts)) {
      Setup setup;
      setup.granular = g;
      setup.features = features;
      if (!mcnn::io::enum_from_name(l, setup.layout)) {
        fmt::print(stderr, "--layout: expected all_inputs, per_joint or both (got {})\n", l);
        return 2;
      }
      for (const std::string& n : split(joints))
        results.push_back(run(std::max(1, std::atoi(n.c_str())), ticks, setup));
    }
  }
  if (json) {
    fmt::print("[");
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      fmt::print(
          "{}{{\"granular\": \"{}\", \"layout\": \"{}\", \"features\": {}, \"joints\": {}, \"median_us\": {:.3f}, "
          "\"p99_us\": {:.3f}, \"mean_us\": {:.3f}, \"units_forward\": {}, \"units_inverse\": {}}}",
          i ? ", " : "", r.setup.granular, mcnn::io::enum_name(r.setup.layout), r.setup.features, r.joints, r.median_us,
          r.p99_us, r.mean_us, r.fields_forward, r.fields_inverse);
    }
    fmt::print("]\n");
    return 0;
  }
  fmt::print("tandem network tick (forward + inverse circuit, C = 2, D = 2N), {} timed ticks\n", ticks);
  fmt::print("{:>8} {:>11} {:>6} {:>12} {:>10} {:>10} {:>22}\n", "granular", "layout", "joints", "median µs", "p99 µs",
             "mean µs", "units/output fwd, inv");
  for (const Result& r : results) {
    fmt::print("{:>8} {:>11} {:>6} {:>12.2f} {:>10.2f} {:>10.2f} {:>14}, {}\n", r.setup.granular,
               mcnn::io::enum_name(r.setup.layout), r.joints, r.median_us, r.p99_us, r.mean_us, r.fields_forward,
               r.fields_inverse);
  }
  return 0;
}
