#include "mcnn/control/position_pid.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace mcnn::control {

PositionPidGains tune_position_pid(const PositionPidParameters& p, double dt) {
  if (p.inertia.size() == 0 || !p.inertia.allFinite() || !(p.inertia.minCoeff() > 0.0))
    throw std::invalid_argument("position_pid: the joints' inertia must be given, every entry finite and > 0");
  if (p.delay < 0) throw std::invalid_argument(fmt::format("position_pid: delay must be ≥ 0 (got {})", p.delay));
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("position_pid: dt must be finite and > 0");
  if (!(p.phase_budget > 0.0 && p.phase_budget <= 1.2))
    throw std::invalid_argument(fmt::format("position_pid: phase_budget must be in (0, 1.2] (got {})", p.phase_budget));
  const Eigen::Index N = p.inertia.size();
  const Eigen::VectorXd ratio = p.inertia_ratio.size() == 0 ? Eigen::VectorXd::Ones(N) : p.inertia_ratio;
  if (ratio.size() != N || !ratio.allFinite() || !(ratio.minCoeff() >= 1.0))
    throw std::invalid_argument(fmt::format("position_pid: inertia_ratio needs {} entries ≥ 1, or none", N));
  constexpr double kCrossover = 3.0550;  // crossover of ω(3s² + 3ωs + ω²)/s³ in units of ω
  PositionPidGains g;
  g.bandwidth = (p.phase_budget / (kCrossover * (p.delay + 1) * dt)) * ratio.cwiseInverse();
  const Eigen::ArrayXd w = g.bandwidth.array(), J = p.inertia.array();
  g.kp = 3.0 * J * w * w;
  g.ki = J * w * w * w;
  g.kd = 3.0 * J * w;
  return g;
}

}  // namespace mcnn::control
