#pragma once
/// @file
/// What the controller senses: the plant's q and q̇ delayed by d control ticks, plus additive noise
/// (uniform U(−a, a) or Gaussian N(0, a²), seeded) on positions and/or velocities. docs/model.md §6.1 case B uses
/// U(−0.1, 0.1) on the sensed variables.

#include "mcnn/io/field_table.hpp"
#include "mcnn/io/yaml_reader.hpp"

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <random>
#include <string>

namespace mcnn::plants {

enum class NoiseKind { none, uniform, gaussian };

struct SensorParameters {
  NoiseKind noise = NoiseKind::none;
  double position_noise = 0.0;
  double velocity_noise = 0.0;
  int delay = 0;

  /// The `sensors:` section of an experiment file.
  static constexpr auto fields() {
    using P = SensorParameters;
    using io::field;
    return std::make_tuple(
        field("noise", &P::noise, "none, uniform U(−a, a) or gaussian N(0, a²)"),
        field("position", &P::position_noise, "a for positions (half-width, or standard deviation)", "rad",
              io::non_negative),
        field("velocity", &P::velocity_noise, "a for velocities", "rad/s", io::non_negative),
        field("delay", &P::delay, "d: the controller sees the state of d ticks ago", "ticks", io::Bounds{0.0, 1e6}));
  }
  /// Reads a `sensors:` section (io::ConfigError naming the key).
  static SensorParameters from_yaml(const io::YamlReader& rd, const YAML::Node& section);
};

class SensorModel {
 public:
  /// Throws std::invalid_argument for negative amplitudes or delay.
  SensorModel(int joints, SensorParameters p);
  /// Clears the delay line and reseeds the noise (same seed, same noise sequence).
  void reset(std::uint64_t seed);
  /// Records the true state of this tick and returns the sensed one (delayed, noisy). Real-time safe.
  /// During the first d ticks the delay line repeats the first state.
  void sense(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot) noexcept;
  /// The delay line, the last output and the noise generators as bytes, and their inverse (exact).
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& where);
  const Eigen::VectorXd& q() const noexcept { return q_out_; }
  const Eigen::VectorXd& qdot() const noexcept { return qdot_out_; }

 private:
  double draw(double amplitude) noexcept;
  SensorParameters p_;
  Eigen::MatrixXd q_line_, v_line_;  // joints × (d + 1) ring buffers
  int head_ = -1, filled_ = 0;
  Eigen::VectorXd q_out_, qdot_out_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace mcnn::plants

template <>
struct mcnn::io::EnumNames<mcnn::plants::NoiseKind> {
  static constexpr std::array<std::pair<std::string_view, plants::NoiseKind>, 3> values{
      {{"none", plants::NoiseKind::none},
       {"uniform", plants::NoiseKind::uniform},
       {"gaussian", plants::NoiseKind::gaussian}}};
};
