// The per-joint granular layout (docs/model.md §2.4): the input sets, each joint's layer against a
// standalone model trained on that joint's inputs, bad layouts, state round trips.
#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/cerebellum/per_joint_granular_layer.hpp"
#include "mcnn/learning/lwpr.hpp"
#include "mcnn/learning/rff_rls.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mcnn::cerebellum {
namespace {

TEST(PerJointGranularLayer, InputSetsAreTheJointsOwnFibresAndItsNeighbours) {
  // N = 4 joints, D = 8 inputs (two groups of 4: e.g. q̇_r then q̇).
  EXPECT_EQ(per_joint_inputs(0, 4, 8, 0), (std::vector<int>{0, 4}));
  EXPECT_EQ(per_joint_inputs(2, 4, 8, 0), (std::vector<int>{2, 6}));
  EXPECT_EQ(per_joint_inputs(0, 4, 8, 1), (std::vector<int>{0, 1, 4, 5}));
  EXPECT_EQ(per_joint_inputs(2, 4, 8, 1), (std::vector<int>{1, 2, 3, 5, 6, 7}));
  EXPECT_EQ(per_joint_inputs(3, 4, 12, 1), (std::vector<int>{2, 3, 6, 7, 10, 11}));
  EXPECT_EQ(per_joint_inputs(1, 4, 8, 9), (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));  // k ≥ N: all inputs
}

/// Drives a circuit and, beside it, one standalone model per joint on that joint's inputs.
template <class Model, class MakeModel>
void expect_each_joint_is_its_own_model(const CircuitParameters& p, MakeModel make) {
  Circuit c(p);
  const int N = p.joints, D = p.inputs;
  std::vector<Model> own;
  for (int n = 0; n < N; ++n) own.push_back(make(n));
  Eigen::VectorXd mf(D), teach(N), y(N), one(1);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Zero(N, p.channels);
  for (int t = 0; t < 700; ++t) {
    for (int i = 0; i < D; ++i) mf[i] = std::sin(0.02 * t + 0.7 * i);
    for (int n = 0; n < N; ++n) teach[n] = mf[n] * mf[N + n] + 0.1 * n;
    ASSERT_TRUE(succeeded(c.tick(mf, teach, e, y)));
    for (int n = 0; n < N; ++n) {
      const std::vector<int> idx = per_joint_inputs(n, N, D, p.granular_neighbours);
      Eigen::VectorXd x(static_cast<Eigen::Index>(idx.size()));
      for (std::size_t a = 0; a < idx.size(); ++a) x[static_cast<Eigen::Index>(a)] = mf[idx[a]];
      ASSERT_TRUE(learning::succeeded(own[static_cast<std::size_t>(n)].update(x, teach.segment(n, 1))));
      ASSERT_TRUE(learning::succeeded(own[static_cast<std::size_t>(n)].predict(x, one)));
      ASSERT_EQ(c.state().x_pf[n], one[0]) << "joint " << n << " tick " << t;
    }
  }
}

TEST(PerJointGranularLayer, EachJointsLwprIsAStandaloneLwprOnItsInputs) {
  CircuitParameters p = circuit_parameters_from_yaml(
      YAML::Load("joints: 3\nchannels: 2\ninputs: 6\ngranular_layout: per_joint\ngranular_neighbours: 1\n"
                 "lwpr: {init_D: [5, 6, 7, 8, 9, 10], norm_in: [1, 2, 3, 4, 5, 6], norm_out: [1, 2, 3]}\n"),
      "c.yaml");
  EXPECT_EQ(p.granular_layout, GranularLayout::per_joint);
  expect_each_joint_is_its_own_model<learning::Lwpr>(p, [&](int n) {
    learning::LwprParameters l = p.lwpr;
    const std::vector<int> idx = per_joint_inputs(n, 3, 6, 1);
    const auto d = static_cast<Eigen::Index>(idx.size());
    l.n_in = static_cast<int>(d);
    l.n_out = 1;
    Eigen::VectorXd diag(d), norm(d);
    for (Eigen::Index a = 0; a < d; ++a) {
      diag[a] = 5.0 + idx[static_cast<std::size_t>(a)];
      norm[a] = 1.0 + idx[static_cast<std::size_t>(a)];
    }
    l.init_D = diag.asDiagonal();
    l.norm_in = norm;
    l.init_alpha = Eigen::MatrixXd::Constant(d, d, p.lwpr.init_alpha(0, 0));
    l.norm_out = Eigen::VectorXd::Constant(1, 1.0 + n);
    return learning::Lwpr(l);
  });
  const Circuit c(p);
  EXPECT_EQ(c.granular_layer()->type(), "lwpr");
}

TEST(PerJointGranularLayer, EachJointsRandomFeatureLayerIsAStandaloneModelOnItsInputs) {
  const CircuitParameters p = circuit_parameters_from_yaml(
      YAML::Load("joints: 2\nchannels: 2\ninputs: 4\ngranular_layout: per_joint\n"
                 "granular: {type: rff_rls, features: 40, calibration: 50, length_scale: [0.5, 0, 0.7, 0]}\n"),
      "c.yaml");
  expect_each_joint_is_its_own_model<learning::RffRls>(p, [&](int n) {
    learning::RffRlsParameters r = learning::RffRlsParameters::defaults(2, 1);
    r.features = 40;
    r.calibration = 50;
    r.length_scale << (n == 0 ? 0.5 : 0.0), (n == 0 ? 0.7 : 0.0);  // inputs {0, 2} and {1, 3}
    return learning::RffRls(r);
  });
}

TEST(PerJointGranularLayer, BadLayoutsAreNamedAndStateRoundTrips) {
  const auto error_of = [](const std::string& yaml) {
    try {
      (void)circuit_parameters_from_yaml(YAML::Load("joints: 2\nchannels: 2\n" + yaml), "c.yaml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("inputs: 3\ngranular_layout: per_joint\n")
                .find("per_joint needs the inputs to be a multiple of the joints"),
            std::string::npos);
  EXPECT_NE(error_of("inputs: 4\ngranular_layout: per_joint\ngranular: external\n").find("not external"),
            std::string::npos);
  EXPECT_NE(error_of("inputs: 4\ngranular_layout: diagonal\n").find("expected all_inputs or per_joint"),
            std::string::npos);

  CircuitParameters p = CircuitParameters::make(3, 2, 6);
  p.granular_layout = GranularLayout::per_joint;
  Circuit a(p), b(p);
  Eigen::VectorXd mf(6), teach(3), y(3);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Constant(3, 2, 0.02);
  const auto drive = [&](Circuit& c, int from, int to) {
    for (int t = from; t < to; ++t) {
      for (int i = 0; i < 6; ++i) mf[i] = std::sin(0.05 * t + i);
      teach = mf.head(3).cwiseProduct(mf.tail(3));
      ASSERT_TRUE(succeeded(c.tick(mf, teach, e, y)));
    }
  };
  drive(a, 0, 300);
  b.load_state_bytes(a.state_bytes(), "memory");
  drive(a, 300, 400);
  drive(b, 300, 400);
  EXPECT_EQ(a.state().x_pf, b.state().x_pf);
  EXPECT_EQ(a.state_bytes(), b.state_bytes());
  // A state of the all-inputs layout does not load into a per-joint circuit (the configuration differs).
  CircuitParameters q = p;
  q.granular_layout = GranularLayout::all_inputs;
  Circuit other(q);
  EXPECT_THROW(b.load_state_bytes(other.state_bytes(), "other.bin"), std::runtime_error);
}

}  // namespace
}  // namespace mcnn::cerebellum
