#include "mcnn/control/pid_ring_guard.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace mcnn::control {

PidRingGuard::PidRingGuard(int joints, double amplitude, double band_ratio, double window_ticks, double recovery_ticks,
                           int second_lag)
    : amplitude_(amplitude), band_ratio_(band_ratio), window_(window_ticks), recovery_(recovery_ticks) {
  const auto check = [](bool ok, const char* what, double value) {
    if (!ok) throw std::invalid_argument(fmt::format("PID ring guard: {} (got {})", what, value));
  };
  check(joints >= 1, "joints must be ≥ 1", joints);
  check(amplitude > 0.0 && std::isfinite(amplitude), "the amplitude must be finite and > 0", amplitude);
  check(band_ratio > 0.0 && std::isfinite(band_ratio), "the band ratio must be finite and > 0", band_ratio);
  check(window_ticks >= 2.0 && std::isfinite(window_ticks), "the window must be ≥ 2 ticks", window_ticks);
  check(recovery_ticks >= 1.0 && std::isfinite(recovery_ticks), "the recovery time must be ≥ 1 tick", recovery_ticks);
  check(second_lag == 0 || second_lag >= 2, "the second lag must be 0 (none) or ≥ 2 ticks", second_lag);
  scale_.resize(joints);
  change_energy_.resize(joints);
  sum_energy_.resize(joints);
  previous_command_.resize(joints);
  const int lagged = second_lag > 0 ? joints : 0;
  lag_change_energy_.resize(lagged);
  lag_sum_energy_.resize(lagged);
  lag_history_.resize(lagged, second_lag);
  lag_votes_.resize(lagged);
  reset();
}

void PidRingGuard::reset() {
  scale_.setOnes();
  change_energy_.setZero();
  sum_energy_.setZero();
  previous_command_.setZero();
  lag_change_energy_.setZero();
  lag_sum_energy_.setZero();
  lag_history_.setZero();
  lag_slot_ = 0;
  lag_votes_.setZero();
  observed_ = voting_ticks_ = 0;
}

void PidRingGuard::apply(Eigen::Ref<Eigen::VectorXd> e) const noexcept {
  if (active()) e.array() *= scale_.array();
}

void PidRingGuard::observe(const Eigen::Ref<const Eigen::VectorXd>& command,
                           const Eigen::Ref<const Eigen::VectorXd>& torque_scale, bool adapt) noexcept {
  if (!active()) return;
  const bool lagged = lag_history_.size() > 0;
  ++observed_;
  const bool voting = lagged && !adapt && static_cast<double>(observed_) > window_;
  if (voting) ++voting_ticks_;
  for (Eigen::Index n = 0; n < scale_.size(); ++n) {
    const double change = command[n] - previous_command_[n], sum = command[n] + previous_command_[n];
    change_energy_[n] += (change * change - change_energy_[n]) / window_;
    sum_energy_[n] += (sum * sum - sum_energy_[n]) / window_;
    previous_command_[n] = command[n];
    if (lagged) {
      double& oldest = lag_history_(n, lag_slot_);  // τ_n(k − m), replaced by τ_n(k)
      const double lag_change = command[n] - oldest, lag_sum = command[n] + oldest;
      lag_change_energy_[n] += (lag_change * lag_change - lag_change_energy_[n]) / window_;
      lag_sum_energy_[n] += (lag_sum * lag_sum - lag_sum_energy_[n]) / window_;
      oldest = command[n];
      if (voting && lag_change_energy_[n] > band_ratio_ * lag_sum_energy_[n]) lag_votes_[n] += 1.0;
    }
    if (!adapt) continue;
    const double floor = 2.0 * amplitude_ * torque_scale[n];
    const auto band = [&](double change_energy, double sum_energy) {
      return change_energy > band_ratio_ * sum_energy && change_energy > floor * floor;
    };
    const bool ringing = band(change_energy_[n], sum_energy_[n]) ||
                         (second_pair_on(n) && band(lag_change_energy_[n], lag_sum_energy_[n]));
    if (ringing) {
      scale_[n] *= 1.0 - 1.0 / window_;
    } else {
      scale_[n] += (1.0 - scale_[n]) / recovery_;
    }
  }
  if (lagged) lag_slot_ = static_cast<int>((lag_slot_ + 1) % lag_history_.cols());
}

bool PidRingGuard::consistent() const noexcept {
  return (scale_.array() > 0.0).all() && (scale_.array() <= 1.0).all() && (change_energy_.array() >= 0.0).all() &&
         (sum_energy_.array() >= 0.0).all() && previous_command_.allFinite() &&
         (lag_change_energy_.array() >= 0.0).all() && (lag_sum_energy_.array() >= 0.0).all() &&
         lag_history_.allFinite() && lag_slot_ >= 0 &&
         (lag_history_.cols() == 0 ? lag_slot_ == 0 : lag_slot_ < lag_history_.cols()) &&
         (lag_votes_.array() >= 0.0).all() && observed_ >= 0 && voting_ticks_ >= 0 && voting_ticks_ <= observed_ &&
         (lag_votes_.array() <= static_cast<double>(voting_ticks_)).all();
}

}  // namespace mcnn::control
