#include "mcnn/control/cerebellar_controller.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mcnn::control {

std::string to_string(Architecture a) {
  switch (a) {
    case Architecture::feedback_only:
      return "I";
    case Architecture::inverse:
      return "II";
    case Architecture::forward:
      return "III";
    case Architecture::tandem:
      return "IV";
  }
  return "?";
}

Architecture architecture_from_string(const std::string& s) {
  if (s == "I" || s == "feedback_only") return Architecture::feedback_only;
  if (s == "II" || s == "inverse") return Architecture::inverse;
  if (s == "III" || s == "forward") return Architecture::forward;
  if (s == "IV" || s == "tandem") return Architecture::tandem;
  throw std::invalid_argument(
      "architecture must be I, II, III or IV (or feedback_only, inverse, forward, tandem), got '" + s + "'");
}

const char* describe(ControllerStatus s) noexcept {
  switch (s) {
    case ControllerStatus::ok:
      return "ok";
    case ControllerStatus::granular_capacity_grown:
      return "ok (a granular layer's receptive-field store grew)";
    case ControllerStatus::wrong_size:
      return "q, qdot or tau has the wrong number of entries";
    case ControllerStatus::non_finite_measurement:
      return "time or measurement contains NaN or Inf";
    case ControllerStatus::circuit_rejected:
      return "a cerebellar circuit rejected its tick";
  }
  return "unknown status";
}

void ControllerParameters::validate() const {
  pid.validate();
  const int N = joints();
  const auto check_circuit = [&](const cerebellum::CircuitParameters& c, const char* name) {
    if (c.joints != N || c.channels != 2 || c.inputs != 2 * N) {
      throw std::invalid_argument(
          fmt::format("controller: the {} circuit must have {} joints, 2 channels and {} inputs (got {}, {}, {})", name,
                      N, 2 * N, c.joints, c.channels, c.inputs));
    }
    c.validate();
  };
  if (uses_inverse(architecture)) check_circuit(inverse_circuit, "inverse");
  if (uses_forward(architecture)) check_circuit(forward_circuit, "forward");
  if (std::isnan(learn_start) || std::isnan(learn_stop) || std::isnan(correct_start)) {
    throw std::invalid_argument("controller: learn_start, learn_stop and correct_start must not be NaN");
  }
  if (torque_limit.size() != 0 && (torque_limit.size() != N || !(torque_limit.minCoeff() > 0.0))) {
    throw std::invalid_argument(fmt::format("controller: torque_limit needs {} entries > 0, or none", N));
  }
}

CerebellarController::CerebellarController(ControllerParameters params, std::shared_ptr<const Planner> planner)
    : params_(std::move(params)), planner_(std::move(planner)), pid_((params_.validate(), params_.pid)) {
  const int N = params_.joints();
  if (!planner_ || planner_->joints() != N) {
    throw std::invalid_argument(fmt::format("controller: the planner must have {} joints", N));
  }
  if (uses_inverse(params_.architecture)) inverse_.emplace(params_.inverse_circuit);
  if (uses_forward(params_.architecture)) forward_.emplace(params_.forward_circuit);
  for (Eigen::VectorXd* v : {&signals_.q_r, &signals_.qdot_r, &signals_.epsilon, &signals_.e_fb, &signals_.e_tot,
                             &signals_.tau_fb, &signals_.dtau_c, &signals_.dqdot_c, &signals_.tau_tot}) {
    *v = Eigen::VectorXd::Zero(N);
  }
  mf_ = Eigen::VectorXd::Zero(2 * N);
  teach_ = Eigen::VectorXd::Zero(N);
  out_ = Eigen::VectorXd::Zero(N);
  tau_prev_ = Eigen::VectorXd::Zero(N);
  e_pid_ = Eigen::VectorXd::Zero(N);
  errors_ = Eigen::MatrixXd::Zero(N, 2);
}

ControllerStatus CerebellarController::update(double t, const Eigen::Ref<const Eigen::VectorXd>& q,
                                              const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                              Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  const int N = params_.joints();
  if (q.size() != N || qdot.size() != N || tau.size() != N) return ControllerStatus::wrong_size;
  if (!std::isfinite(t) || !q.allFinite() || !qdot.allFinite()) return ControllerStatus::non_finite_measurement;
  ControllerSignals& s = signals_;
  planner_->sample(t, s.q_r, s.qdot_r);
  s.epsilon = s.q_r - q;
  s.e_fb = s.qdot_r - qdot;
  s.learning = t >= params_.learn_start && t < params_.learn_stop;
  s.correcting = t >= params_.correct_start;
  ControllerStatus status = ControllerStatus::ok;
  const auto tick = [&](cerebellum::Circuit& c) {
    c.set_learning(s.learning);
    const cerebellum::CircuitStatus cs = c.tick(mf_, teach_, errors_, out_);
    if (cs == cerebellum::CircuitStatus::granular_capacity_grown) status = ControllerStatus::granular_capacity_grown;
    return cerebellum::succeeded(cs);
  };

  // Forward model first (III, IV).
  s.dqdot_c.setZero();
  if (forward_) {
    mf_.head(N) = s.qdot_r;
    mf_.tail(N) = tau_prev_;
    teach_ = qdot;
    errors_.col(0) = s.epsilon;
    errors_.col(1) = s.e_fb;
    if (!tick(*forward_)) return ControllerStatus::circuit_rejected;
    if (s.correcting) s.dqdot_c = out_;
  }
  s.e_tot = s.e_fb + s.dqdot_c;

  // Inverse model (II, IV).
  s.dtau_c.setZero();
  if (inverse_) {
    mf_.head(N) = s.qdot_r;
    mf_.tail(N) = qdot;
    teach_ = tau_prev_;
    errors_.col(0) = s.epsilon;
    errors_.col(1) = forward_ ? s.e_tot : s.e_fb;
    if (!tick(*inverse_)) return ControllerStatus::circuit_rejected;
    if (s.correcting) s.dtau_c = out_;
  }

  e_pid_ = forward_ ? s.e_tot : s.e_fb;
  pid_.step(e_pid_, s.tau_fb);
  s.tau_tot = s.tau_fb + s.dtau_c;
  if (params_.torque_limit.size() != 0)
    s.tau_tot = s.tau_tot.cwiseMax(-params_.torque_limit).cwiseMin(params_.torque_limit);
  tau_prev_ = s.tau_tot;
  tau = s.tau_tot;
  return status;
}

}  // namespace mcnn::control
