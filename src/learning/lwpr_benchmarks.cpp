#include "mcnn/learning/lwpr_benchmarks.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace mcnn::learning {

double cross_function(double x1, double x2) {
  return std::max({std::exp(-10.0 * x1 * x1), std::exp(-50.0 * x2 * x2), 1.25 * std::exp(-5.0 * (x1 * x1 + x2 * x2))});
}

double six_input_function(const Eigen::Ref<const Eigen::VectorXd>& x) {
  return std::sin(x[0]) * std::cos(x[1]) + 0.5 * x[2] * x[3] - 0.3 * x[4] * x[4] + 0.2 * std::sin(3.0 * x[5]);
}

LwprParameters cross_benchmark_parameters() {
  LwprParameters p = LwprParameters::defaults(2, 1);
  p.set_init_D_spherical(50.0);
  p.set_init_alpha(250.0);
  p.w_gen = 0.2;
  return p;
}

LwprParameters six_input_benchmark_parameters() {
  LwprParameters p = LwprParameters::defaults(6, 1);
  p.set_init_D_spherical(2.0);
  return p;
}

namespace {
using Clock = std::chrono::steady_clock;

void check(LwprStatus s) {
  if (!succeeded(s)) throw std::runtime_error(describe(s));
}

/// Trains a fresh model on (X, y) column by column and tests it on (Xt, yt), `repetitions` times on
/// the same data; accuracy is that of the (identical, deterministic) runs, timings are the fastest
/// pass, which removes most of the noise of a shared machine.
LwprBenchmarkResult train_and_test(const LwprParameters& params, const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                   const Eigen::MatrixXd& Xt, const Eigen::VectorXd& yt, int repetitions, Lwpr* out) {
  LwprBenchmarkResult r;
  r.update_us = r.predict_us = std::numeric_limits<double>::infinity();
  Eigen::VectorXd yi(1), yp(1);
  for (int rep = 0; rep < std::max(1, repetitions); ++rep) {
    Lwpr model(params);
    const auto t0 = Clock::now();
    for (Eigen::Index i = 0; i < X.cols(); ++i) {
      yi[0] = y[i];
      check(model.update(X.col(i), yi));
    }
    const auto t1 = Clock::now();
    double sse = 0.0;
    for (Eigen::Index i = 0; i < Xt.cols(); ++i) {
      check(model.predict(Xt.col(i), yp));
      sse += (yp[0] - yt[i]) * (yp[0] - yt[i]);
    }
    const auto t2 = Clock::now();
    r.test_mse = sse / static_cast<double>(Xt.cols());
    const double mean = yt.mean();
    const double var = (yt.array() - mean).square().mean();
    r.test_nmse = r.test_mse / var;
    r.receptive_fields = model.num_receptive_fields(0);
    r.update_us = std::min(r.update_us,
                           std::chrono::duration<double, std::micro>(t1 - t0).count() / static_cast<double>(X.cols()));
    r.predict_us = std::min(
        r.predict_us, std::chrono::duration<double, std::micro>(t2 - t1).count() / static_cast<double>(Xt.cols()));
    if (out && rep + 1 >= repetitions) *out = std::move(model);
  }
  return r;
}
}  // namespace

LwprBenchmarkResult run_cross_benchmark(std::uint64_t seed, const LwprParameters& params, Lwpr* out, int repetitions) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), unoise(-0.05, 0.05);
  const int n_train = 20 * 1000;
  Eigen::MatrixXd X(2, n_train);
  Eigen::VectorXd y(n_train);
  for (int i = 0; i < n_train; ++i) {
    X(0, i) = ux(rng);
    X(1, i) = ux(rng);
    y[i] = cross_function(X(0, i), X(1, i)) + unoise(rng);
  }
  Eigen::MatrixXd Xt(2, 41 * 41);
  Eigen::VectorXd yt(41 * 41);
  for (int a = 0; a < 41; ++a) {
    for (int b = 0; b < 41; ++b) {
      const int i = a * 41 + b;
      Xt(0, i) = -1.0 + 0.05 * a;
      Xt(1, i) = -1.0 + 0.05 * b;
      yt[i] = cross_function(Xt(0, i), Xt(1, i));
    }
  }
  return train_and_test(params, X, y, Xt, yt, repetitions, out);
}

LwprBenchmarkResult run_six_input_benchmark(std::uint64_t seed, const LwprParameters& params, int n_train, Lwpr* out,
                                            int repetitions) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::MatrixXd X(6, n_train);
  Eigen::VectorXd y(n_train);
  for (int i = 0; i < n_train; ++i) {
    for (int j = 0; j < 6; ++j) X(j, i) = ux(rng);
    y[i] = six_input_function(X.col(i)) + noise(rng);
  }
  const int n_test = 5000;
  Eigen::MatrixXd Xt(6, n_test);
  Eigen::VectorXd yt(n_test);
  for (int i = 0; i < n_test; ++i) {
    for (int j = 0; j < 6; ++j) Xt(j, i) = ux(rng);
    yt[i] = six_input_function(Xt.col(i));
  }
  return train_and_test(params, X, y, Xt, yt, repetitions, out);
}

}  // namespace mcnn::learning
