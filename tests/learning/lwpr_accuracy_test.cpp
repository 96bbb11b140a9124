// Accuracy on the benchmark problems of the LWPR literature, against the reference library's figures
// (Klanke & Vijayakumar's LWPR, -O3, median of 3 seeds, measured for the project on this machine kind):
// cross: test MSE 0.0033, 56 fields; 6-input: nMSE 0.027, 264 fields. Timing is measured by
// bench/, never here.
#include "learning/lwpr_test_support.hpp"
#include "mcnn/io/numeric_table.hpp"
#include "mcnn/learning/lwpr_benchmarks.hpp"
#include "mcnn/learning/lwpr_config_yaml.hpp"

namespace mcnn::learning {
namespace {

TEST(LwprAccuracy, CrossFunctionMatchesTheReferenceLibrary) {
  for (std::uint64_t seed : {1, 2, 3}) {
    const LwprBenchmarkResult r = run_cross_benchmark(seed, cross_benchmark_parameters());
    EXPECT_LE(r.test_mse, 0.0035) << "seed " << seed;
    EXPECT_GE(r.receptive_fields, 40) << "seed " << seed;
    EXPECT_LE(r.receptive_fields, 75) << "seed " << seed;
  }
}

TEST(LwprAccuracy, SixInputFunctionMatchesTheReferenceLibrary) {
  const LwprBenchmarkResult r = run_six_input_benchmark(1, six_input_benchmark_parameters());
  EXPECT_LE(r.test_nmse, 0.028);
  EXPECT_GE(r.receptive_fields, 200);
  EXPECT_LE(r.receptive_fields, 330);
}

TEST(LwprAccuracy, FullMetricAndMetaLearningAlsoLearnTheCross) {
  LwprParameters full = cross_benchmark_parameters();
  full.diag_only = false;
  EXPECT_LE(run_cross_benchmark(1, full).test_mse, 0.005);
  LwprParameters meta = cross_benchmark_parameters();
  meta.meta = true;
  EXPECT_LE(run_cross_benchmark(1, meta).test_mse, 0.005);
  LwprParameters both = full;
  both.meta = true;
  EXPECT_LE(run_cross_benchmark(1, both).test_mse, 0.005);
}

TEST(LwprAccuracy, BisquareKernelLearnsTheCross) {
  LwprParameters p = cross_benchmark_parameters();
  p.kernel = Kernel::bisquare;
  EXPECT_LE(run_cross_benchmark(1, p).test_mse, 0.006);
}

TEST(LwprAccuracy, OnlineLearningOfRealICubArmData) {
  // Predict each training row, then learn it; the settings of examples/lwpr/icubdyn.yaml.
  const std::string dir = MCNN_DATA_DIR "/icubdyn/";
  const io::NumericTable train = io::read_numeric_table(dir + "icubdyn_train.dat");
  const LwprConfigFile cfg = load_lwpr_config_file(MCNN_DATA_DIR "/../examples/lwpr/icubdyn.yaml", 12, 3);
  Lwpr m(cfg.params);
  const Eigen::MatrixXd X = train.data.leftCols(12).transpose(), Y = train.data.middleCols(12, 3).transpose();
  Eigen::VectorXd yp(3), sse = Eigen::VectorXd::Zero(3), first(3);
  for (Eigen::Index i = 0; i < X.cols(); ++i) {
    ASSERT_EQ(m.predict(X.col(i), yp), LwprStatus::ok);
    sse += (yp - Y.col(i)).cwiseAbs2();
    if (i == 0) first = (yp - Y.col(i)).cwiseAbs2();
    ASSERT_TRUE(succeeded(m.update(X.col(i), Y.col(i))));
  }
  const Eigen::VectorXd var = (Y.colwise() - Y.rowwise().mean()).array().square().rowwise().mean();
  const Eigen::VectorXd nmse = (sse / static_cast<double>(X.cols())).cwiseQuotient(var);
  // Reference LWPR, quickly tuned: ≈ 0.05 / 0.05 / 0.07. The first row alone (an empty model predicts 0)
  // contributes 0.029 / 0.027 / 0.071, so output 3 cannot go below 0.071 with any setting; we reach 0.086.
  EXPECT_LE(nmse[0], 0.05);
  EXPECT_LE(nmse[1], 0.05);
  EXPECT_LE(nmse[2], 0.09);
  const Eigen::VectorXd first_share = (first / static_cast<double>(X.cols())).cwiseQuotient(var);
  EXPECT_NEAR(first_share[2], 0.071, 0.001);
  EXPECT_LE(nmse[2] - first_share[2], 0.02);
}

}  // namespace
}  // namespace mcnn::learning
