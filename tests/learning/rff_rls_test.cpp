// Random-feature RLS (docs/model.md §2.3): the feature map against the Gaussian kernel it
// approximates, the recursive solution against the batch ridge solution computed independently,
// the calibration rule against a brute-force median, bad input, exact save/load and determinism.
#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/cerebellum/rff_rls_granular_layer.hpp"
#include "mcnn/learning/rff_rls.hpp"
#include "../data/learning/fixture_stream.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace mcnn::learning {
namespace {

RffRlsParameters given_scales(int n_in, int n_out, int features, double ell) {
  RffRlsParameters p = RffRlsParameters::defaults(n_in, n_out);
  p.features = features;
  p.calibration = 0;
  p.length_scale.setConstant(ell);
  return p;
}

/// Samples x ~ U[-1, 1]^D and y = f(x) with two smooth outputs.
struct Stream {
  std::mt19937_64 rng{7};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  Eigen::VectorXd x(int D) {
    Eigen::VectorXd v(D);
    for (int d = 0; d < D; ++d) v[d] = u(rng);
    return v;
  }
  static Eigen::VectorXd f(const Eigen::VectorXd& x) {
    Eigen::VectorXd y(2);
    y << std::sin(2.0 * x[0]) + 0.5 * x[1], 3.0 + std::cos(x[0] * x[1]);
    return y;
  }
};

TEST(RffRls, FeaturesHaveUnitNormAndApproximateTheGaussianKernel) {
  const RffRls m(given_scales(3, 1, 2000, 0.7));
  const Eigen::Vector3d a(0.1, -0.3, 0.5), b(0.4, 0.2, 0.1);
  const Eigen::VectorXd pa = m.features(a), pb = m.features(b);
  EXPECT_NEAR(pa.squaredNorm(), 1.0, 1e-12);                            // (2/F) Σ (cos² + sin²) over F/2 frequencies
  const double exact = std::exp(-0.5 * ((a - b) / 0.7).squaredNorm());  // 0.7261
  // Monte Carlo error of F/2 = 1000 frequencies: std ≤ 1/√(2·1000) ≈ 0.022; 3 standard deviations.
  EXPECT_NEAR(pa.dot(pb), exact, 0.067);
}

/// W of the batch problem min Σ β^(T−t) ‖y_t − Wᵀφ_t‖² + β^T λ ‖W‖², from the normal equations.
Eigen::MatrixXd batch_ridge(const std::vector<Eigen::VectorXd>& phi, const std::vector<Eigen::VectorXd>& y,
                            double lambda, double beta, Eigen::MatrixXd* gram) {
  const Eigen::Index F = phi[0].size(), N = y[0].size();
  const auto T = static_cast<int>(phi.size());
  Eigen::MatrixXd A = std::pow(beta, T) * lambda * Eigen::MatrixXd::Identity(F, F);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(F, N);
  for (int t = 0; t < T; ++t) {
    const double w = std::pow(beta, T - 1 - t);
    A += w * phi[t] * phi[t].transpose();
    b += w * phi[t] * y[t].transpose();
  }
  *gram = A;
  return A.ldlt().solve(b);
}

void expect_exact_rls(RlsSolver solver, double beta) {
  RffRlsParameters p = given_scales(2, 2, 40, 0.8);
  p.noise = 0.3;
  p.forgetting = beta;
  p.solver = solver;
  RffRls m(p);
  Stream s;
  std::vector<Eigen::VectorXd> phi, y;
  for (int t = 0; t < 300; ++t) {
    const Eigen::VectorXd x = s.x(2);
    phi.push_back(m.features(x));
    y.push_back(Stream::f(x));
    ASSERT_EQ(m.update(x, y.back()), LwprStatus::ok);
  }
  Eigen::MatrixXd gram;
  const Eigen::MatrixXd W = batch_ridge(phi, y, 0.09, beta, &gram);
  EXPECT_LT((m.weights() - W).norm(), 1e-8 * W.norm()) << "solver " << static_cast<int>(solver) << " β " << beta;
  EXPECT_LT((m.gram() - gram).norm(), 1e-9 * gram.norm());
  Eigen::VectorXd yp(2);
  const Eigen::Vector2d x(0.2, -0.6);
  ASSERT_EQ(m.predict(x, yp), LwprStatus::ok);
  EXPECT_NEAR(yp[0], W.col(0).dot(m.features(x)), 1e-9);
}

TEST(RffRls, TheRecursiveSolutionIsTheBatchRidgeSolution) {
  expect_exact_rls(RlsSolver::cholesky, 1.0);
  expect_exact_rls(RlsSolver::covariance, 1.0);
  expect_exact_rls(RlsSolver::cholesky, 0.99);
  expect_exact_rls(RlsSolver::covariance, 0.99);
}

TEST(RffRls, CalibrationSetsTheMedianHeuristicAndReplaysTheStoredSamples) {
  RffRlsParameters p = RffRlsParameters::defaults(2, 2);
  p.features = 30;
  p.calibration = 40;
  p.median_factor = 0.5;
  p.length_scale[1] = 0.25;  // given: kept
  p.calibration_predictor = CalibrationPredictor::mean;
  RffRls m(p);
  Stream s;
  std::vector<Eigen::VectorXd> xs, ys;
  Eigen::VectorXd yp(2), mean = Eigen::VectorXd::Zero(2);
  for (int t = 0; t < 40; ++t) {
    xs.push_back(3.0 * s.x(2));
    ys.push_back(Stream::f(xs.back()));
    ASSERT_EQ(m.update(xs.back(), ys.back()), LwprStatus::ok);
    mean += ys.back();
    ASSERT_EQ(m.predict(xs.back(), yp), LwprStatus::ok);
    if (t < 39) {
      EXPECT_LT((yp - mean / (t + 1)).norm(), 1e-12);  // the running mean while calibrating
    }
  }
  ASSERT_TRUE(m.calibrated());
  EXPECT_EQ(m.samples_learned(), 0);
  // Independently: spreads, the median distance of standardised pairs, output mean and spread.
  Eigen::Vector2d sd, my, sy;
  for (int d = 0; d < 2; ++d) {
    double a = 0, q = 0, ay = 0, qy = 0;
    for (int t = 0; t < 40; ++t) {
      a += xs[t][d], q += xs[t][d] * xs[t][d], ay += ys[t][d], qy += ys[t][d] * ys[t][d];
    }
    sd[d] = std::sqrt(q / 40 - (a / 40) * (a / 40));
    my[d] = ay / 40;
    sy[d] = std::sqrt(qy / 40 - my[d] * my[d]);
  }
  std::vector<double> dist;
  for (int i = 0; i < 40; ++i)
    for (int j = i + 1; j < 40; ++j) dist.push_back((xs[i] - xs[j]).cwiseQuotient(sd).norm());
  std::sort(dist.begin(), dist.end());
  const double median = dist[dist.size() / 2];  // 780 pairs: the upper median, as nth_element picks
  EXPECT_NEAR(m.length_scale()[0], 0.5 * median * sd[0], 1e-9);
  EXPECT_EQ(m.length_scale()[1], 0.25);
  EXPECT_LT((m.output_mean() - my).norm(), 1e-9);
  EXPECT_LT((m.output_scale() - sy).norm(), 1e-9);
  // 40 further samples: each learned with one stored sample, so all 80 are in W.
  for (int t = 0; t < 40; ++t) {
    xs.push_back(3.0 * s.x(2));
    ys.push_back(Stream::f(xs.back()));
    ASSERT_EQ(m.update(xs.back(), ys.back()), LwprStatus::ok);
  }
  EXPECT_EQ(m.samples_learned(), 80);
  std::vector<Eigen::VectorXd> phi, yt;
  for (int t = 0; t < 40; ++t) {  // the order they were learned in: new 40+t, then stored t
    for (const int k : {40 + t, t}) {
      phi.push_back(m.features(xs[k]));
      yt.push_back((ys[k] - my).cwiseQuotient(sy));
    }
  }
  Eigen::MatrixXd gram;
  const Eigen::MatrixXd W = batch_ridge(phi, yt, p.noise * p.noise, 1.0, &gram);
  EXPECT_LT((m.weights() - W).norm(), 1e-8 * W.norm());
}

TEST(RffRls, LearnsASmoothFunction) {
  RffRls m(RffRlsParameters::defaults(2, 2));  // the defaults: F = 500, calibrated scales
  Stream s;
  Eigen::VectorXd yp(2);
  for (int t = 0; t < 3000; ++t) {
    const Eigen::VectorXd x = s.x(2);
    ASSERT_EQ(m.update(x, Stream::f(x)), LwprStatus::ok);
  }
  double sse = 0.0, var = 0.0;
  for (int t = 0; t < 500; ++t) {
    const Eigen::VectorXd x = s.x(2), y = Stream::f(x);
    ASSERT_EQ(m.predict(x, yp), LwprStatus::ok);
    sse += (yp - y).squaredNorm();
    var += (y - Eigen::Vector2d(0.0, 3.0 + 0.86)).squaredNorm();  // rough spread, for scale only
  }
  EXPECT_LT(sse / var, 0.01);
}

TEST(RffRls, BadInputIsRejectedAndLeavesTheModelUnchanged) {
  RffRls m(given_scales(2, 1, 20, 1.0));
  const std::string before = m.to_binary();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd y1(1), y2(2);
  y1 << 1.0;
  EXPECT_EQ(m.update(Eigen::Vector3d(0, 0, 0), y1), LwprStatus::wrong_input_size);
  EXPECT_EQ(m.update(Eigen::Vector2d(0, 0), y2), LwprStatus::wrong_output_size);
  EXPECT_EQ(m.update(Eigen::Vector2d(nan, 0), y1), LwprStatus::non_finite_input);
  y1 << std::numeric_limits<double>::infinity();
  EXPECT_EQ(m.update(Eigen::Vector2d(0, 0), y1), LwprStatus::non_finite_output);
  EXPECT_EQ(m.predict(Eigen::Vector2d(0, nan), y1), LwprStatus::non_finite_input);
  EXPECT_EQ(m.predict(Eigen::Vector2d(0, 0), y2), LwprStatus::wrong_output_size);
  EXPECT_EQ(m.to_binary(), before);
}

TEST(RffRls, BadSettingsAreNamed) {
  const auto error_of = [](auto change) {
    RffRlsParameters p = RffRlsParameters::defaults(2, 1);
    change(p);
    try {
      RffRls m(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error_of([](RffRlsParameters& p) { p.features = 0; }), "rff_rls features must be in [2, 20000] (got 0)");
  EXPECT_EQ(error_of([](RffRlsParameters& p) { p.features = 51; }),
            "rff_rls features must be even: F/2 frequencies, a cos and a sin each (got 51)");
  EXPECT_EQ(error_of([](RffRlsParameters& p) { p.length_scale[1] = -1; }),
            "rff_rls length_scale[2] must be finite and >= 0 (got -1)");
  EXPECT_EQ(error_of([](RffRlsParameters& p) { p.calibration = 0; }),
            "rff_rls length_scale[1] must be > 0 when calibration is 0: nothing would set it (got 0)");
  EXPECT_EQ(error_of([](RffRlsParameters& p) {
              p.length_scale.resize(3);
              p.length_scale.setOnes();
            }),
            "rff_rls length_scale: expected 2 entries, got 3");
  EXPECT_EQ(error_of([](RffRlsParameters& p) { p.forgetting = 0; }), "rff_rls forgetting must be in (0, 1] (got 0)");
  EXPECT_EQ(error_of([](RffRlsParameters& p) { p.noise = std::nan(""); }),
            "rff_rls noise must be finite and > 0 (got nan)");
}

TEST(RffRls, TheLinearCalibrationPredictorIsTheRidgeSolutionAndChangesNothingLearned) {
  RffRlsParameters p = RffRlsParameters::defaults(3, 2);
  p.features = 30;
  p.calibration = 25;
  p.calibration_predictor = CalibrationPredictor::mean;
  RffRlsParameters q = p;
  q.calibration_predictor = CalibrationPredictor::linear;
  RffRls mean_model(p), linear_model(q);
  Stream s;
  std::vector<Eigen::VectorXd> xs, ys;
  Eigen::VectorXd y_mean(2), y_linear(2);
  // Inputs far from the origin and of unequal scales; the outputs are Stream::f of the rescaled input.
  const Eigen::Vector3d scale(40.0, 1.0, 0.01);
  const auto far_input = [&] {
    Eigen::VectorXd x = s.x(3);
    x[0] = 40.0 + 10.0 * x[0];
    x[2] *= 0.01;
    return x;
  };
  for (int t = 0; t < 24; ++t) {
    const Eigen::VectorXd x = far_input();
    xs.push_back(x);
    ys.push_back(Stream::f(x.cwiseQuotient(scale)));
    ASSERT_EQ(mean_model.update(x, ys.back()), LwprStatus::ok);
    ASSERT_EQ(linear_model.update(x, ys.back()), LwprStatus::ok);
    // Independently, in batch: centre the samples so far, V = (XcᵀXc + I)⁻¹ XcᵀYc, ŷ = ȳ + Vᵀ(x − x̄).
    const int n = t + 1;
    Eigen::MatrixXd X(n, 3), Y(n, 2);
    for (int i = 0; i < n; ++i) X.row(i) = xs[i].transpose(), Y.row(i) = ys[i].transpose();
    const Eigen::RowVectorXd x_bar = X.colwise().mean(), y_bar = Y.colwise().mean();
    const Eigen::MatrixXd Xc = X.rowwise() - x_bar, Yc = Y.rowwise() - y_bar;
    const Eigen::MatrixXd V = (Xc.transpose() * Xc + Eigen::MatrixXd::Identity(3, 3)).ldlt().solve(Xc.transpose() * Yc);
    const Eigen::Vector3d probe(45.0, -0.3, 0.004);
    const Eigen::VectorXd expected = y_bar.transpose() + V.transpose() * (probe - x_bar.transpose());
    ASSERT_EQ(linear_model.predict(probe, y_linear), LwprStatus::ok);
    EXPECT_LT((y_linear - expected).norm(), 1e-10 * (1.0 + expected.norm())) << "t " << t;
  }
  // On new inputs from the same stream, the ridge fit predicts far better than the running mean (y_1 is
  // 0.5 x_2 + sin(2 x_1 / 40): mostly linear).
  ASSERT_FALSE(linear_model.calibrated());
  double se_mean = 0.0, se_linear = 0.0;
  for (int t = 0; t < 50; ++t) {
    const Eigen::VectorXd x = far_input();
    const Eigen::VectorXd truth = Stream::f(x.cwiseQuotient(scale));
    ASSERT_EQ(mean_model.predict(x, y_mean), LwprStatus::ok);
    ASSERT_EQ(linear_model.predict(x, y_linear), LwprStatus::ok);
    se_mean += (y_mean - truth).squaredNorm();
    se_linear += (y_linear - truth).squaredNorm();
  }
  EXPECT_LT(se_linear, 0.5 * se_mean);
  // The predictor serves predictions only: after calibration both models hold the same bits.
  for (int t = 0; t < 60; ++t) {
    const Eigen::VectorXd x = s.x(3);
    ASSERT_EQ(mean_model.update(x, Stream::f(x)), LwprStatus::ok);
    ASSERT_EQ(linear_model.update(x, Stream::f(x)), LwprStatus::ok);
    ASSERT_EQ(mean_model.predict(x, y_mean), LwprStatus::ok);
    ASSERT_EQ(linear_model.predict(x, y_linear), LwprStatus::ok);
    ASSERT_EQ(y_mean, y_linear) << "t " << t;
  }
  EXPECT_EQ(mean_model.weights(), linear_model.weights());
  EXPECT_EQ(mean_model.length_scale(), linear_model.length_scale());
}

TEST(RffRls, SavedModelsContinueBitForBitAndCorruptionIsRefused) {
  // Saved while calibrating, while replaying and after, and while calibrating with the linear predictor.
  const std::vector<std::pair<int, CalibrationPredictor>> saves{{10, CalibrationPredictor::mean},
                                                                {60, CalibrationPredictor::mean},
                                                                {200, CalibrationPredictor::mean},
                                                                {10, CalibrationPredictor::linear}};
  for (const auto& [stop, predictor] : saves) {
    RffRlsParameters p = RffRlsParameters::defaults(2, 2);
    p.features = 24;
    p.calibration = 50;
    p.calibration_predictor = predictor;
    RffRls a(p);
    Stream s;
    for (int t = 0; t < stop; ++t) {
      const Eigen::VectorXd x = s.x(2);
      ASSERT_EQ(a.update(x, Stream::f(x)), LwprStatus::ok);
    }
    const std::string bytes = a.to_binary();
    RffRls b = RffRls::from_binary(bytes, "memory");
    EXPECT_EQ(b.to_binary(), bytes);
    Eigen::VectorXd ya(2), yb(2);
    for (int t = 0; t < 100; ++t) {
      const Eigen::VectorXd x = s.x(2);
      ASSERT_EQ(a.update(x, Stream::f(x)), LwprStatus::ok);
      ASSERT_EQ(b.update(x, Stream::f(x)), LwprStatus::ok);
      ASSERT_EQ(a.predict(x, ya), LwprStatus::ok);
      ASSERT_EQ(b.predict(x, yb), LwprStatus::ok);
      ASSERT_EQ(ya, yb) << "stop " << stop << " predictor " << io::enum_name(predictor) << " t " << t;
    }
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    EXPECT_THROW((void)RffRls::from_binary(flipped, "memory"), std::runtime_error);
    try {
      (void)RffRls::from_binary(bytes.substr(0, 40), "m.bin");
      ADD_FAILURE() << "a truncated model was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), "m.bin: truncated or extended file");
    }
  }
}

TEST(RffRls, VersionThreeAndFourFilesLoadAndContinueAsTheyDidBefore) {
  // tests/data/learning/README.md: files of format versions 3 (commit a3e0d16) and 4 (commit 75b0fe5)
  // and the predictions that code made after 20 more samples of the stream (fixture_stream.hpp).
  const std::vector<std::pair<int, std::vector<double>>> expected{
      {6,
       {-0x1.6d82dd3c002f8p-1, 0x1.04030623bcf16p+2, -0x1.a6e407601924p-3, 0x1.04b70cbdd7601p+2, 0x1.8d7b014edd472p-2,
        0x1.014b2e4d720bfp+2, 0x1.d669f4a0304e2p-1, 0x1.f4fd8b23421acp+1, 0x1.475f5541112eep+0, 0x1.e5f55f53c3312p+1}},
      {30,
       {-0x1.8766e9fa54706p-1, 0x1.fbce848b86063p+1, -0x1.1a457fd389a2ep-2, 0x1.fc47206a7faf4p+1, 0x1.4265f6d06222ep-2,
        0x1.f831945173615p+1, 0x1.b911de1377fa6p-1, 0x1.f095237ef7902p+1, 0x1.408f63c89ab85p+0, 0x1.e8fd30611c53cp+1}}};
  for (const int version : {3, 4}) {
    for (const auto& [stop, predictions] : expected) {
      const std::string file = fmt::format("{}/learning/rff_rls_v{}_after_{}.bin", MCNN_TEST_DATA_DIR, version, stop);
      RffRls m = RffRls::load(file);
      // Version 3 predated the calibration predictor (mean then), version 4 likelihood_samples (all).
      EXPECT_EQ(m.parameters().calibration_predictor,
                version == 3 ? CalibrationPredictor::mean : CalibrationPredictor::linear)
          << file;
      EXPECT_EQ(m.parameters().likelihood_samples, 0) << file;
      EXPECT_EQ(m.parameters().features, 8);
      EXPECT_EQ(m.updates(), stop);
      EXPECT_EQ(m.calibrated(), stop >= 10);
      EXPECT_EQ(fixtures::continue_and_predict(m, stop), predictions) << file;
      // Saved again, it is a file of today's version that loads to the same bits.
      EXPECT_EQ(RffRls::from_binary(m.to_binary(), "memory").to_binary(), m.to_binary());
    }
  }
  // A version this build does not read is named.
  EXPECT_EQ(fixtures::error_of_version<RffRls>(
                RffRls::load(MCNN_TEST_DATA_DIR "/learning/rff_rls_v3_after_6.bin").to_binary(), 2, "old.bin"),
            "old.bin: format version 2 is not supported (this build reads versions 3 to 5)");
}

TEST(RffRls, TheSeedFixesTheFeatures) {
  RffRlsParameters p = given_scales(2, 1, 10, 1.0);
  const Eigen::Vector2d x(0.3, -0.2);
  const Eigen::VectorXd a = RffRls(p).features(x), b = RffRls(p).features(x);
  EXPECT_EQ(a, b);
  p.seed = 2;
  EXPECT_GT((RffRls(p).features(x) - a).norm(), 0.1);
}

}  // namespace
}  // namespace mcnn::learning

namespace mcnn::cerebellum {
namespace {

TEST(RffRlsGranularLayer, IsBuiltFromACircuitFileAndLearnsThroughTheCircuit) {
  const CircuitParameters p = circuit_parameters_from_yaml(
      YAML::Load("joints: 2\nchannels: 2\ninputs: 2\n"
                 "granular: {type: rff_rls, features: 200, length_scale: [0.8, 0.8], calibration: 0}\n"),
      "c.yaml");
  Circuit c(p);
  ASSERT_NE(c.granular_layer(), nullptr);
  EXPECT_EQ(c.granular_layer()->type(), "rff_rls");
  EXPECT_EQ(c.granular_layer()->unit_name(), "features");
  Eigen::VectorXd mf(2), y(2);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Zero(2, 2);
  for (int t = 0; t < 2000; ++t) {
    mf << std::sin(0.01 * t), std::cos(0.013 * t);
    const Eigen::Vector2d teach(std::sin(2.0 * mf[0]), mf[0] * mf[1]);
    ASSERT_TRUE(succeeded(c.tick(mf, teach, e, y)));
  }
  mf << 0.5, 0.5;
  ASSERT_TRUE(succeeded(c.tick(mf, Eigen::Vector2d(std::sin(1.0), 0.25), e, y)));
  EXPECT_NEAR(c.state().x_pf[0], std::sin(1.0), 0.02);
  EXPECT_NEAR(c.state().x_pf[1], 0.25, 0.02);
  EXPECT_EQ(c.state().units[1], 200);
  // The circuit's state bytes carry the layer exactly.
  Circuit d(p);
  d.load_state_bytes(c.state_bytes(), "memory");
  EXPECT_EQ(d.state_bytes(), c.state_bytes());
}

TEST(RffRlsGranularLayer, BadSettingsAreReportedAtTheKey) {
  const auto error_of = [](const std::string& yaml) {
    try {
      (void)circuit_parameters_from_yaml(YAML::Load("joints: 1\nchannels: 2\ninputs: 2\n" + yaml), "c.yaml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  // {settings, what the message says after "c.yaml:4: key 'granular': granular layer 'rff_rls': "}.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"features: 0", "setting 'features' must be in [2, 20000] (got 0)"},
      {"features: 10.5", "setting 'features' must be an integer (got 10.5)"},
      {"noise: -1", "setting 'noise' must be finite and > 0 (got -1)"},
      {"length_scale: [1, -2]", "setting 'length_scale' must be finite and >= 0 (got [1,-2])"},
      {"length_scale: [1, 2, 3]", "setting 'length_scale' must have 2 entries (got [1,2,3])"},
      {"features: 11", "rff_rls features must be even"},  // a cross-field rule of validate(), after the reading
      {"n_in: 3", "setting 'n_in' is the circuit's mossy-fibre count"},
      {"solver: qr", "setting 'solver' must be cholesky or covariance (got \"qr\")"},
      {"calibration_predictor: quadratic",
       "setting 'calibration_predictor' must be mean or linear (got \"quadratic\")"},
      {"length_scale_rule: marginal_likelihood", "setting 'length_scale_rule' is for offline learning (mcnn learn)"},
      {"featurs: 10", "unknown setting 'featurs'"},
  };
  for (const auto& [settings, message] : cases) {
    const std::string error = error_of("granular: {type: rff_rls, " + settings + "}\n");
    EXPECT_EQ(error.rfind("c.yaml:4: key 'granular': granular layer 'rff_rls': " + message, 0), 0u)
        << settings << " gave: " << error;
  }
}

}  // namespace
}  // namespace mcnn::cerebellum
