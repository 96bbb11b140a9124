#include "mcnn/experiments/inverse_dynamics_dataset.hpp"

#include "mcnn/io/atomic_file.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <random>
#include <stdexcept>

namespace mcnn::experiments {

namespace {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

void check_options(const InverseDynamicsDatasetOptions& o) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("inverse-dynamics data set: " + what); };
  if (o.train_rows < 1 || o.train_rows > 10'000'000)
    fail(fmt::format("train rows must be in [1, 10000000] (got {})", o.train_rows));
  if (o.test_rows < 0 || o.test_rows > 10'000'000)
    fail(fmt::format("test rows must be in [0, 10000000] (got {})", o.test_rows));
  if (!(o.sample_period > 0.0 && o.sample_period <= 1.0))
    fail(fmt::format("sample period must be in (0, 1] s (got {})", o.sample_period));
  if (!(o.segment_seconds >= o.sample_period && o.segment_seconds <= 1e6))
    fail(fmt::format("segment length must be in [sample period, 1e6] s (got {})", o.segment_seconds));
  if (o.sinusoids < 1 || o.sinusoids > 100) fail(fmt::format("sinusoids must be in [1, 100] (got {})", o.sinusoids));
  if (!(o.min_frequency > 0.0 && o.max_frequency >= o.min_frequency && o.max_frequency < 0.5 / o.sample_period))
    fail(fmt::format("frequencies must satisfy 0 < min <= max < Nyquist {} Hz (got {} .. {})", 0.5 / o.sample_period,
                     o.min_frequency, o.max_frequency));
  if (!(o.amplitude > 0.0 && o.amplitude <= 1.0))
    fail(fmt::format("amplitude must be in (0, 1] (got {})", o.amplitude));
  if (!(o.noise >= 0.0 && o.noise <= 10.0)) fail(fmt::format("noise must be in [0, 10] (got {})", o.noise));
}

/// One segment's sinusoids: per joint, centre, amplitudes, angular frequencies and phases.
struct Segment {
  Eigen::VectorXd centre;
  Eigen::MatrixXd amplitude, omega, phase;  // n × K
};

Segment draw_segment(std::mt19937_64& rng, const Eigen::MatrixXd& range, int K, double amplitude) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto n = range.rows();
  Segment s{Eigen::VectorXd(n), Eigen::MatrixXd(n, K), Eigen::MatrixXd(n, K), Eigen::MatrixXd(n, K)};
  for (Eigen::Index j = 0; j < n; ++j) {
    const double lo = range(j, 0), hi = range(j, 1), mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    s.centre[j] = mid + half * (unit(rng) - 0.5) * 2.0 / 3.0;  // the middle third of the range
    const double room = amplitude * std::min(s.centre[j] - lo, hi - s.centre[j]);
    double sum = 0.0;
    for (int k = 0; k < K; ++k) sum += (s.amplitude(j, k) = unit(rng) + 1e-3);
    s.amplitude.row(j) *= room / sum;
  }
  return s;
}

/// `rows` consecutive samples of trajectories drawn by `rng`, torques from mj_inverse (noise-free).
Eigen::MatrixXd trajectories(mjModel* m, mjData* d, const std::vector<int>& dofs, const Eigen::MatrixXd& range,
                             const InverseDynamicsDatasetOptions& o, std::mt19937_64& rng, int rows) {
  const double f_min = o.min_frequency, f_max = o.max_frequency;
  const auto n = static_cast<Eigen::Index>(dofs.size());
  const int K = o.sinusoids;
  const int per_segment = std::max(1, static_cast<int>(std::lround(o.segment_seconds / o.sample_period)));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  Eigen::MatrixXd out(rows, 4 * n);
  Segment s;
  for (int r = 0; r < rows; ++r) {
    const int i = r % per_segment;
    if (i == 0) {
      s = draw_segment(rng, range, K, o.amplitude);
      for (Eigen::Index j = 0; j < n; ++j) {
        for (int k = 0; k < K; ++k) {
          s.omega(j, k) = kTwoPi * (f_min + (f_max - f_min) * unit(rng));
          s.phase(j, k) = kTwoPi * unit(rng);
        }
      }
    }
    const double t = i * o.sample_period;
    mju_zero(d->qpos, m->nq);
    mju_zero(d->qvel, m->nv);
    mju_zero(d->qacc, m->nv);
    for (Eigen::Index j = 0; j < n; ++j) {
      double q = s.centre[j], qd = 0.0, qdd = 0.0;
      for (int k = 0; k < K; ++k) {
        const double a = s.amplitude(j, k), w = s.omega(j, k), arg = w * t + s.phase(j, k);
        q += a * std::sin(arg);
        qd += a * w * std::cos(arg);
        qdd -= a * w * w * std::sin(arg);
      }
      out(r, j) = q, out(r, n + j) = qd, out(r, 2 * n + j) = qdd;
      const int dof = dofs[static_cast<std::size_t>(j)];
      d->qpos[m->jnt_qposadr[m->dof_jntid[dof]]] = q;
      d->qvel[dof] = qd;
      d->qacc[dof] = qdd;
    }
    mj_inverse(m, d);
    for (Eigen::Index j = 0; j < n; ++j) out(r, 3 * n + j) = d->qfrc_inverse[dofs[static_cast<std::size_t>(j)]];
  }
  return out;
}

}  // namespace

InverseDynamicsDataset make_inverse_dynamics_dataset(const InverseDynamicsDatasetOptions& o) {
  check_options(o);
  if (!std::filesystem::exists(o.model_path))
    throw std::runtime_error(fmt::format("MuJoCo model '{}': file not found", o.model_path));
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> model;
  {
    static std::mutex load_mutex;  // MuJoCo's XML compiler is not documented as thread-safe
    const std::lock_guard<std::mutex> lock(load_mutex);
    model.reset(mj_loadXML(o.model_path.c_str(), nullptr, error, sizeof(error)));
  }
  if (!model) throw std::runtime_error(fmt::format("MuJoCo rejected the model '{}': {}", o.model_path, error));
  mjModel* m = model.get();
  InverseDynamicsDataset data;
  std::vector<int> dofs;
  std::vector<std::array<double, 2>> limits;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE) continue;
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    const std::string label = name ? name : fmt::format("joint{}", j);
    if (!m->jnt_limited[j])
      throw std::runtime_error(
          fmt::format("MuJoCo model '{}': hinge joint '{}' has no range; trajectories are drawn "
                      "inside the joint limits",
                      o.model_path, label));
    data.joints.push_back(label);
    dofs.push_back(m->jnt_dofadr[j]);
    limits.push_back({m->jnt_range[2 * j], m->jnt_range[2 * j + 1]});
  }
  if (dofs.empty()) throw std::runtime_error(fmt::format("MuJoCo model '{}': no hinge joints", o.model_path));
  const auto n = static_cast<Eigen::Index>(dofs.size());
  Eigen::MatrixXd range(n, 2);
  for (Eigen::Index j = 0; j < n; ++j) range(j, 0) = limits[j][0], range(j, 1) = limits[j][1];
  std::unique_ptr<mjData, DataDeleter> mdata(mj_makeData(m));
  // Separate streams: the training set does not change when the test size does, and vice versa.
  std::seed_seq train_seq{o.seed, std::uint64_t{1}}, test_seq{o.seed, std::uint64_t{2}},
      noise_seq{o.seed, std::uint64_t{3}};
  std::mt19937_64 train_rng(train_seq), test_rng(test_seq), noise_rng(noise_seq);
  data.train = trajectories(m, mdata.get(), dofs, range, o, train_rng, o.train_rows);
  data.test = trajectories(m, mdata.get(), dofs, range, o, test_rng, o.test_rows);
  if (o.noise > 0.0) {
    std::normal_distribution<double> normal(0.0, 1.0);
    for (Eigen::Index j = 0; j < n; ++j) {
      const auto tau = data.train.col(3 * n + j);
      const double sd = std::sqrt((tau.array() - tau.mean()).square().mean());
      for (Eigen::Index r = 0; r < data.train.rows(); ++r) data.train(r, 3 * n + j) += o.noise * sd * normal(noise_rng);
      for (Eigen::Index r = 0; r < data.test.rows(); ++r) data.test(r, 3 * n + j) += o.noise * sd * normal(noise_rng);
    }
  }
  return data;
}

namespace {

std::string table_text(const Eigen::MatrixXd& rows, const std::vector<std::string>& joints, const std::string& what) {
  std::string out = fmt::format("# mcnn inverse-dynamics data set, {} rows; columns:", what);
  for (const char* part : {"q", "qd", "qdd", "tau"})
    for (const std::string& j : joints) out += fmt::format(" {}_{}", part, j);
  out += '\n';
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) {
      if (c > 0) out += ' ';
      out += fmt::format("{:.10g}", rows(r, c));
    }
    out += '\n';
  }
  return out;
}

}  // namespace

void write_inverse_dynamics_dataset(const InverseDynamicsDataset& data, const InverseDynamicsDatasetOptions& o,
                                    const std::string& dir) {
  std::filesystem::create_directories(dir);
  const auto n = data.joints.size();
  io::write_file_atomically(dir + "/train.dat", table_text(data.train, data.joints, "training"));
  io::write_file_atomically(dir + "/test.dat", table_text(data.test, data.joints, "test"));
  const std::string readme = fmt::format(
      "# Inverse-dynamics data set (mcnn)\n\n"
      "Made by `mcnn dataset inverse-dynamics` from `{}`: {} joints ({}).\n\n"
      "- `train.dat`: {} rows; `test.dat`: {} rows (other trajectories of the same kind).\n"
      "- Columns 1–{}: q (rad), {}–{}: q̇ (rad/s), {}–{}: q̈ (rad/s²), {}–{}: τ (N·m, from mj_inverse).\n"
      "- Every joint follows a sum of {} sinusoids, frequencies in [{}, {}] Hz, around a centre in the middle "
      "third of its range, with amplitudes summing to {} of the room to the nearer limit; a new draw every {} s; "
      "sampled every {} s.\n"
      "- Torque noise: {} × each joint's torque standard deviation. Seed {}.\n\n"
      "Learn it with, e.g.:\n\n"
      "    mcnn learn --model rff_rls --train train.dat --test test.dat --inputs 1-{} --outputs {}-{}\n",
      o.model_path, n, fmt::join(data.joints, ", "), data.train.rows(), data.test.rows(), n, n + 1, 2 * n, 2 * n + 1,
      3 * n, 3 * n + 1, 4 * n, o.sinusoids, o.min_frequency, o.max_frequency, o.amplitude, o.segment_seconds,
      o.sample_period, o.noise, o.seed, 3 * n, 3 * n + 1, 4 * n);
  io::write_file_atomically(dir + "/README.md", readme);
}

}  // namespace mcnn::experiments
