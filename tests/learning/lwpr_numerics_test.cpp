// Numerical safety: long, badly scaled streams never produce NaN or Inf in predictions or state.
#include "learning/lwpr_geometry.hpp"
#include "learning/lwpr_test_support.hpp"

#include <array>
#include <cmath>
#include <random>

namespace mcnn::learning {
namespace {

/// True if every number in the model's state is finite.
bool state_is_finite(const Lwpr& m) {
  const LwprState& st = m.state();
  for (const OutputFields& of : st.outputs) {
    const std::size_t n = static_cast<std::size_t>(of.count);
    for (std::size_t i = 0; i < n * static_cast<std::size_t>(st.layout.stride); ++i) {
      if (!std::isfinite(of.blocks[i])) return false;
    }
    for (std::size_t i = 0; i < n * static_cast<std::size_t>(st.n_metric); ++i) {
      if (!std::isfinite(of.metric[i])) return false;
    }
  }
  return true;
}

/// Streams `steps` samples whose inputs span scales 1e−3 … 1e2 (unnormalised: the default norm_in
/// is 1) and whose output mixes 1e4-sized and 1e−3-sized terms, with bursts of outliers, repeated
/// inputs and a constant input dimension; checks predictions and state along the way.
void run_badly_scaled_stream(LwprParameters p, int steps) {
  Lwpr m(p);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::VectorXd x(4), y(1), yp(1), sigma(1);
  Eigen::MatrixXd J(1, 4);
  for (int t = 0; t < steps; ++t) {
    if (t % 1000 < 50) {
      // repeated identical input (degenerate statistics)
      x << 1e-3 * 0.3, 0.5, 1e2 * 0.25, 7.0;
    } else {
      x << 1e-3 * u(rng), u(rng), 1e2 * u(rng), 7.0;
    }
    y << 1e4 * std::sin(x[1]) + 1e-3 * x[0] + 0.01 * x[2] + (t % 997 == 0 ? 1e6 : 10.0 * noise(rng));
    ASSERT_TRUE(succeeded(m.update(x, y))) << t;
    if (t % 97 == 0) {
      ASSERT_EQ(m.predict(x, yp), LwprStatus::ok);
      ASSERT_TRUE(std::isfinite(yp[0])) << t;
      ASSERT_EQ(m.predict_with_confidence(x, yp, sigma), LwprStatus::ok);
      ASSERT_FALSE(std::isnan(sigma[0])) << t;
      ASSERT_EQ(m.predict_with_jacobian(x, yp, J), LwprStatus::ok);
      ASSERT_TRUE(J.allFinite()) << t;
    }
  }
  EXPECT_TRUE(state_is_finite(m));
  EXPECT_EQ(m.field_resets(), 0);
}

TEST(LwprNumerics, BadlyScaledStreamStaysFiniteDiagonalMetric) {
  LwprParameters p = LwprParameters::defaults(4, 1);
  p.set_init_D_spherical(1.0);
  run_badly_scaled_stream(p, 20000);
}

TEST(LwprNumerics, BadlyScaledStreamStaysFiniteFullMetricWithMeta) {
  LwprParameters p = LwprParameters::defaults(4, 1);
  p.set_init_D_spherical(1.0);
  p.diag_only = false;
  p.meta = true;
  p.w_prune = 0.9;
  run_badly_scaled_stream(p, 20000);
}

TEST(LwprNumerics, HugeValuesNeverLeakNonFiniteNumbers) {
  // Values near the limits of double overflow the statistics (w·e² ~ 1e300+): affected fields are
  // re-initialised instead of producing NaN, and predictions stay finite.
  LwprParameters p = LwprParameters::defaults(1, 1);
  p.set_init_D_spherical(1e-300);
  Lwpr m(p);
  Eigen::VectorXd x(1), y(1), yp(1);
  for (int t = 0; t < 200; ++t) {
    x << (t % 2 ? 1e150 : -1e150);
    y << (t % 3 ? 1e300 : -1e300);
    ASSERT_TRUE(succeeded(m.update(x, y)));
    ASSERT_EQ(m.predict(x, yp), LwprStatus::ok);
    ASSERT_TRUE(std::isfinite(yp[0])) << t;
  }
  EXPECT_TRUE(state_is_finite(m));
}

// The sums over the inputs (detail::sum_terms, docs/benchmarks.md): in index order up to 8 terms,
// four interleaved partial sums beyond. A cancellation that the two orders round differently shows which
// order ran: 1e16 + 1 rounds to 1e16 (the spacing of doubles there is 2), so summed in order
// 1e16, 1, 1, 1, −1e16 gives 0, while the partial sums (1e16 − 1e16) + 1 + 1 + 1 give the exact 3.
TEST(LwprSums, UpToEightTermsRunInOrderAndBeyondInFourPartialSums) {
  const std::array<double, 9> t{1e16, 1.0, 1.0, 1.0, -1e16, 0.0, 0.0, 0.0, 0.0};
  const auto term = [&t](int j) { return t[static_cast<std::size_t>(j)]; };
  EXPECT_EQ(detail::sum_terms<8>(8, 0.0, term), 0.0);  // ((((1e16 + 1) + 1) + 1) − 1e16) + 0 + 0 + 0
  EXPECT_EQ(detail::sum_terms<0>(8, 0.0, term), 0.0);
  EXPECT_EQ(detail::sum_terms<0>(9, 0.0, term), 3.0);  // lanes: 1e16 − 1e16 + 0, 1 + 0, 1 + 0, 1 + 0
  EXPECT_EQ(detail::sum_terms<0>(9, 2.0, term),
            5.0);  // init joins lane 0: (2 + 1e16) − 1e16 = 2 (0.5 would round away)

  // Compile-time and run-time dimensions add the same terms in the same order: equal bits.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  std::array<double, 21> a{}, b{};
  for (std::size_t j = 0; j < a.size(); ++j) {
    a[j] = g(rng) * std::pow(10.0, static_cast<double>(j % 5));
    b[j] = g(rng);
  }
  EXPECT_EQ(detail::dot<21>(a.data(), b.data(), 21), detail::dot<0>(a.data(), b.data(), 21));
  double in_order = 0.0;
  for (int j = 0; j < 7; ++j) in_order += a[static_cast<std::size_t>(j)] * b[static_cast<std::size_t>(j)];
  EXPECT_EQ(detail::dot<7>(a.data(), b.data(), 7), in_order);
  // Beyond 8 terms the result is the exact dot product to within the rounding bound n·ε·Σ|a_j b_j|.
  long double exact = 0.0L, magnitude = 0.0L;
  for (std::size_t j = 0; j < a.size(); ++j) {
    exact += static_cast<long double>(a[j]) * static_cast<long double>(b[j]);
    magnitude += std::fabs(static_cast<long double>(a[j]) * static_cast<long double>(b[j]));
  }
  EXPECT_NEAR(detail::dot<21>(a.data(), b.data(), 21), static_cast<double>(exact),
              21.0 * 2.3e-16 * static_cast<double>(magnitude));
}

}  // namespace
}  // namespace mcnn::learning
