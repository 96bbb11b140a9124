#include "mcnn/plants/torque_disturbance.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mcnn::plants {

TorqueDisturbance::TorqueDisturbance(int joints) {
  if (joints < 1) throw std::invalid_argument("torque disturbance: needs at least one joint");
  out_ = Eigen::VectorXd::Zero(joints);
  random_value_ = Eigen::VectorXd::Zero(joints);
}

void TorqueDisturbance::check(const Eigen::VectorXd& v, const char* what) const {
  if (v.size() != out_.size() || !v.allFinite()) {
    throw std::invalid_argument(
        fmt::format("torque disturbance: {} needs {} finite entries (got {})", what, out_.size(), v.size()));
  }
}

void TorqueDisturbance::add_step(double t0, Eigen::VectorXd value) {
  check(value, "step value");
  if (!std::isfinite(t0)) throw std::invalid_argument("torque disturbance: step time must be finite");
  steps_.push_back({t0, std::move(value)});
}

void TorqueDisturbance::add_sinusoid(Eigen::VectorXd amplitude, double frequency, Eigen::VectorXd phase) {
  check(amplitude, "sinusoid amplitude");
  check(phase, "sinusoid phase");
  if (!(frequency > 0.0) || !std::isfinite(frequency))
    throw std::invalid_argument("torque disturbance: frequency must be > 0");
  sines_.push_back({std::move(amplitude), frequency, std::move(phase)});
}

void TorqueDisturbance::set_random(Eigen::VectorXd amplitude, double hold) {
  check(amplitude, "random amplitude");
  if (!(hold > 0.0) || !std::isfinite(hold))
    throw std::invalid_argument("torque disturbance: random hold time must be > 0");
  if (amplitude.minCoeff() < 0.0) throw std::invalid_argument("torque disturbance: random amplitude must be >= 0");
  random_amplitude_ = std::move(amplitude);
  hold_ = hold;
}

void TorqueDisturbance::reset(std::uint64_t seed) {
  rng_.seed(seed);
  uniform_.reset();
  next_draw_ = 0.0;
  random_value_.setZero();
}

const Eigen::VectorXd& TorqueDisturbance::at(double t) noexcept {
  out_.setZero();
  for (const Step& s : steps_) {
    if (t >= s.t0) out_ += s.value;
  }
  const double two_pi = 2.0 * std::numbers::pi;
  for (const Sine& s : sines_) {
    for (Eigen::Index n = 0; n < out_.size(); ++n)
      out_[n] += s.amplitude[n] * std::sin(two_pi * s.frequency * t + s.phase[n]);
  }
  if (hold_ > 0.0) {
    while (t >= next_draw_) {
      for (Eigen::Index n = 0; n < out_.size(); ++n) random_value_[n] = random_amplitude_[n] * uniform_(rng_);
      next_draw_ += hold_;
    }
    out_ += random_value_;
  }
  return out_;
}

}  // namespace mcnn::plants
