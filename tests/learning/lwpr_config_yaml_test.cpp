// LWPR settings from YAML: every key, every accepted form, and the error messages.
#include "mcnn/learning/lwpr_config_yaml.hpp"
#include "../test_temp.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace mcnn::learning {
namespace {

LwprParameters apply(const std::string& yaml, int n_in = 2, int n_out = 1) {
  LwprParameters p = LwprParameters::defaults(n_in, n_out);
  apply_lwpr_yaml(YAML::Load(yaml), p, "test.yaml");
  return p;
}

std::string error_of(const std::string& yaml, int n_in = 2) {
  try {
    (void)apply(yaml, n_in);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LwprConfigYaml, ReadsEveryReferenceKey) {
  const LwprParameters p = apply(
      "init_D: 50\ninit_alpha: 250\nw_gen: 0.2\nw_prune: 0.9\ndiag_only: false\nupdate_D: false\nmeta: true\n"
      "meta_rate: 100\npenalty: 1.0e-4\ninit_lambda: 0.99\ntau_lambda: 0.999\nfinal_lambda: 0.9999\n"
      "add_threshold: 0.7\ninit_S2: 1.0e-8\nkernel: bisquare\nnorm_in: [2, 3]\nnorm_out: 4\n"
      "untrusted_offsets: true\ncapacity: 10\n");
  EXPECT_EQ(p.init_D, 50.0 * Eigen::MatrixXd::Identity(2, 2));
  EXPECT_EQ(p.init_alpha, Eigen::MatrixXd::Constant(2, 2, 250.0));
  EXPECT_EQ(p.w_gen, 0.2);
  EXPECT_EQ(p.w_prune, 0.9);
  EXPECT_FALSE(p.diag_only);
  EXPECT_FALSE(p.update_D);
  EXPECT_TRUE(p.meta);
  EXPECT_EQ(p.meta_rate, 100.0);
  EXPECT_EQ(p.penalty, 1e-4);
  EXPECT_EQ(p.init_lambda, 0.99);
  EXPECT_EQ(p.tau_lambda, 0.999);
  EXPECT_EQ(p.final_lambda, 0.9999);
  EXPECT_EQ(p.add_threshold, 0.7);
  EXPECT_EQ(p.init_S2, 1e-8);
  EXPECT_EQ(p.kernel, Kernel::bisquare);
  EXPECT_EQ(p.norm_in, Eigen::Vector2d(2.0, 3.0));
  EXPECT_EQ(p.norm_out[0], 4.0);
  EXPECT_TRUE(p.untrusted_offsets);
  EXPECT_EQ(p.capacity, 10);
}

TEST(LwprConfigYaml, InitDAsScalarVectorOrMatrix) {
  EXPECT_EQ(apply("init_D: [1, 4]").init_D, Eigen::Vector2d(1.0, 4.0).asDiagonal().toDenseMatrix());
  Eigen::Matrix2d m;
  m << 2.0, 0.5, 0.5, 3.0;
  EXPECT_EQ(apply("diag_only: false\ninit_D: [[2, 0.5], [0.5, 3]]").init_D, m);
}

TEST(LwprConfigYaml, ErrorsNameTheFileLineAndKey) {
  EXPECT_EQ(error_of("w_gen: 0.2\nwgen: 0.3\n"),
            "test.yaml:2: key 'wgen': unknown key (expected one of: kernel, diag_only, update_D, meta, meta_rate, "
            "penalty, w_gen, w_prune, init_lambda, final_lambda, tau_lambda, init_S2, add_threshold, "
            "untrusted_offsets, capacity, max_fields, nearest_offset, recycle_fields, norm_in, norm_out, init_D, "
            "init_alpha) (got wgen)");
  EXPECT_EQ(error_of("n_in: 3\n"), "test.yaml:1: key 'n_in': is implied here and cannot be set (got n_in)");
  EXPECT_EQ(error_of("w_gen: fast\n"), "test.yaml:1: key 'w_gen': expected a number (got fast)");
  EXPECT_EQ(error_of("meta: 3\n"), "test.yaml:1: key 'meta': expected true or false (got 3)");
  EXPECT_EQ(error_of("norm_in: [1, 2, 3]\n"),
            "test.yaml:1: key 'norm_in': expected a number or a list of 2 numbers (got [1, 2, 3])");
  EXPECT_EQ(error_of("kernel: box\n"), "test.yaml:1: key 'kernel': expected gaussian or bisquare (got box)");
  EXPECT_EQ(
      error_of("init_D: [[1, 2], [3]]\n").rfind("test.yaml:1: key 'init_D': row 2 must be a list of 2 numbers", 0), 0u);
  EXPECT_EQ(error_of("w_gen: 1.5\n"), "test.yaml:1: key 'w_gen': must be in (0, 1) (got 1.5)");
  EXPECT_EQ(error_of("norm_in: [1, -2]\n"), "test.yaml:1: key 'norm_in': must be finite and > 0 (got -2)");
  EXPECT_EQ(error_of("init_D: [1, -1]\n"), "test.yaml: LWPR parameter init_D: must be positive definite");
  EXPECT_EQ(error_of("init_D: [[1, 0.5], [0.5, 1]]\n"),
            "test.yaml: LWPR parameter init_D: must be diagonal when diag_only is true");
}

TEST(LwprConfigYaml, ConfigFileReadsEpochsAndRejectsBadOnes) {
  const auto path = (mcnn::test::temp_dir() / "mcnn_lwpr_cfg.yaml").string();
  std::ofstream(path) << "init_D: 10\nepochs: 3\n";
  const LwprConfigFile cfg = load_lwpr_config_file(path, 2, 1);
  EXPECT_EQ(cfg.epochs, 3);
  EXPECT_EQ(cfg.params.init_D(1, 1), 10.0);
  std::ofstream(path) << "epochs: 0\n";
  EXPECT_THROW((void)load_lwpr_config_file(path, 2, 1), std::invalid_argument);
  std::ofstream(path) << "init_D: [1, 2\n";
  try {
    (void)load_lwpr_config_file(path, 2, 1);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)load_lwpr_config_file(path + ".missing", 2, 1), std::runtime_error);
}

}  // namespace
}  // namespace mcnn::learning
