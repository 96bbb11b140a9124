#include "mcnn/control/planner.hpp"

#include <filesystem>

#include "mcnn/io/numeric_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mcnn::control {

SinusoidPlanner::SinusoidPlanner(Eigen::VectorXd amplitude, double frequency, Eigen::VectorXd phase,
                                 Eigen::VectorXd offset)
    : amplitude_(std::move(amplitude)), phase_(std::move(phase)), offset_(std::move(offset)), frequency_(frequency) {
  if (phase_.size() != amplitude_.size() || offset_.size() != amplitude_.size() || amplitude_.size() == 0) {
    throw std::invalid_argument(
        fmt::format("sinusoid planner: amplitude, phase and offset need one entry per joint (got {}, {}, {})",
                    amplitude_.size(), phase_.size(), offset_.size()));
  }
  if (!(frequency_ > 0.0) || !std::isfinite(frequency_)) {
    throw std::invalid_argument(fmt::format("sinusoid planner: frequency must be finite and > 0 (got {})", frequency_));
  }
  if (!amplitude_.allFinite() || !phase_.allFinite() || !offset_.allFinite()) {
    throw std::invalid_argument("sinusoid planner: amplitude, phase and offset must be finite");
  }
}

void SinusoidPlanner::set_change(double time, double amplitude_scale, double frequency_scale) {
  if (!std::isfinite(time) || !(amplitude_scale >= 0.0) || !std::isfinite(amplitude_scale) ||
      !(frequency_scale > 0.0) || !std::isfinite(frequency_scale)) {
    throw std::invalid_argument(
        fmt::format("sinusoid planner: change needs a finite time, amplitude_scale >= 0 and frequency_scale > 0 (got "
                    "{}, {}, {})",
                    time, amplitude_scale, frequency_scale));
  }
  change_time_ = time;
  amplitude_scale_ = amplitude_scale;
  frequency_scale_ = frequency_scale;
}

void SinusoidPlanner::sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot) const noexcept {
  const double w0 = 2.0 * std::numbers::pi * frequency_;
  const bool changed = t >= change_time_;
  const double w = changed ? w0 * frequency_scale_ : w0;
  const double gain = changed ? amplitude_scale_ : 1.0;
  const double angle = changed ? w * (t - change_time_) + w0 * change_time_ : w * t;
  for (Eigen::Index n = 0; n < amplitude_.size(); ++n) {
    const double a = angle + phase_[n];
    q[n] = offset_[n] + gain * amplitude_[n] * std::sin(a);
    qdot[n] = w * gain * amplitude_[n] * std::cos(a);
  }
}

MinimumJerkPlanner::MinimumJerkPlanner(Eigen::VectorXd start, Eigen::VectorXd goal, double t0, double duration)
    : start_(std::move(start)), goal_(std::move(goal)), t0_(t0), duration_(duration) {
  if (start_.size() != goal_.size() || start_.size() == 0) {
    throw std::invalid_argument(fmt::format(
        "minimum-jerk planner: start and goal need one entry per joint (got {} and {})", start_.size(), goal_.size()));
  }
  if (!(duration_ > 0.0) || !std::isfinite(duration_) || !std::isfinite(t0_)) {
    throw std::invalid_argument(
        fmt::format("minimum-jerk planner: duration must be finite and > 0 (got {})", duration_));
  }
}

void MinimumJerkPlanner::sample(double t, Eigen::Ref<Eigen::VectorXd> q,
                                Eigen::Ref<Eigen::VectorXd> qdot) const noexcept {
  const double tau = std::clamp((t - t0_) / duration_, 0.0, 1.0);
  const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
  const double ds =
      (t > t0_ && t < t0_ + duration_) ? tau * tau * (30.0 + tau * (-60.0 + 30.0 * tau)) / duration_ : 0.0;
  for (Eigen::Index n = 0; n < start_.size(); ++n) {
    const double delta = goal_[n] - start_[n];
    q[n] = start_[n] + delta * s;
    qdot[n] = delta * ds;
  }
}

TableTrajectoryPlanner::TableTrajectoryPlanner(const Eigen::MatrixXd& table) : table_(table) {
  if (table_.cols() < 3 || (table_.cols() - 1) % 2 != 0) {
    throw std::invalid_argument(fmt::format(
        "trajectory table: expected 1 + 2N columns (time, N positions, N velocities), got {}", table_.cols()));
  }
  joints_ = static_cast<int>((table_.cols() - 1) / 2);
  if (table_.rows() < 2) throw std::invalid_argument("trajectory table: needs at least two rows");
  if (!table_.allFinite()) throw std::invalid_argument("trajectory table: values must be finite");
  for (Eigen::Index r = 1; r < table_.rows(); ++r) {
    if (!(table_(r, 0) > table_(r - 1, 0))) {
      throw std::invalid_argument(fmt::format("trajectory table: row {}: time {} does not increase (previous {})",
                                              r + 1, table_(r, 0), table_(r - 1, 0)));
    }
  }
}

TableTrajectoryPlanner TableTrajectoryPlanner::from_file(const std::string& path, int joints) {
  const io::NumericTable t = io::read_numeric_table(path);
  if (t.data.cols() != 1 + 2 * joints) {
    throw std::invalid_argument(fmt::format("{}: expected {} columns (time, {} positions, {} velocities), got {}", path,
                                            1 + 2 * joints, joints, joints, t.data.cols()));
  }
  try {
    return TableTrajectoryPlanner(t.data);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

void TableTrajectoryPlanner::sample(double t, Eigen::Ref<Eigen::VectorXd> q,
                                    Eigen::Ref<Eigen::VectorXd> qdot) const noexcept {
  const Eigen::Index rows = table_.rows();
  const int N = joints_;
  if (t <= table_(0, 0) || t >= table_(rows - 1, 0)) {
    const Eigen::Index r = t <= table_(0, 0) ? 0 : rows - 1;
    for (int n = 0; n < N; ++n) {
      q[n] = table_(r, 1 + n);
      qdot[n] = 0.0;
    }
    return;
  }
  // Binary search for the interval [t_r, t_{r+1}) containing t.
  Eigen::Index lo = 0, hi = rows - 1;
  while (hi - lo > 1) {
    const Eigen::Index mid = (lo + hi) / 2;
    (table_(mid, 0) <= t ? lo : hi) = mid;
  }
  const double a = (t - table_(lo, 0)) / (table_(hi, 0) - table_(lo, 0));
  for (int n = 0; n < N; ++n) {
    q[n] = (1.0 - a) * table_(lo, 1 + n) + a * table_(hi, 1 + n);
    qdot[n] = (1.0 - a) * table_(lo, 1 + N + n) + a * table_(hi, 1 + N + n);
  }
}

std::shared_ptr<const Planner> SinusoidPlanner::from_yaml(const io::YamlReader& rd, const YAML::Node& node, int N,
                                                          const std::string&) {
  Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(N), phase = amplitude, offset = amplitude;
  double f = 0.25;
  double change_time = std::numeric_limits<double>::infinity(), amplitude_scale = 1.0, frequency_scale = 1.0;
  YAML::Node change_node;
  bool have_change = false;
  rd.for_each_key(node, "reference", {"type", "amplitude", "frequency", "phase", "offset", "change"},
                  [&](const std::string& k, const YAML::Node& v) {
                    if (k == "amplitude") amplitude = rd.vector(v, "reference.amplitude", N);
                    if (k == "phase") phase = rd.vector(v, "reference.phase", N);
                    if (k == "offset") offset = rd.vector(v, "reference.offset", N);
                    if (k == "frequency") f = rd.number(v, "reference.frequency");
                    if (k == "change") {
                      change_node = v;
                      have_change = true;
                      bool have_time = false;
                      rd.for_each_key(v, "reference.change", {"time", "amplitude_scale", "frequency_scale"},
                                      [&](const std::string& ck, const YAML::Node& cv) {
                                        const double x = rd.number(cv, "reference.change." + ck);
                                        if (ck == "time") {
                                          change_time = x;
                                          have_time = true;
                                        }
                                        if (ck == "amplitude_scale") amplitude_scale = x;
                                        if (ck == "frequency_scale") frequency_scale = x;
                                      });
                      if (!have_time) rd.fail(v, "reference.change.time", "missing: when the reference changes");
                    }
                  });
  auto planner = std::make_shared<SinusoidPlanner>(amplitude, f, phase, offset);
  if (have_change) {
    try {
      planner->set_change(change_time, amplitude_scale, frequency_scale);
    } catch (const std::invalid_argument& e) {
      rd.fail(change_node, "reference.change", e.what());
    }
  }
  return planner;
}

std::shared_ptr<const Planner> MinimumJerkPlanner::from_yaml(const io::YamlReader& rd, const YAML::Node& node, int N,
                                                             const std::string&) {
  Eigen::VectorXd start = Eigen::VectorXd::Zero(N), goal = start;
  double t0 = 0.0, duration = 1.0;
  rd.for_each_key(node, "reference", {"type", "start", "goal", "t0", "duration"},
                  [&](const std::string& k, const YAML::Node& v) {
                    if (k == "start") start = rd.vector(v, "reference.start", N);
                    if (k == "goal") goal = rd.vector(v, "reference.goal", N);
                    if (k == "t0") t0 = rd.number(v, "reference.t0");
                    if (k == "duration") duration = rd.number(v, "reference.duration");
                  });
  return std::make_shared<MinimumJerkPlanner>(start, goal, t0, duration);
}

std::shared_ptr<const Planner> TableTrajectoryPlanner::from_yaml(const io::YamlReader& rd, const YAML::Node& node,
                                                                 int N, const std::string& dir) {
  std::string file;
  rd.for_each_key(node, "reference", {"type", "file"}, [&](const std::string& k, const YAML::Node& v) {
    if (k == "file") file = rd.scalar<std::string>(v, "reference.file", "a file name");
  });
  if (file.empty()) rd.fail(node, "reference.file", "missing: a table reference needs 'file'");
  const std::filesystem::path path =
      std::filesystem::path(file).is_absolute() ? std::filesystem::path(file) : std::filesystem::path(dir) / file;
  return std::make_shared<TableTrajectoryPlanner>(TableTrajectoryPlanner::from_file(path.string(), N));
}

}  // namespace mcnn::control
