#include "mcnn/control/auto_scaling.hpp"

#include "mcnn/io/field_json.hpp"
#include "mcnn/io/per_joint_limit.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace mcnn::control {

void AutoScalingParameters::validate(int joints) const {
  io::check_bounds(*this, "controller.auto.");
  io::check_per_joint_limit(effort_limit, joints, "controller.auto: effort_limit");
  if (const std::string problem = ring_second_lag_problem(); !problem.empty())
    throw std::invalid_argument("controller.auto.ring_second_lag: " + problem);
  const std::string conflict = purkinje_range_conflict();
  if (!conflict.empty()) throw std::invalid_argument("controller.auto.purkinje_range_min: " + conflict);
}

std::string AutoScalingParameters::ring_second_lag_problem() const {
  if (ring_second_lag != 1) return "";  // the field's bounds refuse negative lags
  return "must be 0 (no second pair) or at least 2 ticks (got 1: the first pair's lag)";
}

std::string AutoScalingParameters::purkinje_range_conflict() const {
  if (purkinje_range_min <= purkinje_range) return "";
  return fmt::format("must be at most purkinje_range = {} (got {})", purkinje_range, purkinje_range_min);
}

void AutoScalingParameters::configure_circuit(cerebellum::CircuitParameters& circuit, double dt,
                                              bool keep_agreement) const {
  validate(circuit.joints);
  for (cerebellum::JointParameters& j : circuit.joint) {
    j.range_signal = {-purkinje_range, purkinje_range};
    j.dcn_range_factor = nuclear_range / purkinje_range;
    j.output_gain = 1.0;
    j.purkinje_range_gain = purkinje_range_gain;
    j.purkinje_range_floor = purkinje_range_min / purkinje_range;
    j.purkinje_range_ticks = std::max(1.0, purkinje_range_time / dt);
    j.mf_dcn_loop_gain_max = mf_dcn_loop_gain;
    j.pc_dcn_gain_max = pc_dcn_gain;
    j.io_dcn_nonnegative = io_dcn_nonnegative;
    j.pc_dcn_needs_pf = pc_dcn_gate;
  }
  if (circuit.lwpr.max_fields == 0) {  // bounded and preallocated (docs/model.md §9.2)
    circuit.lwpr.max_fields = std::max(granular_fields, circuit.lwpr.capacity);
    circuit.lwpr.capacity = circuit.lwpr.max_fields;
  }
  if (granular_nearest_offset) circuit.lwpr.nearest_offset = true;  // docs/model.md §9.2
  if (granular_recycle_fields) circuit.lwpr.recycle_fields = true;  // docs/model.md §9.2
  for (std::size_t i = 0; i < circuit.channel.size(); ++i) {
    cerebellum::ChannelParameters& ch = circuit.channel[i];
    ch.range_io = {-1.0, 1.0};
    if (!keep_agreement) {
      // Channels are joint-major: channel i is error channel i mod C of its joint (0: ε, 1: e_fb / e_tot).
      const bool velocity = i % static_cast<std::size_t>(circuit.channels) != 0;
      cerebellum::IoDcnRule& rule = ch.rule<cerebellum::IoDcnRule>();
      rule.agreement = 1.0;
      rule.crossing_penalty = velocity ? io_crossing_penalty_velocity : io_crossing_penalty;
      rule.agreement_lag = 2 * sensor_delay + 1;
      rule.fast_penalty = io_fast_penalty;
      rule.oscillation_penalty = io_oscillation_penalty;
      rule.oscillation_ticks = static_cast<int>(std::clamp(std::round(io_oscillation_time / dt), 1.0, 1e7));
    }
  }
}

std::vector<std::string_view> AutoScalingParameters::io_dcn_keys() {
  return {"agreement", "crossing_penalty", "agreement_lag", "fast_penalty", "oscillation_penalty", "oscillation_ticks"};
}

std::vector<std::string_view> AutoScalingParameters::derived_circuit_keys() {
  std::vector<std::string_view> keys = io::field_names<cerebellum::JointParameters>();
  keys.emplace_back("range_io");
  return keys;
}

AutoScaling::AutoScaling(int joints, AutoScalingParameters p) : p_(std::move(p)) {
  p_.validate(joints);
  for (Eigen::VectorXd* v : {&qr_min_, &qr_max_, &qdotr_max_, &eps_sq_, &efb_sq_, &qdot_max_, &tau_max_})
    *v = Eigen::VectorXd::Zero(joints);
  ones_ = Eigen::VectorXd::Ones(joints);
  for (Eigen::VectorXd* v : {&s_pos_, &s_eps_, &s_efb_, &s_vel_, &s_tau_, &g_fwd_, &t_vel_, &t_tau_}) *v = ones_;
}

void AutoScaling::observe(const Eigen::Ref<const Eigen::VectorXd>& q_r, const Eigen::Ref<const Eigen::VectorXd>& qdot_r,
                          const Eigen::Ref<const Eigen::VectorXd>& epsilon,
                          const Eigen::Ref<const Eigen::VectorXd>& e_fb, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                          const Eigen::Ref<const Eigen::VectorXd>& tau_fb) noexcept {
  if (finalised_) return;
  if (count_ == 0) {  // (a ?: of two Eigen expressions would build a heap temporary)
    qr_min_ = q_r;
    qr_max_ = q_r;
  } else {
    qr_min_ = qr_min_.cwiseMin(q_r);
    qr_max_ = qr_max_.cwiseMax(q_r);
  }
  qdotr_max_ = qdotr_max_.cwiseMax(qdot_r.cwiseAbs());
  eps_sq_ += epsilon.cwiseAbs2();
  efb_sq_ += e_fb.cwiseAbs2();
  qdot_max_ = qdot_max_.cwiseMax(qdot.cwiseAbs());
  tau_max_ = tau_max_.cwiseMax(tau_fb.cwiseAbs());
  ++count_;
}

void AutoScaling::finalise() noexcept {
  if (finalised_) return;
  const double n = count_ > 0 ? static_cast<double>(count_) : 1.0;
  const double floor = p_.min_scale;
  for (Eigen::Index j = 0; j < ones_.size(); ++j) {
    const double amplitude = reference_amplitude(j);
    const double speed = qdotr_max_[j];
    s_eps_[j] = std::max(floor, amplitude > 0.0 ? p_.error_fraction * amplitude : std::sqrt(eps_sq_[j] / n));
    s_efb_[j] = std::max(floor, speed > 0.0 ? p_.error_fraction * speed : std::sqrt(efb_sq_[j] / n));
    s_vel_[j] = std::max(floor, speed > 0.0 ? speed : qdot_max_[j]);
    s_tau_[j] = std::max(floor, p_.effort_limit.size() != 0 ? p_.effort_limit[j] : p_.torque_from_pid * tau_max_[j]);
    g_fwd_[j] = p_.forward_gain * s_vel_[j];
    t_vel_[j] = p_.teach_factor * s_vel_[j];
    t_tau_[j] = p_.teach_factor * s_tau_[j];
  }
  set_position_scale();
  finalised_ = true;
}

double AutoScaling::reference_amplitude(Eigen::Index n) const noexcept {
  return count_ > 0 ? 0.5 * (qr_max_[n] - qr_min_[n]) : 0.0;
}

void AutoScaling::set_position_scale() noexcept {
  for (Eigen::Index j = 0; j < ones_.size(); ++j) s_pos_[j] = std::max(p_.min_scale, reference_amplitude(j));
}

const Eigen::VectorXd& AutoScaling::scale(LoopSignal s) const noexcept {
  if (!finalised_) return ones_;
  switch (s) {
    case LoopSignal::qdot_r:
    case LoopSignal::qdot:
    case LoopSignal::dqdot_c:
      return s_vel_;
    case LoopSignal::tau_prev:
    case LoopSignal::dtau_c:
      return s_tau_;
    case LoopSignal::epsilon:
      return s_eps_;
    case LoopSignal::q_r:
      return s_pos_;
    case LoopSignal::e_fb:
    case LoopSignal::e_tot:
      return s_efb_;
  }
  return ones_;
}

const Eigen::VectorXd& AutoScaling::teach_scale(LoopSignal s) const noexcept {
  if (!finalised_) return ones_;
  return s == LoopSignal::tau_prev || s == LoopSignal::dtau_c                           ? t_tau_
         : s == LoopSignal::qdot || s == LoopSignal::qdot_r || s == LoopSignal::dqdot_c ? t_vel_
                                                                                        : scale(s);
}

const Eigen::VectorXd& AutoScaling::output_gain(LoopSignal output) const noexcept {
  if (!finalised_) return ones_;
  return output == LoopSignal::dqdot_c ? g_fwd_ : s_tau_;
}

std::string AutoScaling::report_json() const {
  const auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json j;
  j["finalised"] = finalised_;
  j["pid_only_ticks"] = count_;
  j["position_error_range"] = vec(s_eps_);
  j["position_scale"] = vec(s_pos_);
  j["velocity_error_range"] = vec(s_efb_);
  j["velocity_scale"] = vec(s_vel_);
  j["torque_scale"] = vec(s_tau_);
  j["inverse_output_gain"] = vec(s_tau_);
  j["forward_output_gain"] = vec(g_fwd_);
  j["torque_source"] = p_.effort_limit.size() != 0 ? "effort limits" : "PID-only torques";
  j["parameters"] = io::fields_json(p_);
  return j.dump();
}

}  // namespace mcnn::control
