#include "mcnn/plants/sensor_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace mcnn::plants {

SensorModel::SensorModel(int joints, SensorParameters p) : p_(p) {
  if (joints < 1) throw std::invalid_argument("sensor model: needs at least one joint");
  if (p.position_noise < 0.0 || p.velocity_noise < 0.0 || p.delay < 0) {
    throw std::invalid_argument(fmt::format("sensor model: noise amplitudes and delay must be >= 0 (got {}, {}, {})",
                                            p.position_noise, p.velocity_noise, p.delay));
  }
  q_line_ = Eigen::MatrixXd::Zero(joints, p.delay + 1);
  v_line_ = Eigen::MatrixXd::Zero(joints, p.delay + 1);
  q_out_ = Eigen::VectorXd::Zero(joints);
  qdot_out_ = Eigen::VectorXd::Zero(joints);
  reset(0);
}

void SensorModel::reset(std::uint64_t seed) {
  rng_.seed(seed);
  uniform_.reset();
  normal_.reset();
  head_ = -1;
  filled_ = 0;
}

double SensorModel::draw(double amplitude) noexcept {
  if (amplitude == 0.0) return 0.0;
  switch (p_.noise) {
    case NoiseKind::uniform:
      return amplitude * uniform_(rng_);
    case NoiseKind::gaussian:
      return amplitude * normal_(rng_);
    case NoiseKind::none:
      return 0.0;
  }
  return 0.0;
}

void SensorModel::sense(const Eigen::Ref<const Eigen::VectorXd>& q,
                        const Eigen::Ref<const Eigen::VectorXd>& qdot) noexcept {
  const int slots = p_.delay + 1;
  head_ = (head_ + 1) % slots;
  q_line_.col(head_) = q;
  v_line_.col(head_) = qdot;
  if (filled_ == 0) {  // fill the line with the first state
    for (int i = 0; i < slots; ++i) {
      q_line_.col(i) = q;
      v_line_.col(i) = qdot;
    }
  }
  filled_ = std::min(filled_ + 1, slots);
  const int oldest = (head_ + 1) % slots;  // the state of d ticks ago
  for (Eigen::Index n = 0; n < q.size(); ++n) {
    q_out_[n] = q_line_(n, oldest) + draw(p_.position_noise);
    qdot_out_[n] = v_line_(n, oldest) + draw(p_.velocity_noise);
  }
}

}  // namespace mcnn::plants
