#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/io/per_joint_limit.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/cerebellum/circuit_serialization.hpp"
#include "mcnn/io/field_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace mcnn::control {

double ComputedTorqueParameters::omega(double dt) const {
  constexpr double kCrossover = 2.058;  // |2ω·jx + ω²| = x² at x = ω_c / ω: x² = 2 + √5
  return std::min(2.0 * std::numbers::pi * bandwidth, phase_budget / (kCrossover * (delay + 1) * dt));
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
    case ControllerStatus::bad_period:
      return "the control period is not finite and > 0";
    case ControllerStatus::circuit_rejected:
      return "a cerebellar circuit rejected its tick";
    case ControllerStatus::no_inverse_model:
      return "computed torque needs the plant's inverse model, and it has none or it failed";
  }
  return "unknown status";
}

void ControllerParameters::validate() const {
  pid.validate();
  const int N = joints();
  const auto check_circuit = [&](const cerebellum::CircuitParameters& c, const char* name, int inputs) {
    if (c.joints != N || c.channels != 2 || c.inputs != inputs) {
      throw std::invalid_argument(
          fmt::format("controller: the {} circuit must have {} joints, 2 channels and {} inputs (got {}, {}, {})", name,
                      N, inputs, c.joints, c.channels, c.inputs));
    }
    c.validate();
  };
  const ArchitectureWiring w = effective_wiring();
  if (w.circuits < 0 || w.circuits > 2 || (w.circuits == 2 && w.circuit[0].role == w.circuit[1].role)) {
    throw std::invalid_argument("controller: a wiring has at most two circuits, one per role (forward, inverse)");
  }
  for (int i = 0; i < w.circuits; ++i) {
    const CircuitWiring& c = w.circuit[static_cast<std::size_t>(i)];
    check_circuit(c.role == CircuitRole::forward ? forward_circuit : inverse_circuit, to_string(c.role),
                  c.mossy_fibres(N));
  }
  if (inverse_position && !uses(CircuitRole::inverse)) {
    throw std::invalid_argument(
        "controller: inverse_position needs an inverse circuit (architecture II or IV, or a wiring with one)");
  }
  if (std::isnan(learn_start) || std::isnan(learn_stop) || std::isnan(correct_start)) {
    throw std::invalid_argument("controller: learn_start, learn_stop and correct_start must not be NaN");
  }
  io::check_per_joint_limit(torque_limit, N, "controller: torque_limit");
  if (computed_torque) {
    io::check_bounds(*computed_torque, "controller: computed_torque: ");
    if (computed_torque->delay < 0)
      throw std::invalid_argument(
          fmt::format("controller: computed_torque: delay must be ≥ 0 (got {})", computed_torque->delay));
  }
  if (position_pid) {
    if (computed_torque) throw std::invalid_argument("controller: position_pid and computed_torque exclude each other");
    if (position_pid->inertia.size() != 0 && position_pid->inertia.size() != N)
      throw std::invalid_argument(fmt::format("controller: position_pid needs the inertia of {} joints (got {})", N,
                                              position_pid->inertia.size()));
    io::check_per_joint_limit(position_pid->effort_limit, N, "controller: position_pid: effort_limit");
  }
  if (automatic && w.circuits > 0) {
    automatic->validate(N);
    if (!(learn_start > 0.0)) {
      throw std::invalid_argument(fmt::format(
          "controller: automatic settings need a PID-only phase to measure the reference, errors and torques: "
          "learn_start must be > 0 (got {}){}",
          learn_start, automatic->effort_limit.size() == 0 ? ", and the plant reports no effort limits" : ""));
    }
  }
}

namespace {

/// The configurations of the architecture's circuits, in tick order.
std::vector<cerebellum::CircuitParameters> circuits_of(const ControllerParameters& p) {
  p.validate();
  std::vector<cerebellum::CircuitParameters> out;
  const ArchitectureWiring w = p.effective_wiring();
  for (int i = 0; i < w.circuits; ++i) {
    out.push_back(w.circuit[static_cast<std::size_t>(i)].role == CircuitRole::forward ? p.forward_circuit
                                                                                      : p.inverse_circuit);
  }
  return out;
}

/// x ← min(max(x, −limit), limit) entry by entry; x unchanged when `limit` is empty (no limit).
template <class Vector>
void saturate(Vector&& x, const Eigen::VectorXd& limit) noexcept {
  if (limit.size() != 0) x = x.cwiseMax(-limit).cwiseMin(limit);
}

constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'C', 'T', 'R', 'L'};
constexpr std::int32_t kVersion = 10;  // 2: the automatic settings' statistics; 3: the position PID's integral;
                                       // 4: the dead-time predictor and its signal dqdot_d; 5: the correction
                                       // filter (a first-order low-pass); 6: the correction average; 7: its
                                       // ring holds the last M outputs (M − 1 before); 8: the PID ring guard
                                       // and its signal pid_scale; 9: the guard's second pair of energies;
                                       // 10: the configuration names inverse_position and LWPR's recycle_fields

}  // namespace

CerebellarController::CerebellarController(ControllerParameters params, std::shared_ptr<const Planner> planner)
    : params_(std::move(params)),
      planner_(std::move(planner)),
      wiring_(params_.effective_wiring()),
      pid_((params_.validate(), params_.pid)),
      network_(circuits_of(params_)) {
  const int N = params_.joints();
  if (!planner_ || planner_->joints() != N) {
    throw std::invalid_argument(fmt::format("controller: the planner must have {} joints", N));
  }
  for (const ControllerSignals::Signal& f : ControllerSignals::fields()) signals_.*f.member = Eigen::VectorXd::Zero(N);
  qdot_ = Eigen::VectorXd::Zero(N);
  mf_ = Eigen::VectorXd::Zero(3 * N);  // the most a wiring row asks for (CircuitWiring::mossy_fibres)
  teach_ = Eigen::VectorXd::Zero(N);
  out_ = Eigen::VectorXd::Zero(N);
  tau_prev_ = tau_applied_ = Eigen::VectorXd::Zero(N);
  e_pid_ = Eigen::VectorXd::Zero(N);
  errors_ = Eigen::MatrixXd::Zero(N, 2);
  for (Eigen::VectorXd* v : {&qddot_des_, &q_scratch_, &qdot_plus_, &qdot_minus_, &tau_ct_})
    *v = Eigen::VectorXd::Zero(N);
  auto_ = params_.automatic ? AutoScaling(N, *params_.automatic) : AutoScaling(N, AutoScalingParameters{});
  if (params_.ilc) {
    const double period = planner_->period();
    if (!(period > 0.0))
      throw std::invalid_argument("controller: ilc needs a periodic reference (a sinusoid), this one has no period");
    const auto ticks = static_cast<Eigen::Index>(std::lround(period / params_.pid.dt));
    if (ticks < 2 || ticks > 10000000)
      throw std::invalid_argument(fmt::format("controller: ilc: the reference period holds {} ticks", ticks));
    ilc_table_ = Eigen::MatrixXd::Zero(ticks, N);
  }
  if (params_.automatic && params_.automatic->dead_time_predictor && params_.automatic->sensor_delay > 0 &&
      params_.uses(CircuitRole::forward)) {
    const double forgetting = 1.0 - std::min(params_.pid.dt / params_.automatic->predictor_memory, 1.0);
    predictor_ = DeadTimePredictor(N, params_.automatic->sensor_delay, std::max(forgetting, 1e-6));
  }
  if (params_.automatic && params_.automatic->pid_ring_guard && wiring_.circuits > 0) {
    const AutoScalingParameters& a = *params_.automatic;
    ring_guard_ = PidRingGuard(N, a.ring_amplitude, a.ring_band_ratio, a.ring_window,
                               std::max(1.0, a.ring_recovery / params_.pid.dt), a.ring_second_lag);
  }
  signals_.pid_scale.setOnes();
  if (params_.position_pid) position_gains_ = tune_position_pid(*params_.position_pid, params_.pid.dt);
  position_integral_ = tau_position_ = Eigen::VectorXd::Zero(N);
  const int average = params_.automatic ? params_.automatic->correction_average : 1;
  correction_history_ = Eigen::MatrixXd::Zero(N, average > 1 ? average : 0);
}

const cerebellum::Circuit* CerebellarController::circuit_named(const char* name) const noexcept {
  for (int i = 0; i < wiring_.circuits; ++i) {
    if (std::strcmp(to_string(wiring_.circuit[static_cast<std::size_t>(i)].role), name) == 0)
      return &network_.circuit(i);
  }
  return nullptr;
}

const Eigen::VectorXd& CerebellarController::value(LoopSignal s) const noexcept {
  switch (s) {
    case LoopSignal::qdot_r:
      return signals_.qdot_r;
    case LoopSignal::qdot:
      return qdot_;
    case LoopSignal::tau_prev:
      return tau_prev_;
    case LoopSignal::epsilon:
      return signals_.epsilon;
    case LoopSignal::e_fb:
      return signals_.e_fb;
    case LoopSignal::e_tot:
      return signals_.e_tot;
    case LoopSignal::dtau_c:
      return signals_.dtau_c;
    case LoopSignal::q_r:
      return signals_.q_r;
    case LoopSignal::dqdot_c:
      break;
  }
  return signals_.dqdot_c;
}

ControllerStatus CerebellarController::update(double t, double period, const Eigen::Ref<const Eigen::VectorXd>& q,
                                              const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                              Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  const int N = params_.joints();
  if (q.size() != N || qdot.size() != N || tau.size() != N) return ControllerStatus::wrong_size;
  if (!std::isfinite(t) || !q.allFinite() || !qdot.allFinite()) return ControllerStatus::non_finite_measurement;
  if (!(period > 0.0) || !std::isfinite(period)) return ControllerStatus::bad_period;
  ControllerSignals& s = signals_;
  planner_->sample(t, s.q_r, s.qdot_r);
  qdot_ = qdot;
  s.epsilon = s.q_r - q;
  s.e_fb = s.qdot_r - qdot;
  s.learning = t >= params_.learn_start && t < params_.learn_stop;
  s.correcting = t >= params_.correct_start;
  s.dqdot_c.setZero();
  s.dtau_c.setZero();
  const bool automatic = params_.automatic.has_value();
  if (automatic && s.learning) auto_.finalise();  // the PID-only phase ends: the scales are fixed
  if (predictor_.active()) {
    // The torque the robot applied over the last tick: the command saturated at its effort limits.
    tau_applied_ = tau_prev_;
    saturate(tau_applied_, params_.automatic->effort_limit);
    predictor_.step(qdot_, tau_applied_, auto_.scale(LoopSignal::tau_prev), auto_.scale(LoopSignal::qdot), s.learning,
                    s.dqdot_d);
    if (!s.correcting) s.dqdot_d.setZero();
  }
  s.e_tot = s.e_fb + s.dqdot_c + s.dqdot_d;
  ControllerStatus status = ControllerStatus::ok;
  // The circuits in the order of the wiring table (docs/model.md §5).
  for (int i = 0; i < wiring_.circuits; ++i) {
    const CircuitWiring& w = wiring_.circuit[static_cast<std::size_t>(i)];
    mf_.head(N) = value(w.mossy[0]);
    mf_.segment(N, N) = value(w.mossy[1]);
    if (w.position) mf_.tail(N) = value(LoopSignal::q_r);
    teach_ = value(w.teach);
    errors_.col(0) = value(w.errors[0]);
    errors_.col(1) = value(w.errors[1]);
    if (automatic) {  // unit-scale circuit signals (auto_scaling.hpp)
      mf_.head(N).array() /= auto_.scale(w.mossy[0]).array();
      mf_.segment(N, N).array() /= auto_.scale(w.mossy[1]).array();
      if (w.position) mf_.tail(N).array() /= auto_.scale(LoopSignal::q_r).array();
      teach_.array() /= auto_.teach_scale(w.teach).array();
      errors_.col(0).array() /= auto_.scale(w.errors[0]).array();
      errors_.col(1).array() /= auto_.scale(w.errors[1]).array();
    }
    cerebellum::Circuit& c = network_.circuit(i);
    c.set_learning(s.learning);
    const cerebellum::CircuitStatus cs = c.tick(mf_.head(w.mossy_fibres(N)), teach_, errors_, out_);
    if (automatic) out_.array() *= auto_.output_gain(w.output).array();
    if (!cerebellum::succeeded(cs)) {
      failure_ = {to_string(w.role), cs};
      return ControllerStatus::circuit_rejected;
    }
    if (cs == cerebellum::CircuitStatus::granular_capacity_grown) status = ControllerStatus::granular_capacity_grown;
    if (w.output == LoopSignal::dtau_c && correction_history_.cols() > 1 && s.correcting) {
      // docs/model.md §9.6: Δτ_c(k) = (o(k) + o(k−1) + … + o(k−M+1)) / M, the o of ticks before correct_start 0
      // (the ring starts all zero). Before correct_start the output reaches nothing, so nothing is averaged.
      const Eigen::Index M = correction_history_.cols();
      correction_history_.col(correction_slot_) = out_;  // o(k) replaces o(k − M)
      correction_slot_ = static_cast<int>((correction_slot_ + 1) % M);
      out_ = correction_history_.rowwise().sum() / static_cast<double>(M);
    }
    if (s.correcting) (w.output == LoopSignal::dqdot_c ? s.dqdot_c : s.dtau_c) = out_;
    if (w.output == LoopSignal::dqdot_c) s.e_tot = s.e_fb + s.dqdot_c + s.dqdot_d;
  }
  if (params_.computed_torque) {
    // q̈_r by a central difference of the planner's q̇_r (h = 1 ms), then the critically damped error law.
    constexpr double h = 1e-3;
    planner_->sample(t + h, q_scratch_, qdot_plus_);
    planner_->sample(t - h, q_scratch_, qdot_minus_);
    const double w = params_.computed_torque->omega(params_.pid.dt);
    qddot_des_ = (qdot_plus_ - qdot_minus_) / (2.0 * h) + 2.0 * w * s.e_fb + w * w * s.epsilon;
    if (!inverse_model_ || !inverse_model_(q, qdot, qddot_des_, tau_ct_)) return ControllerStatus::no_inverse_model;
    s.dtau_c += tau_ct_;
  }
  Eigen::Index ilc_phase = 0;
  if (params_.ilc) {
    const Eigen::Index P = ilc_table_.rows();
    ilc_phase = static_cast<Eigen::Index>(std::llround(t / params_.pid.dt)) % P;
    if (s.correcting) s.dtau_c += ilc_table_.row(ilc_phase).transpose();
  }
  e_pid_ = value(wiring_.pid_error);
  if (params_.computed_torque) {
    s.tau_fb.setZero();  // computed torque replaces the weak PID
  } else if (params_.position_pid) {
    // Conditional anti-windup: a joint integrates only while its command stays inside the limit.
    const PositionPidGains& g = position_gains_;
    tau_position_ = g.kp.cwiseProduct(s.epsilon) + g.kd.cwiseProduct(s.e_fb);
    for (Eigen::Index n = 0; n < s.epsilon.size(); ++n) {
      const double z = position_integral_[n] + s.epsilon[n] * period;
      const double candidate = tau_position_[n] + g.ki[n] * z + s.dtau_c[n];
      const Eigen::VectorXd& limit = params_.position_pid->effort_limit;
      if (limit.size() == 0 || std::abs(candidate) <= limit[n]) position_integral_[n] = z;
    }
    s.tau_fb = tau_position_ + g.ki.cwiseProduct(position_integral_);
  } else {
    ring_guard_.apply(e_pid_);  // σ ⊙ e (docs/model.md §9.8)
    pid_.step(e_pid_, period, s.tau_fb);
    // σ adapts once the scales are fixed (T is known from learn_start on; the guard exists only in auto mode).
    ring_guard_.observe(s.tau_fb, auto_.scale(LoopSignal::tau_prev), t >= params_.learn_start);
    if (ring_guard_.active()) s.pid_scale = ring_guard_.scale();
  }
  if (params_.ilc && s.learning) {
    // Trial to trial: what the feedback did now, plus a position term, moves the feed-forward λ ticks earlier.
    const Eigen::Index P = ilc_table_.rows();
    const Eigen::Index row = ((ilc_phase - params_.ilc->lead) % P + P) % P;
    const double w = 2.0 * std::numbers::pi / (static_cast<double>(P) * params_.pid.dt);
    ilc_table_.row(row) += params_.ilc->gain * (s.tau_fb + w * params_.pid.kp.cwiseProduct(s.epsilon)).transpose();
    saturate(ilc_table_.row(row).transpose(), params_.torque_limit);
  }
  s.tau_tot = s.tau_fb + s.dtau_c;
  saturate(s.tau_tot, params_.torque_limit);
  tau_prev_ = s.tau_tot;
  tau = s.tau_tot;
  if (automatic && t < params_.learn_start) auto_.observe(s.q_r, s.qdot_r, s.epsilon, s.e_fb, qdot_, s.tau_fb);
  return status;
}

void CerebellarController::reset() {
  pid_.reset();
  network_.reset();
  for (const ControllerSignals::Signal& f : ControllerSignals::fields()) (signals_.*f.member).setZero();
  qdot_.setZero();
  tau_prev_.setZero();
  auto_ = AutoScaling(params_.joints(), params_.automatic.value_or(AutoScalingParameters{}));
  ilc_table_.setZero();
  if (predictor_.active()) predictor_.reset();
  if (ring_guard_.active()) ring_guard_.reset();
  signals_.pid_scale.setOnes();
  correction_history_.setZero();
  correction_slot_ = 0;
  position_integral_.setZero();
  signals_.learning = signals_.correcting = false;
  failure_ = {};
}

namespace {
/// The controller state file's contents after its configuration, in order (one description for
/// writing and reading).
struct ControllerStateRecord {
  Eigen::MatrixXd ilc;
  Eigen::VectorXd position_integral, tau_prev, qdot;
  ControllerSignals signals;
  std::string pid, network;
  AutoScaling automatic;
  DeadTimePredictor predictor;
  Eigen::MatrixXd correction_history;
  int correction_slot = 0;
  PidRingGuard ring_guard;

  template <class A>
  void describe(A& a, int N) {
    a.vector("tau_prev", tau_prev, N);
    a.vector("qdot", qdot, N);
    for (const ControllerSignals::Signal& f : ControllerSignals::fields()) a.vector("signals", signals.*f.member, N);
    a.scalar("learning", signals.learning);
    a.scalar("correcting", signals.correcting);
    a.scalar("pid", pid);
    a.scalar("network", network);
    automatic.describe(a);
    a.matrix("ilc", ilc, static_cast<int>(ilc.rows()), N);
    a.vector("position_integral", position_integral, N);
    predictor.describe(a);
    a.matrix("correction history", correction_history, N, static_cast<int>(correction_history.cols()));
    a.scalar("correction slot", correction_slot);
    ring_guard.describe(a);
  }
};
}  // namespace

std::string CerebellarController::save_state() const {
  io::detail::BinaryWriter w;
  std::string config = controller_parameters_json(params_);
  w.scalar("config", config);
  ControllerStateRecord record{ilc_table_,
                               position_integral_,
                               tau_prev_,
                               qdot_,
                               signals_,
                               pid_.save_state(),
                               network_.state_bytes(),
                               auto_,
                               predictor_,
                               correction_history_,
                               correction_slot_,
                               ring_guard_};
  record.describe(w, params_.joints());
  return io::detail::seal(kMagic, kVersion, w.out);
}

void CerebellarController::restore_state(const std::string& bytes, const std::string& where) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(fmt::format("cannot restore controller state '{}': {}", where, why));
  };
  try {
    const std::string payload = io::detail::unseal(bytes, kMagic, kVersion, "controller state");
    io::detail::BinaryReader r(payload.data(), payload.size());
    std::string config;
    r.scalar("config", config);
    const std::string mine = controller_parameters_json(params_);
    if (config != mine) {
      fail("its configuration differs from this controller's: " + cerebellum::first_json_difference(config, mine));
    }
    ControllerStateRecord record{ilc_table_, position_integral_,  tau_prev_,        qdot_,      signals_, "", "", auto_,
                                 predictor_, correction_history_, correction_slot_, ring_guard_};
    record.describe(r, params_.joints());
    if (r.position() != payload.size()) fail("trailing bytes");
    if (!record.predictor.consistent()) fail("a delay of the dead-time predictor is out of its range");
    if (!record.ring_guard.consistent()) fail("the PID ring guard's scale or energies are out of their range");
    if (record.correction_slot < 0 ||
        (record.correction_slot > 0 && record.correction_slot >= correction_history_.cols()))
      fail("the correction average's slot is out of its range");
    // Check on copies, then commit by copy-assignment (the arrays keep their addresses).
    Pid pid_copy = pid_;
    pid_copy.restore_state(record.pid, where);
    network_.load_state_bytes(record.network, where);  // checks every circuit before it changes any
    pid_ = pid_copy;
    tau_prev_ = record.tau_prev;
    qdot_ = record.qdot;
    signals_ = record.signals;
    auto_ = record.automatic;
    ilc_table_ = record.ilc;
    position_integral_ = record.position_integral;
    predictor_ = record.predictor;
    ring_guard_ = record.ring_guard;
    correction_history_ = record.correction_history;
    correction_slot_ = record.correction_slot;
    failure_ = {};
  } catch (const io::detail::FormatError& e) {
    fail(e.what());
  }
}

bool ControllerParameters::uses(CircuitRole role) const noexcept {
  const ArchitectureWiring w = effective_wiring();
  for (int i = 0; i < w.circuits; ++i) {
    if (w.circuit[static_cast<std::size_t>(i)].role == role) return true;
  }
  return false;
}

std::string controller_parameters_json(const ControllerParameters& p) {
  const auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  nlohmann::json j;
  j["architecture"] = to_string(p.architecture);
  j["inverse_position"] = p.inverse_position;
  j["pid"] = {{"kp", vec(p.pid.kp)},    {"ki", vec(p.pid.ki)}, {"kd", vec(p.pid.kd)},
              {"window", p.pid.window}, {"dt", p.pid.dt},      {"limit", vec(p.pid.limit)}};
  const auto time = [](double t) {
    return std::isfinite(t) ? nlohmann::json(t) : nlohmann::json(t > 0 ? "inf" : "-inf");
  };
  j["learn_start"] = time(p.learn_start);
  j["learn_stop"] = time(p.learn_stop);
  j["correct_start"] = time(p.correct_start);
  j["torque_limit"] = vec(p.torque_limit);
  if (p.computed_torque) {
    j["computed_torque"] = io::fields_json(*p.computed_torque);
    j["computed_torque"].update(io::fields_json(*p.computed_torque, ComputedTorqueParameters::derived_fields()));
  }
  if (p.ilc) j["ilc"] = io::fields_json(*p.ilc);
  if (p.position_pid) {
    j["position_pid"] = io::fields_json(*p.position_pid);
    j["position_pid"].update(io::fields_json(*p.position_pid, PositionPidParameters::derived_fields()));
  }
  if (p.automatic) {
    j["automatic"] = io::fields_json(*p.automatic);
    j["automatic"].update(io::fields_json(*p.automatic, AutoScalingParameters::derived_fields()));
  }
  const ArchitectureWiring w = p.effective_wiring();
  if (p.custom_wiring) {
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < w.circuits; ++i) {
      const CircuitWiring& c = w.circuit[static_cast<std::size_t>(i)];
      rows.push_back({to_string(c.role), static_cast<int>(c.mossy[0]), static_cast<int>(c.mossy[1]),
                      static_cast<int>(c.teach), static_cast<int>(c.errors[0]), static_cast<int>(c.errors[1]),
                      static_cast<int>(c.output), c.position});
    }
    j["custom_wiring"] = {{"circuits", rows}, {"pid_error", static_cast<int>(w.pid_error)}};
  }
  for (int i = 0; i < w.circuits; ++i) {
    const CircuitRole role = w.circuit[static_cast<std::size_t>(i)].role;
    j[std::string(to_string(role)) + "_circuit"] = nlohmann::json::parse(
        cerebellum::circuit_parameters_json(role == CircuitRole::forward ? p.forward_circuit : p.inverse_circuit));
  }
  return j.dump();
}

}  // namespace mcnn::control
