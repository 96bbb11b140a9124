#include "mcnn/control/dead_time_predictor.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace mcnn::control {

namespace {
constexpr double kInitialCovariance = 1e3;  // P₀ = 10³ I in unit scales: the first samples decide
// The delay is a constant of the robot: the evidence for it is kept this many times as long as the fits.
constexpr double kDelayEvidenceRatio = 10.0;
}  // namespace

DeadTimePredictor::DeadTimePredictor(int joints, int max_delay, double forgetting)
    : max_delay_(max_delay),
      forgetting_(forgetting),
      evidence_forgetting_(1.0 - (1.0 - forgetting) / kDelayEvidenceRatio) {
  if (joints < 1) throw std::invalid_argument(fmt::format("dead-time predictor: joints must be ≥ 1 (got {})", joints));
  if (max_delay < 1)
    throw std::invalid_argument(fmt::format("dead-time predictor: the delay must be ≥ 1 tick (got {})", max_delay));
  if (!(forgetting > 0.0 && forgetting <= 1.0))
    throw std::invalid_argument(fmt::format("dead-time predictor: forgetting must be in (0, 1] (got {})", forgetting));
  const int H = max_delay + 1;
  fit_.resize(joints, 2 * H);
  covariance_.resize(joints, 3 * H);
  error_.resize(joints, H);
  torques_.resize(joints, H);
  previous_velocity_.resize(joints);
  chosen_.resize(joints);
  reset();
}

void DeadTimePredictor::reset() {
  ticks_ = 0;
  fit_.setZero();
  covariance_.setZero();
  for (int j = 0; j <= max_delay_; ++j) {
    covariance_.col(3 * j).setConstant(kInitialCovariance);
    covariance_.col(3 * j + 2).setConstant(kInitialCovariance);
  }
  error_.setZero();
  torques_.setZero();
  previous_velocity_.setZero();
  chosen_.setConstant(max_delay_);  // the declared delay until the fits say otherwise
}

void DeadTimePredictor::step(const Eigen::Ref<const Eigen::VectorXd>& qdot,
                             const Eigen::Ref<const Eigen::VectorXd>& tau_applied,
                             const Eigen::Ref<const Eigen::VectorXd>& torque_scale,
                             const Eigen::Ref<const Eigen::VectorXd>& velocity_scale, bool learn,
                             Eigen::Ref<Eigen::VectorXd> prediction) noexcept {
  if (!active()) {
    prediction.setZero();
    return;
  }
  const std::int64_t H = max_delay_ + 1, k = ticks_;
  const auto slot = [H](std::int64_t i) { return static_cast<Eigen::Index>(((i % H) + H) % H); };
  for (Eigen::Index n = 0; n < fit_.rows(); ++n) {
    const double y = qdot[n] / velocity_scale[n];
    // x(k − 1) replaces x(k − H − 1): the columns then hold x(k − 1) … x(k − D − 1).
    if (k >= 1) torques_(n, slot(k - 1)) = tau_applied[n] / torque_scale[n];
    if (learn && k >= H) {
      const double change = y - previous_velocity_[n];
      for (int j = 0; j <= max_delay_; ++j) {
        // RLS on φ = [x(k − j − 1), 1], target y_m(k) − y_m(k − 1).
        const double x = torques_(n, slot(k - j - 1));
        double& b = fit_(n, 2 * j);
        double& c = fit_(n, 2 * j + 1);
        double& P00 = covariance_(n, 3 * j);
        double& P01 = covariance_(n, 3 * j + 1);
        double& P11 = covariance_(n, 3 * j + 2);
        const double e = change - (b * x + c);
        error_(n, j) = evidence_forgetting_ * error_(n, j) + e * e;
        const double Pphi0 = P00 * x + P01, Pphi1 = P01 * x + P11;
        const double gain = 1.0 / (forgetting_ + x * Pphi0 + Pphi1);
        b += gain * Pphi0 * e;
        c += gain * Pphi1 * e;
        P00 = (P00 - gain * Pphi0 * Pphi0) / forgetting_;
        P01 = (P01 - gain * Pphi0 * Pphi1) / forgetting_;
        P11 = (P11 - gain * Pphi1 * Pphi1) / forgetting_;
        const double trace = P00 + P11;
        if (trace > 2.0 * kInitialCovariance) {  // no excitation: keep P from winding up
          const double shrink = 2.0 * kInitialCovariance / trace;
          P00 *= shrink;
          P01 *= shrink;
          P11 *= shrink;
        }
      }
      int best = max_delay_;
      for (int j = max_delay_ - 1; j >= 0; --j)
        if (error_(n, j) < error_(n, best)) best = j;
      chosen_[n] = best;
    }
    previous_velocity_[n] = y;
    const int d = chosen_[n];
    const double b = std::max(fit_(n, 2 * d), 0.0), c = fit_(n, 2 * d + 1);
    double hidden = 0.0;  // Σ_{i=1..d} (b x(k − i) + c)
    for (int i = 1; i <= d; ++i) hidden += b * torques_(n, slot(k - i)) + c;
    prediction[n] = -velocity_scale[n] * hidden;
  }
  ++ticks_;
}

}  // namespace mcnn::control
