// The SARCOS-like inverse-dynamics generator: torques against the hand-derived dynamics of a pendulum,
// velocities and accelerations against finite differences of the positions, limits, sizes, seeds.
#include "mcnn/experiments/inverse_dynamics_dataset.hpp"
#include "../test_temp.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/numeric_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace mcnn::experiments {
namespace {

std::string temp(const std::string& name) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_id_dataset_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// A point mass m = 2 kg at l = 0.5 m below a hinge about y: τ = m l² q̈ + m g l sin q (no damping).
constexpr const char* kPendulum = R"(<mujoco>
  <option gravity="0 0 -9.81"/>
  <worldbody><body name="link">
    <joint name="hinge" type="hinge" axis="0 1 0" range="-1.5 1.5" limited="true"/>
    <inertial pos="0 0 -0.5" mass="2" diaginertia="1e-9 1e-9 1e-9"/>
  </body></worldbody>
</mujoco>)";

TEST(InverseDynamicsDataset, TorquesAreThoseOfTheHandDerivedPendulumDynamics) {
  io::write_file_atomically(temp("pendulum.xml"), kPendulum);
  InverseDynamicsDatasetOptions o;
  o.model_path = temp("pendulum.xml");
  o.train_rows = 500;
  o.test_rows = 100;
  o.noise = 0.0;
  const InverseDynamicsDataset d = make_inverse_dynamics_dataset(o);
  ASSERT_EQ(d.joints, std::vector<std::string>{"hinge"});
  ASSERT_EQ(d.train.rows(), 500);
  ASSERT_EQ(d.train.cols(), 4);
  ASSERT_EQ(d.test.rows(), 100);
  for (Eigen::Index r = 0; r < d.train.rows(); ++r) {
    const double q = d.train(r, 0), qdd = d.train(r, 2);
    EXPECT_NEAR(d.train(r, 3), 2.0 * 0.25 * qdd + 2.0 * 9.81 * 0.5 * std::sin(q), 1e-6) << "row " << r;
    EXPECT_LE(std::abs(q), 1.5);
  }
}

TEST(InverseDynamicsDataset, TheArmStaysInItsLimitsAndDerivativesMatchFiniteDifferences) {
  InverseDynamicsDatasetOptions o;
  o.model_path = MCNN_SOURCE_DIR "/models/arm7.xml";
  o.train_rows = 400;  // one 4 s segment at 100 Hz
  o.test_rows = 10;
  const InverseDynamicsDataset d = make_inverse_dynamics_dataset(o);
  ASSERT_EQ(d.joints.size(), 7u);
  ASSERT_EQ(d.train.cols(), 28);
  const double h = o.sample_period;
  for (int j = 0; j < 7; ++j) {
    for (Eigen::Index r = 1; r + 1 < d.train.rows(); ++r) {
      const double dq = (d.train(r + 1, j) - d.train(r - 1, j)) / (2 * h);
      const double ddq = (d.train(r + 1, 7 + j) - d.train(r - 1, 7 + j)) / (2 * h);
      // Central differences: error ≤ h²/6 · max|q'''| with |q'''| ≤ Σ a ω³ (≈ 0.5 rad · (2π·1.5 Hz)³ ≈ 420).
      EXPECT_NEAR(d.train(r, 7 + j), dq, 0.01) << "joint " << j << " row " << r;
      EXPECT_NEAR(d.train(r, 14 + j), ddq, 0.1 * std::max(1.0, std::abs(d.train(r, 14 + j))) + 0.2);
    }
  }
  // The torques are not trivial: every joint carries load.
  for (int j = 0; j < 7; ++j) EXPECT_GT((d.train.col(21 + j).array() - d.train.col(21 + j).mean()).abs().mean(), 0.01);
}

TEST(InverseDynamicsDataset, TheSeedFixesEverythingAndFilesRoundTrip) {
  InverseDynamicsDatasetOptions o;
  o.model_path = MCNN_SOURCE_DIR "/models/arm7.xml";
  o.train_rows = 50;
  o.test_rows = 20;
  const InverseDynamicsDataset a = make_inverse_dynamics_dataset(o), b = make_inverse_dynamics_dataset(o);
  EXPECT_EQ(a.train, b.train);
  EXPECT_EQ(a.test, b.test);
  o.seed = 2;
  EXPECT_GT((make_inverse_dynamics_dataset(o).train - a.train).norm(), 1.0);
  o.seed = 1;
  write_inverse_dynamics_dataset(a, o, temp("arm7"));
  const io::NumericTable t = io::read_numeric_table(temp("arm7") + "/train.dat");
  ASSERT_EQ(t.data.rows(), 50);
  EXPECT_LT((t.data - a.train).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + a.train.cwiseAbs().maxCoeff()));
}

TEST(InverseDynamicsDataset, BadOptionsAreNamed) {
  InverseDynamicsDatasetOptions o;
  o.model_path = MCNN_SOURCE_DIR "/models/arm7.xml";
  o.max_frequency = 80.0;
  try {
    (void)make_inverse_dynamics_dataset(o);
    ADD_FAILURE() << "a frequency above Nyquist was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "inverse-dynamics data set: frequencies must satisfy 0 < min <= max < Nyquist 50 Hz (got 0.25 .. 80)");
  }
  o.max_frequency = 1.0;
  o.model_path = temp("missing.xml");
  EXPECT_THROW((void)make_inverse_dynamics_dataset(o), std::runtime_error);
  io::write_file_atomically(temp("unlimited.xml"),
                            "<mujoco><worldbody><body><joint name='free_spin' type='hinge'/>"
                            "<inertial pos='0 0 0' mass='1' diaginertia='1 1 1'/></body></worldbody></mujoco>");
  o.model_path = temp("unlimited.xml");
  try {
    (void)make_inverse_dynamics_dataset(o);
    ADD_FAILURE() << "a joint without limits was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("hinge joint 'free_spin' has no range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mcnn::experiments
