#pragma once
/// @file
/// External torque added to the command before it reaches the plant: a sum of steps
/// (value from time t0 on), sinusoids (A sin(2π f t + φ)) and a seeded random torque (uniform in
/// ±amplitude, redrawn every `hold` seconds), each with one value per joint.

#include "mcnn/io/yaml_reader.hpp"

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace mcnn::plants {

class TorqueDisturbance {
 public:
  explicit TorqueDisturbance(int joints);
  /// Reads a `disturbance: {steps: [{time, torque}], sinusoids: [{amplitude, frequency, phase}],
  /// random: {amplitude, hold}}` section for `joints` joints (io::ConfigError naming the key).
  static TorqueDisturbance from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints);
  /// τ_ext += value from time t0 on.
  void add_step(double t0, Eigen::VectorXd value);
  /// τ_ext += amplitude ⊙ sin(2π frequency t + phase).
  void add_sinusoid(Eigen::VectorXd amplitude, double frequency, Eigen::VectorXd phase);
  /// τ_ext += U(±amplitude) per joint, redrawn every `hold` > 0 seconds from a generator seeded by reset.
  void set_random(Eigen::VectorXd amplitude, double hold);
  /// Reseeds the random part (same seed, same torques).
  void reset(std::uint64_t seed);
  /// The disturbance at time t (call with non-decreasing t). Real-time safe.
  const Eigen::VectorXd& at(double t) noexcept;
  int joints() const noexcept { return static_cast<int>(out_.size()); }
  /// The random part's generator, held value and next draw time as bytes, and their inverse (exact).
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& where);

 private:
  struct Step {
    double t0;
    Eigen::VectorXd value;
  };
  struct Sine {
    Eigen::VectorXd amplitude;
    double frequency;
    Eigen::VectorXd phase;
  };
  void check(const Eigen::VectorXd& v, const char* what) const;
  std::vector<Step> steps_;
  std::vector<Sine> sines_;
  Eigen::VectorXd random_amplitude_, random_value_, out_;
  double hold_ = 0.0, next_draw_ = 0.0;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
};

}  // namespace mcnn::plants
