#pragma once
/// @file
/// A SARCOS-like inverse-dynamics data set (docs/benchmarks.md § Granular layers): trajectories of a
/// MuJoCo arm (models/arm7.xml) whose joints each follow a sum of sinusoids with random frequencies,
/// amplitudes and phases inside the joint limits; the torques that produce them come from MuJoCo's
/// inverse dynamics (mj_inverse: M(q) q̈ + c(q, q̇) + g(q) + damping), plus seeded Gaussian noise.
/// Rows are q (n), q̇ (n), q̈ (n), τ (n): 21 inputs and 7 targets for the 7-DOF arm.
///
/// Trajectory of joint j in one segment (a new draw every `segment_seconds`):
///   q_j(t) = c_j + Σ_k a_jk sin(2π f_jk t + φ_jk),  f_jk ~ U[f_min, f_max], φ_jk ~ U[0, 2π),
///   c_j ~ U over the middle third of the range, a_jk ∝ U[0, 1] with Σ_k a_jk = amplitude · (distance
///   from c_j to the nearer limit), so that q stays within the joint's limits.
/// Noise: τ_j += N(0, (noise · sd_j)²), sd_j the standard deviation of joint j's noise-free training
/// torques. Training and test rows come from different segments.

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace mcnn::experiments {

/// How the data set is drawn. The defaults give the SARCOS sizes.
struct InverseDynamicsDatasetOptions {
  std::string model_path;        ///< MJCF file; every hinge joint is used, in model order
  std::uint64_t seed = 1;        ///< seeds trajectories and noise
  int train_rows = 44484;        ///< SARCOS training size
  int test_rows = 4449;          ///< SARCOS test size
  double sample_period = 0.01;   ///< s between rows (100 Hz)
  double segment_seconds = 4.0;  ///< s of one trajectory draw
  double amplitude = 0.5;        ///< Σ_k a_jk as a fraction of the room to the nearer limit
  int sinusoids = 4;             ///< K per joint
  double min_frequency = 0.25;   ///< Hz
  double max_frequency = 1.5;    ///< Hz
  double noise = 0.02;           ///< torque noise, as a fraction of each joint's torque spread
};

/// The rows (one sample per row: q, q̇, q̈, τ) and the joint names.
struct InverseDynamicsDataset {
  std::vector<std::string> joints;
  Eigen::MatrixXd train, test;  ///< rows × 4n
};

/// Draws the data set. Throws std::invalid_argument naming a bad option, std::runtime_error for a
/// model MuJoCo cannot load or one without hinge joints with limits.
InverseDynamicsDataset make_inverse_dynamics_dataset(const InverseDynamicsDatasetOptions& options);

/// Writes DIR/train.dat, DIR/test.dat (whitespace-separated, a header comment naming the columns)
/// and DIR/README.md (how it was made), each atomically.
void write_inverse_dynamics_dataset(const InverseDynamicsDataset& data, const InverseDynamicsDatasetOptions& options,
                                    const std::string& dir);

}  // namespace mcnn::experiments
