#pragma once
/// @file
/// Trajectory planners: the reference q_r(t), q̇_r(t) of every joint (docs/model.md §5).

#include "mcnn/io/yaml_reader.hpp"

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <limits>
#include <memory>
#include <string>

namespace mcnn::control {

/// A reference trajectory. `sample` is called on the control path: real-time safe, no allocation.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Number of joints.
  virtual int joints() const noexcept = 0;
  /// q_r(t) and q̇_r(t) into q and qdot (each `joints()` entries, sized by the caller).
  virtual void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot) const noexcept = 0;
  /// The period of the reference if it has one (used as the MAE period), else 0.
  virtual double period() const noexcept { return 0.0; }
};

/// q_r,n(t) = offset_n + A_n sin(2π f t + φ_n), q̇_r,n(t) = 2π f A_n cos(2π f t + φ_n) (docs/model.md §5, II.3.1–2).
/// An optional change at time T (a reference outside the range learned first): from T on the
/// amplitudes are a·A and the frequency b·f, with the phase continuous at T:
/// q_r,n(t) = offset_n + a A_n sin(2π b f (t − T) + 2π f T + φ_n).
class SinusoidPlanner final : public Planner {
 public:
  /// Reads a `reference: {type, amplitude, frequency, phase, offset}` section for `joints` joints
  /// (planner_registry.hpp).
  static std::shared_ptr<const Planner> from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                                  const std::string& dir);
  /// One entry per joint in amplitude, phase and offset; f > 0 in Hz shared by all joints.
  /// Throws std::invalid_argument for size mismatches or a non-positive or non-finite frequency.
  SinusoidPlanner(Eigen::VectorXd amplitude, double frequency, Eigen::VectorXd phase, Eigen::VectorXd offset);
  /// The change of the class comment: from `time` [s] on, amplitudes × amplitude_scale (≥ 0) and
  /// frequency × frequency_scale (> 0). Throws std::invalid_argument for non-finite or bad values.
  void set_change(double time, double amplitude_scale, double frequency_scale);
  int joints() const noexcept override { return static_cast<int>(amplitude_.size()); }
  void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot) const noexcept override;
  /// 1/f (the period before the change).
  double period() const noexcept override { return 1.0 / frequency_; }

 private:
  Eigen::VectorXd amplitude_, phase_, offset_;
  double frequency_;
  double change_time_ = std::numeric_limits<double>::infinity();
  double amplitude_scale_ = 1.0, frequency_scale_ = 1.0;
};

/// Minimum-jerk point-to-point move from `start` to `goal` over [t0, t0 + duration]:
/// q = start + (goal − start) s(τ), s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − t0)/duration clamped to [0, 1];
/// before t0 the reference rests at `start`, after the move at `goal`.
class MinimumJerkPlanner final : public Planner {
 public:
  /// Reads a `reference: {type, start, goal, t0, duration}` section for `joints` joints (planner_registry.hpp).
  static std::shared_ptr<const Planner> from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                                  const std::string& dir);
  MinimumJerkPlanner(Eigen::VectorXd start, Eigen::VectorXd goal, double t0, double duration);
  int joints() const noexcept override { return static_cast<int>(start_.size()); }
  void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot) const noexcept override;

 private:
  Eigen::VectorXd start_, goal_;
  double t0_, duration_;
};

/// A recorded trajectory: rows (t, q_1..q_N, q̇_1..q̇_N) with strictly increasing t, linearly
/// interpolated; held constant (with q̇ = 0) before the first and after the last sample.
class TableTrajectoryPlanner final : public Planner {
 public:
  /// Reads a `reference: {type, file (relative to `dir`)}` section for `joints` joints (planner_registry.hpp).
  static std::shared_ptr<const Planner> from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                                  const std::string& dir);
  /// `table` is rows × (1 + 2N). Throws std::invalid_argument for a wrong column count, fewer than two
  /// rows, non-increasing times or non-finite values.
  explicit TableTrajectoryPlanner(const Eigen::MatrixXd& table);
  /// Reads the table from a numeric text or CSV file (errors name the file, line and column).
  static TableTrajectoryPlanner from_file(const std::string& path, int joints);
  int joints() const noexcept override { return joints_; }
  void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot) const noexcept override;

 private:
  Eigen::MatrixXd table_;
  int joints_;
};

}  // namespace mcnn::control
