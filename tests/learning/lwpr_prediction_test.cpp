// Prediction: Jacobian, confidence, maximum activation, the untrusted-offset option, and rejection
// of invalid input without side effects.
#include "learning/lwpr_test_support.hpp"
#include "mcnn/learning/lwpr_benchmarks.hpp"

#include <cmath>
#include <limits>
#include <random>

namespace mcnn::learning {
namespace {
using testing::predict1;
using testing::update1;
using testing::vec;

Lwpr trained_cross(bool diag_only) {
  LwprParameters p = cross_benchmark_parameters();
  p.diag_only = diag_only;
  p.norm_in << 2.0, 0.5;  // non-trivial scaling, to exercise the chain rule
  Lwpr m(p);
  (void)run_cross_benchmark(5, p, &m);
  return m;
}

void expect_jacobian_matches_finite_differences(const Lwpr& m) {
  Eigen::VectorXd y(1), yp(1), ym(1);
  Eigen::MatrixXd J(1, 2);
  for (const Eigen::Vector2d& x0 :
       {Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(-0.55, 0.4), Eigen::Vector2d(0.8, 0.75)}) {
    ASSERT_EQ(m.predict_with_jacobian(x0, y, J), LwprStatus::ok);
    EXPECT_DOUBLE_EQ(y[0], predict1(m, x0));
    for (int j = 0; j < 2; ++j) {
      const double h = 1e-6;
      Eigen::Vector2d xp = x0, xm = x0;
      xp[j] += h;
      xm[j] -= h;
      const double fd = (predict1(m, xp) - predict1(m, xm)) / (2.0 * h);
      EXPECT_NEAR(J(0, j), fd, 1e-5 * (1.0 + std::abs(fd))) << "x = " << x0.transpose() << ", j = " << j;
    }
  }
}

TEST(LwprPrediction, JacobianMatchesCentralDifferencesDiagonalMetric) {
  expect_jacobian_matches_finite_differences(trained_cross(true));
}

TEST(LwprPrediction, JacobianMatchesCentralDifferencesFullMetric) {
  expect_jacobian_matches_finite_differences(trained_cross(false));
}

TEST(LwprPrediction, ConfidenceIsFiniteOnTheDataAndInfiniteFarAway) {
  const Lwpr m = trained_cross(true);
  Eigen::VectorXd y(1), s(1);
  ASSERT_EQ(m.predict_with_confidence(vec({0.2, 0.3}), y, s), LwprStatus::ok);
  EXPECT_DOUBLE_EQ(y[0], predict1(m, vec({0.2, 0.3})));
  EXPECT_GT(s[0], 0.0);
  EXPECT_LT(s[0], 0.5);  // the training noise is U(±0.05): σ is of that order, not of the signal
  ASSERT_EQ(m.predict_with_confidence(vec({40.0, 40.0}), y, s), LwprStatus::ok);
  EXPECT_EQ(y[0], 0.0);
  EXPECT_EQ(s[0], std::numeric_limits<double>::infinity());
}

TEST(LwprPrediction, MaximumActivationOfASingleFieldIsItsKernel) {
  LwprParameters p = LwprParameters::defaults(2, 1);
  p.set_init_D_diagonal(vec({4.0, 1.0}));
  Lwpr m(p);
  update1(m, vec({0.5, -0.5}), 1.0);
  Eigen::VectorXd y(1), w(1);
  ASSERT_EQ(m.predict(vec({0.75, 0.0}), y, w, 0.001), LwprStatus::ok);
  // q = 4·0.25² + 1·0.5² = 0.5 → w = exp(−0.25)
  EXPECT_NEAR(w[0], std::exp(-0.25), 1e-15);
}

TEST(LwprPrediction, UntrustedOffsetsPredictTheLocalMeanInsteadOfZero) {
  LwprParameters p = LwprParameters::defaults(1, 1);
  p.set_init_D_spherical(0.01);
  p.update_D = false;
  Lwpr reference(p);
  p.untrusted_offsets = true;
  Lwpr extended(p);
  for (Lwpr* m : {&reference, &extended}) {
    update1(*m, vec({0.0}), 5.0);
    update1(*m, vec({0.1}), 7.0);  // 1 update < 2·n_in: not trustworthy yet
  }
  EXPECT_EQ(predict1(reference, vec({0.05})), 0.0);
  // β0 after creation at y=5 and one update with y=7 at w ≈ 1: (λ·1e−10·5 + w·7)/(λ·1e−10 + w) ≈ 7.
  EXPECT_NEAR(predict1(extended, vec({0.05})), testing::field0(extended, 0).beta0(), 0.0);
  EXPECT_NEAR(predict1(extended, vec({0.05})), 7.0, 1e-9);
}

TEST(LwprPrediction, NearestOffsetPredictsTheNearestTrustworthyFieldsOffsetWhereNoFieldIsActive) {
  // Narrow fields (D = 100: w = exp(−50 (x − c)²)) at x = 0 (y = 2) and x = 1 (y = 5), each made by
  // one sample and trustworthy after 5 more (n_data > 2·n_in before an update), and one at x = 2 made
  // by one sample (y = 9), not trustworthy.
  LwprParameters p = LwprParameters::defaults(1, 1);
  p.set_init_D_spherical(100.0);
  p.update_D = false;
  Lwpr reference(p);
  p.nearest_offset = true;
  Lwpr extended(p);
  for (Lwpr* m : {&reference, &extended}) {
    for (int k = 0; k < 6; ++k) {
      update1(*m, vec({0.0}), 2.0);
      update1(*m, vec({1.0}), 5.0);
    }
    update1(*m, vec({2.0}), 9.0);
    ASSERT_EQ(m->num_receptive_fields(0), 3);
  }
  const auto offset_at = [&](double centre) {
    for (int k = 0; k < 3; ++k) {
      const ReceptiveFieldSummary f = extended.receptive_field(0, k);
      if (f.center[0] == centre) return f.offset;
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  ASSERT_NEAR(offset_at(1.0), 5.0, 1e-12);
  ASSERT_NEAR(offset_at(0.0), 2.0, 1e-12);
  // Inside a field both predict the same; at x = 3 (q ≥ 100, w ≤ e^−50: none active) the reference
  // predicts 0 and the extension the offset of the field at 1, skipping the untrusted one at 2; at
  // x = −1, the field at 0.
  EXPECT_EQ(predict1(extended, vec({0.98})), predict1(reference, vec({0.98})));
  EXPECT_EQ(predict1(reference, vec({3.0})), 0.0);
  EXPECT_EQ(predict1(extended, vec({3.0})), offset_at(1.0));
  EXPECT_EQ(predict1(extended, vec({-1.0})), offset_at(0.0));
  // The other prediction calls agree: the same value, no confidence (σ = ∞) and a zero slope.
  Eigen::VectorXd y(1), sigma(1);
  Eigen::MatrixXd jacobian(1, 1);
  ASSERT_EQ(extended.predict_with_confidence(vec({3.0}), y, sigma), LwprStatus::ok);
  EXPECT_EQ(y[0], offset_at(1.0));
  EXPECT_EQ(sigma[0], std::numeric_limits<double>::infinity());
  ASSERT_EQ(extended.predict_with_jacobian(vec({3.0}), y, jacobian), LwprStatus::ok);
  EXPECT_EQ(y[0], offset_at(1.0));
  EXPECT_EQ(jacobian(0, 0), 0.0);
  // With no trustworthy field at all it predicts 0, as the reference.
  Lwpr fresh(p);
  update1(fresh, vec({0.0}), 3.0);
  EXPECT_EQ(predict1(fresh, vec({3.0})), 0.0);
}

/// Trains `fused` with update(x, y, y_after) and `plain` with update(x, y) then predict(x) on the same
/// seeded stream; the predictions and the models must agree bit for bit at every step.
void expect_fused_update_predicts_as_predict_after_update(LwprParameters p, int steps) {
  Lwpr fused(p), plain(p);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(p.n_in), y(p.n_out), y_fused(p.n_out), y_plain(p.n_out);
  for (int t = 0; t < steps; ++t) {
    for (int j = 0; j < p.n_in; ++j) x[j] = u(rng);
    for (int i = 0; i < p.n_out; ++i) y[i] = std::sin(2.0 * x[0] + i) * std::cos(x[p.n_in - 1]) + 0.05 * u(rng);
    ASSERT_TRUE(succeeded(fused.update(x, y, y_fused)));
    ASSERT_TRUE(succeeded(plain.update(x, y)));
    ASSERT_EQ(plain.predict(x, y_plain), LwprStatus::ok);
    for (int i = 0; i < p.n_out; ++i) ASSERT_EQ(y_fused[i], y_plain[i]) << "step " << t << ", output " << i;
  }
  EXPECT_GT(fused.num_receptive_fields(0), 3);  // fields were created along the way
  EXPECT_EQ(fused.to_binary(), plain.to_binary());
}

TEST(LwprPrediction, TheUpdatesOwnPredictionEqualsPredictAfterTheUpdateBitForBit) {
  LwprParameters p = cross_benchmark_parameters();  // 2 inputs, diagonal metric, compiled dimension
  expect_fused_update_predicts_as_predict_after_update(p, 3000);
  p.diag_only = false;  // full metric
  p.untrusted_offsets = true;
  expect_fused_update_predicts_as_predict_after_update(p, 1500);
  LwprParameters q = LwprParameters::defaults(9, 2);  // a run-time dimension, two outputs, the nearest-offset fallback
  q.init_D = Eigen::MatrixXd::Identity(9, 9) * 2.0;
  q.init_alpha = Eigen::MatrixXd::Constant(9, 9, 50.0);
  q.nearest_offset = true;
  q.max_fields = 12;
  expect_fused_update_predicts_as_predict_after_update(q, 1500);
  // A wrong-sized prediction vector is refused before the model changes.
  Lwpr m(p);
  Eigen::VectorXd y_after(2);
  EXPECT_EQ(m.update(vec({0.1, 0.2}), vec({1.0}), y_after), LwprStatus::wrong_output_size);
  EXPECT_EQ(m.n_data(), 0);
}

TEST(LwprPrediction, InvalidInputIsRejectedAndLeavesTheModelUntouched) {
  Lwpr m = trained_cross(true);
  const Eigen::VectorXd probe = vec({0.3, -0.1});
  const double before = predict1(m, probe);
  const auto n_data = m.n_data();
  const int fields = m.num_receptive_fields(0);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd y1(1), y2(2);
  y1 << 1.0;
  y2 << 1.0, 2.0;
  EXPECT_EQ(m.update(vec({0.1}), y1), LwprStatus::wrong_input_size);
  EXPECT_EQ(m.update(vec({0.1, 0.2}), y2), LwprStatus::wrong_output_size);
  EXPECT_EQ(m.update(vec({nan, 0.2}), y1), LwprStatus::non_finite_input);
  EXPECT_EQ(m.update(vec({0.1, inf}), y1), LwprStatus::non_finite_input);
  y1 << nan;
  EXPECT_EQ(m.update(vec({0.1, 0.2}), y1), LwprStatus::non_finite_output);
  y1 << -inf;
  EXPECT_EQ(m.update(vec({0.1, 0.2}), y1), LwprStatus::non_finite_output);
  EXPECT_EQ(m.predict(vec({nan, 0.0}), y1), LwprStatus::non_finite_input);
  EXPECT_EQ(m.predict(vec({0.0, 0.0, 0.0}), y1), LwprStatus::wrong_input_size);
  EXPECT_EQ(m.predict(vec({0.0, 0.0}), y2), LwprStatus::wrong_output_size);
  Eigen::MatrixXd J(2, 2);
  EXPECT_EQ(m.predict_with_jacobian(vec({0.0, 0.0}), y1, J), LwprStatus::wrong_output_size);
  EXPECT_EQ(m.n_data(), n_data);
  EXPECT_EQ(m.num_receptive_fields(0), fields);
  EXPECT_EQ(predict1(m, probe), before);  // bit for bit
  EXPECT_STREQ(describe(LwprStatus::non_finite_input), "input vector contains NaN or Inf");
}

}  // namespace
}  // namespace mcnn::learning
