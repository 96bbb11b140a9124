#include "mcnn/control/pid_ring_guard.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace mcnn::control {

PidRingGuard::PidRingGuard(int joints, double amplitude, double band_ratio, double window_ticks, double recovery_ticks)
    : amplitude_(amplitude), band_ratio_(band_ratio), window_(window_ticks), recovery_(recovery_ticks) {
  const auto check = [](bool ok, const char* what, double value) {
    if (!ok) throw std::invalid_argument(fmt::format("PID ring guard: {} (got {})", what, value));
  };
  check(joints >= 1, "joints must be ≥ 1", joints);
  check(amplitude > 0.0 && std::isfinite(amplitude), "the amplitude must be finite and > 0", amplitude);
  check(band_ratio > 0.0 && std::isfinite(band_ratio), "the band ratio must be finite and > 0", band_ratio);
  check(window_ticks >= 2.0 && std::isfinite(window_ticks), "the window must be ≥ 2 ticks", window_ticks);
  check(recovery_ticks >= 1.0 && std::isfinite(recovery_ticks), "the recovery time must be ≥ 1 tick", recovery_ticks);
  scale_.resize(joints);
  change_energy_.resize(joints);
  sum_energy_.resize(joints);
  previous_command_.resize(joints);
  reset();
}

void PidRingGuard::reset() {
  scale_.setOnes();
  change_energy_.setZero();
  sum_energy_.setZero();
  previous_command_.setZero();
}

void PidRingGuard::apply(Eigen::Ref<Eigen::VectorXd> e) const noexcept {
  if (active()) e.array() *= scale_.array();
}

void PidRingGuard::observe(const Eigen::Ref<const Eigen::VectorXd>& command,
                           const Eigen::Ref<const Eigen::VectorXd>& torque_scale, bool adapt) noexcept {
  if (!active()) return;
  for (Eigen::Index n = 0; n < scale_.size(); ++n) {
    const double change = command[n] - previous_command_[n], sum = command[n] + previous_command_[n];
    change_energy_[n] += (change * change - change_energy_[n]) / window_;
    sum_energy_[n] += (sum * sum - sum_energy_[n]) / window_;
    previous_command_[n] = command[n];
    if (!adapt) continue;
    const double floor = 2.0 * amplitude_ * torque_scale[n];
    const bool ringing = change_energy_[n] > band_ratio_ * sum_energy_[n] && change_energy_[n] > floor * floor;
    if (ringing) {
      scale_[n] *= 1.0 - 1.0 / window_;
    } else {
      scale_[n] += (1.0 - scale_[n]) / recovery_;
    }
  }
}

bool PidRingGuard::consistent() const noexcept {
  return (scale_.array() > 0.0).all() && (scale_.array() <= 1.0).all() && (change_energy_.array() >= 0.0).all() &&
         (sum_energy_.array() >= 0.0).all() && previous_command_.allFinite();
}

}  // namespace mcnn::control
