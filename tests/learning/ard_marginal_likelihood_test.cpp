// rff_rls's marginal-likelihood rule (docs/model.md §2.3): the GP's negative log marginal
// likelihood against a direct evaluation of its formula, its gradient against central finite
// differences, and the fit's relevance detection (an input the output does not depend on gets a far
// longer length scale) through RffRls's calibration.
#include "learning/ard_marginal_likelihood.hpp"
#include "mcnn/learning/rff_rls.hpp"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <Eigen/Dense>

#include <cmath>
#include <numbers>
#include <random>

namespace mcnn::learning {
namespace {

struct Problem {
  Eigen::MatrixXd Z, Y;
};

/// B samples of z ∈ U[−1, 1]^3 with two outputs depending on z_1 and z_2 only.
Problem problem(int B, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Problem p{Eigen::MatrixXd(3, B), Eigen::MatrixXd(2, B)};
  for (int b = 0; b < B; ++b) {
    for (int d = 0; d < 3; ++d) p.Z(d, b) = u(rng);
    p.Y(0, b) = std::sin(2.0 * p.Z(0, b)) + 0.05 * u(rng);
    p.Y(1, b) = p.Z(1, b) * p.Z(0, b) + 0.05 * u(rng);
  }
  return p;
}

TEST(ArdMarginalLikelihood, ValueIsTheGaussianLogDensityOfEachOutput) {
  const Problem p = problem(12, 3);
  Eigen::VectorXd theta(5);
  theta << std::log(0.7), std::log(1.3), std::log(2.0), std::log(1.1), std::log(0.2);
  // Direct: K from its definition, then Σ_j ½ yᵀK⁻¹y + ½ log det K + (B/2) log 2π by a full-pivot LU.
  Eigen::MatrixXd K(12, 12);
  const Eigen::Vector3d ell(0.7, 1.3, 2.0);
  for (int a = 0; a < 12; ++a)
    for (int b = 0; b < 12; ++b)
      K(a, b) = 1.21 * std::exp(-0.5 * (p.Z.col(a) - p.Z.col(b)).cwiseQuotient(ell).squaredNorm()) +
                (a == b ? 0.04 + 1e-8 : 0.0);
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  double expected = 0.0;
  for (int j = 0; j < 2; ++j) {
    const Eigen::VectorXd y = p.Y.row(j).transpose();
    expected += 0.5 * y.dot(lu.solve(y)) + 0.5 * std::log(lu.determinant()) + 6.0 * std::log(2.0 * std::numbers::pi);
  }
  EXPECT_NEAR(detail::ard_negative_log_likelihood(p.Z, p.Y, theta, nullptr), expected, 1e-9 * std::abs(expected));
}

TEST(ArdMarginalLikelihood, GradientMatchesCentralDifferences) {
  const Problem p = problem(25, 5);
  Eigen::VectorXd theta(5);
  theta << std::log(0.5), std::log(1.5), 0.2, -0.1, std::log(0.3);
  Eigen::VectorXd gradient;
  detail::ard_negative_log_likelihood(p.Z, p.Y, theta, &gradient);
  ASSERT_EQ(gradient.size(), 5);
  for (int k = 0; k < 5; ++k) {
    const double h = 1e-5;
    Eigen::VectorXd up = theta, down = theta;
    up[k] += h;
    down[k] -= h;
    const double numeric = (detail::ard_negative_log_likelihood(p.Z, p.Y, up, nullptr) -
                            detail::ard_negative_log_likelihood(p.Z, p.Y, down, nullptr)) /
                           (2.0 * h);
    EXPECT_NEAR(gradient[k], numeric, 1e-5 * std::max(1.0, std::abs(numeric))) << "θ_" << k;
  }
}

TEST(ArdMarginalLikelihood, TheFitLowersTheCostKeepsFixedCoordinatesAndFindsTheIrrelevantInput) {
  const Problem p = problem(150, 11);
  Eigen::VectorXd start = Eigen::VectorXd::Zero(5);
  start[4] = std::log(0.2);
  Eigen::Array<bool, Eigen::Dynamic, 1> free(5);
  free << true, true, true, true, true;
  const Eigen::VectorXd fitted = detail::fit_ard(p.Z, p.Y, start, free, 80);
  EXPECT_LT(detail::ard_negative_log_likelihood(p.Z, p.Y, fitted, nullptr),
            detail::ard_negative_log_likelihood(p.Z, p.Y, start, nullptr) - 10.0);
  EXPECT_GT(fitted[2] - std::max(fitted[0], fitted[1]), std::log(5.0))
      << "z_3 is irrelevant: its length scale must end at least 5× the others'";
  free[1] = false;
  const Eigen::VectorXd held = detail::fit_ard(p.Z, p.Y, start, free, 20);
  EXPECT_EQ(held[1], start[1]);
}

// Through the layer: calibrating on 150 samples, the rule gives the irrelevant input the longest
// length scale, keeps a given one, and learns the function better than the median rule.
TEST(ArdMarginalLikelihood, RffRlsCalibratesItsLengthScalesByTheRule) {
  RffRlsParameters p = RffRlsParameters::defaults(3, 2);
  p.features = 200;
  p.calibration = 150;
  p.length_scale_rule = LengthScaleRule::marginal_likelihood;
  p.likelihood_iterations = 60;
  RffRlsParameters given = p;
  given.length_scale[1] = 0.9;
  RffRlsParameters median = p;
  median.length_scale_rule = LengthScaleRule::median;
  RffRls fitted(p), fixed(given), heuristic(median);
  const Problem train = problem(1500, 21), test = problem(300, 22);
  for (int b = 0; b < 1500; ++b) {
    for (RffRls* m : {&fitted, &fixed, &heuristic})
      ASSERT_EQ(m->update(train.Z.col(b), train.Y.col(b)), LwprStatus::ok);
  }
  ASSERT_TRUE(fitted.calibrated());
  EXPECT_GT(fitted.length_scale()[2], 5.0 * fitted.length_scale()[0]);
  EXPECT_EQ(fixed.length_scale()[1], 0.9);
  const auto mse = [&](const RffRls& m) {
    double sum = 0.0;
    Eigen::VectorXd y(2);
    for (int b = 0; b < 300; ++b) {
      m.predict(test.Z.col(b), y);
      sum += (y - test.Y.col(b)).squaredNorm();
    }
    return sum / 300.0;
  };
  EXPECT_LT(mse(fitted), mse(heuristic));
  RffRlsParameters bad = p;
  bad.calibration = 0;
  bad.length_scale.setConstant(1.0);
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// likelihood_samples M < B: the fit sees every ⌈B/M⌉-th calibration sample, standardised by the
// scales of all B, from the median rule's values; M ≥ B is M = 0, all of them.
TEST(ArdMarginalLikelihood, ASubsampledFitUsesEveryStrideThCalibrationSample) {
  const int B = 150;
  RffRlsParameters p = RffRlsParameters::defaults(3, 2);
  p.features = 20;
  p.calibration = B;
  p.length_scale_rule = LengthScaleRule::marginal_likelihood;
  p.likelihood_iterations = 30;
  RffRlsParameters sub = p, all_again = p, median = p;
  sub.likelihood_samples = 50;  // stride 3: samples 0, 3, …, 147
  all_again.likelihood_samples = B;
  median.length_scale_rule = LengthScaleRule::median;
  RffRls full(p), fitted(sub), same(all_again), heuristic(median);
  const Problem train = problem(B, 31);
  for (int b = 0; b < B; ++b) {
    for (RffRls* m : {&full, &fitted, &same, &heuristic})
      ASSERT_EQ(m->update(train.Z.col(b), train.Y.col(b)), LwprStatus::ok);
  }
  EXPECT_EQ(same.length_scale(), full.length_scale());
  // The expected fit, built here from the data: the inputs' population standard deviations, the
  // outputs' scales and the median rule's length scales as the start.
  Eigen::VectorXd s(3);
  for (int d = 0; d < 3; ++d) {
    const Eigen::ArrayXd row = train.Z.row(d).transpose().array();
    s[d] = std::sqrt((row - row.mean()).square().mean());
  }
  Eigen::MatrixXd Z(3, 50), Y(2, 50);
  for (int j = 0; j < 50; ++j) {
    Z.col(j) = s.cwiseInverse().cwiseProduct(train.Z.col(3 * j));
    Y.col(j) = heuristic.output_scale().cwiseInverse().cwiseProduct(train.Y.col(3 * j) - heuristic.output_mean());
  }
  Eigen::VectorXd theta(5);
  theta.head(3) = heuristic.length_scale().cwiseQuotient(s).array().log().matrix();
  theta[3] = 0.0;
  theta[4] = std::log(p.noise);
  theta = detail::fit_ard(Z, Y, theta, Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(5, true), 30);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(fitted.length_scale()[d], std::exp(theta[d]) * s[d], 1e-9 * fitted.length_scale()[d]) << d;
    EXPECT_GT(std::abs(fitted.length_scale()[d] - full.length_scale()[d]), 1e-6) << d;  // not all samples
  }
}

// When the fit's B × B matrices cannot be allocated (here 10⁶ samples: 8·10¹² bytes, with the address
// space capped at 16 GiB so that it fails whatever the kernel's overcommit policy), the layer keeps the
// median rule's length scales and says so.
TEST(ArdMarginalLikelihood, AFitThatCannotAllocateKeepsTheMedianRuleAndSaysSo) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer aborts on an allocation this large instead of failing it";
#endif
  RffRlsParameters p = RffRlsParameters::defaults(1, 1);
  p.features = 10;
  p.calibration = 1000000;
  p.length_scale_rule = LengthScaleRule::marginal_likelihood;
  p.likelihood_samples = 0;  // all 10⁶: the B × B matrices
  RffRlsParameters median = p;
  median.length_scale_rule = LengthScaleRule::median;
  RffRls fitted(p), heuristic(median);
  EXPECT_EQ(fitted.length_scale_rule_applied(), LengthScaleRule::marginal_likelihood);  // asked for, not yet run
  Eigen::VectorXd x(1), y(1);
  for (int b = 0; b + 1 < p.calibration; ++b) {
    x[0] = std::sin(0.001 * b);
    y[0] = x[0] * x[0];
    ASSERT_EQ(fitted.update(x, y), LwprStatus::ok);
    ASSERT_EQ(heuristic.update(x, y), LwprStatus::ok);
  }
  rlimit was{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &was), 0);
  rlimit capped = was;
  capped.rlim_cur = std::min<rlim_t>(was.rlim_cur, rlim_t{16} << 30);
  ASSERT_EQ(setrlimit(RLIMIT_AS, &capped), 0);
  x[0] = 0.5;
  y[0] = 0.25;
  const LwprStatus last = fitted.update(x, y);  // the B-th sample: the fit runs, and fails to allocate
  setrlimit(RLIMIT_AS, &was);
  ASSERT_EQ(last, LwprStatus::ok);
  ASSERT_EQ(heuristic.update(x, y), LwprStatus::ok);
  ASSERT_TRUE(fitted.calibrated());
  EXPECT_EQ(fitted.length_scale_rule_applied(), LengthScaleRule::median);
  EXPECT_EQ(heuristic.length_scale_rule_applied(), LengthScaleRule::median);
  EXPECT_EQ(fitted.length_scale()[0], heuristic.length_scale()[0]);
  EXPECT_GT(fitted.length_scale()[0], 0.0);
}

}  // namespace
}  // namespace mcnn::learning
