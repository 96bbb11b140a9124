#include "mcnn/cerebellum/circuit_state.hpp"

#include <type_traits>

namespace mcnn::cerebellum {

void CircuitState::resize(int joints, int channels, int history_ticks, bool turnover) {
  for (Eigen::MatrixXd& w : weights) w = Eigen::MatrixXd::Zero(joints, channels);
  io::for_each_field(signal_fields(), [&](const auto& f) {
    auto& v = this->*f.member;
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      v = Eigen::MatrixXd::Zero(joints, channels);
    } else {
      v = T::Zero(joints);
    }
  });
  io_history = Eigen::MatrixXd::Zero(joints, static_cast<Eigen::Index>(channels) * history_ticks);
  io_turnover = Eigen::MatrixXd::Zero(joints, turnover ? 2 * static_cast<Eigen::Index>(channels) : 0);
  ticks = 0;
}

std::vector<SignalColumn> channel_columns(const CircuitState& s, unsigned output, bool weights) {
  std::vector<SignalColumn> out;
  if (weights) {
    PlasticityRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
      out.push_back(SignalColumn{R::weight, nullptr, nullptr, &s.weight<R>()});
    });
  }
  io::for_each_field(CircuitState::signal_fields(), [&](const auto& f) {
    if constexpr (std::is_same_v<std::decay_t<decltype(s.*f.member)>, Eigen::MatrixXd>) {
      if ((f.outputs & output) != 0) out.push_back(SignalColumn{f.column, nullptr, nullptr, &(s.*f.member)});
    }
  });
  return out;
}

std::vector<SignalColumn> joint_columns(const CircuitState& s, unsigned output) {
  std::vector<SignalColumn> out;
  io::for_each_field(CircuitState::signal_fields(), [&](const auto& f) {
    using T = std::decay_t<decltype(s.*f.member)>;
    if ((f.outputs & output) == 0) return;
    if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      out.push_back(SignalColumn{f.column, &(s.*f.member), nullptr, nullptr});
    } else if constexpr (std::is_same_v<T, Eigen::VectorXi>) {
      out.push_back(SignalColumn{f.column, nullptr, &(s.*f.member), nullptr});
    }
  });
  return out;
}

}  // namespace mcnn::cerebellum
