#include "mcnn/plants/torque_disturbance.hpp"

#include "io/binary_archive.hpp"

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

namespace {
constexpr char kDisturbanceMagic[8] = {'M', 'C', 'N', 'N', 'D', 'I', 'S', 'T'};
}

namespace {
/// The fields of the state, in the order of the record.
template <class A>
void describe(A& a, int joints, Eigen::VectorXd& value, double& next, std::mt19937_64& rng,
              std::uniform_real_distribution<double>& uniform) {
  a.vector("random value", value, joints);
  a.scalar("next draw", next);
  io::detail::random_state(a, "rng", rng);
  io::detail::random_state(a, "uniform", uniform);
}
}  // namespace

std::string TorqueDisturbance::save_state() const {
  Eigen::VectorXd value = random_value_;
  double next = next_draw_;
  std::mt19937_64 rng = rng_;
  std::uniform_real_distribution<double> uniform = uniform_;
  return io::detail::write_record(kDisturbanceMagic, 1,
                                  [&](auto& w) { describe(w, joints(), value, next, rng, uniform); });
}

void TorqueDisturbance::restore_state(const std::string& bytes, const std::string& where) {
  Eigen::VectorXd value;
  double next = 0.0;
  std::mt19937_64 rng;
  std::uniform_real_distribution<double> uniform;
  io::detail::read_record(bytes, kDisturbanceMagic, 1, "disturbance state", where,
                          [&](auto& r) { describe(r, joints(), value, next, rng, uniform); });
  random_value_ = value;
  next_draw_ = next;
  rng_ = rng;
  uniform_ = uniform;
}

TorqueDisturbance TorqueDisturbance::from_yaml(const io::YamlReader& rd, const YAML::Node& node, int N) {
  TorqueDisturbance d(N);
  try {
    rd.for_each_key(
        node, "disturbance", {"steps", "sinusoids", "random"}, [&](const std::string& k, const YAML::Node& v) {
          const std::string key = "disturbance." + k;
          if (k == "random") {
            Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(N);
            double hold = 0.5;
            rd.for_each_key(v, key, {"amplitude", "hold"}, [&](const std::string& rk, const YAML::Node& rv) {
              if (rk == "amplitude") amplitude = rd.vector(rv, key + ".amplitude", N);
              if (rk == "hold") hold = rd.number(rv, key + ".hold");
            });
            d.set_random(amplitude, hold);
            return;
          }
          if (!v.IsSequence()) rd.fail(v, key, "expected a list");
          for (const auto& item : v) {
            if (k == "steps") {
              double t = 0.0;
              Eigen::VectorXd torque = Eigen::VectorXd::Zero(N);
              rd.for_each_key(item, key, {"time", "torque"}, [&](const std::string& sk, const YAML::Node& sv) {
                if (sk == "time") t = rd.number(sv, key + ".time");
                if (sk == "torque") torque = rd.vector(sv, key + ".torque", N);
              });
              d.add_step(t, torque);
            } else {
              Eigen::VectorXd amplitude = Eigen::VectorXd::Zero(N), phase = amplitude;
              double f = 1.0;
              rd.for_each_key(item, key, {"amplitude", "frequency", "phase"},
                              [&](const std::string& sk, const YAML::Node& sv) {
                                if (sk == "amplitude") amplitude = rd.vector(sv, key + ".amplitude", N);
                                if (sk == "phase") phase = rd.vector(sv, key + ".phase", N);
                                if (sk == "frequency") f = rd.number(sv, key + ".frequency");
                              });
              d.add_sinusoid(amplitude, f, phase);
            }
          }
        });
  } catch (const io::ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    rd.fail(node, "disturbance", e.what());
  }
  return d;
}

}  // namespace mcnn::plants
