#include "mcnn/control/pid.hpp"
#include "mcnn/io/per_joint_limit.hpp"

#include "io/binary_archive.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mcnn::control {

PidParameters PidParameters::thesis_wrist() {
  PidParameters p;
  p.kp = Eigen::Vector3d(2.9, 2.3, 2.35);
  p.ki = Eigen::Vector3d(1.94, 1.9, 1.9);
  p.kd = Eigen::Vector3d(0.005, 0.0001, 0.0004);
  return p;
}

void PidParameters::validate() const {
  const auto n = kp.size();
  const auto fail = [](const std::string& m) { throw std::invalid_argument("PID parameter " + m); };
  if (n == 0) fail("kp: needs one gain per joint");
  if (ki.size() != n || kd.size() != n)
    fail(fmt::format("ki, kd: need {} entries like kp (got {} and {})", n, ki.size(), kd.size()));
  for (const auto* g : {&kp, &ki, &kd}) {
    if (!g->allFinite() || g->minCoeff() < 0.0) fail("gains must be finite and >= 0");
  }
  if (window < 2) fail(fmt::format("window must be >= 2 samples (got {})", window));
  if (!(dt > 0.0) || !std::isfinite(dt)) fail(fmt::format("dt must be finite and > 0 (got {})", dt));
  if (!io::is_per_joint_limit(limit, n)) fail(io::per_joint_limit_problem(limit, n, "limit"));
}

Pid::Pid(PidParameters params) : params_(std::move(params)) {
  params_.validate();
  window_ = Eigen::MatrixXd::Zero(params_.joints(), params_.window);
  previous_ = Eigen::VectorXd::Zero(params_.joints());
  integral_ = Eigen::VectorXd::Zero(params_.joints());
}

void Pid::reset() noexcept {
  window_.setZero();
  previous_.setZero();
  integral_.setZero();
  head_ = 0;
  filled_ = 0;
}

void Pid::step(const Eigen::Ref<const Eigen::VectorXd>& e, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  step(e, params_.dt, tau);
}

void Pid::step(const Eigen::Ref<const Eigen::VectorXd>& e, double period, Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  const int W = params_.window;
  head_ = (head_ + 1) % W;
  window_.col(head_) = e;
  filled_ = std::min(filled_ + 1, W);
  const double dt = period;
  for (int n = 0; n < params_.joints(); ++n) {
    // Trapezoids between consecutive samples of the window; the oldest sample pairs with e = 0 while
    // the window is still filling (e(i) = 0 for i < 0).
    double sum = 0.0;
    const int intervals = filled_ < W ? filled_ : W - 1;
    for (int i = 0; i < intervals; ++i) {
      const int a = (head_ - i + W) % W;
      const double older = (i + 1 < filled_) ? window_(n, (head_ - i - 1 + W) % W) : 0.0;
      sum += 0.5 * (window_(n, a) + older);
    }
    integral_[n] = dt * sum;
    double u = params_.kp[n] * e[n] + params_.ki[n] * integral_[n] + params_.kd[n] * (e[n] - previous_[n]) / dt;
    if (params_.limit.size() != 0) u = std::clamp(u, -params_.limit[n], params_.limit[n]);
    tau[n] = u;
    previous_[n] = e[n];
  }
}

namespace {
constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'P', 'I', 'D', '1'};
}

std::string Pid::save_state() const {
  io::detail::BinaryWriter w;
  int joints = params_.joints(), window = params_.window, head = head_, filled = filled_;
  Eigen::MatrixXd m = window_;
  Eigen::VectorXd previous = previous_, integral = integral_;
  w.scalar("joints", joints);
  w.scalar("window", window);
  w.scalar("head", head);
  w.scalar("filled", filled);
  w.matrix("window samples", m, joints, window);
  w.vector("previous", previous, joints);
  w.vector("integral", integral, joints);
  return io::detail::seal(kMagic, 1, w.out);
}

void Pid::restore_state(const std::string& bytes, const std::string& where) {
  try {
    const std::string payload = io::detail::unseal(bytes, kMagic, 1, "PID state");
    io::detail::BinaryReader r(payload.data(), payload.size());
    int joints = 0, window = 0, head = 0, filled = 0;
    r.scalar("joints", joints);
    r.scalar("window", window);
    if (joints != params_.joints() || window != params_.window) {
      throw io::detail::FormatError(fmt::format("it is for {} joints and a window of {} (this PID: {} and {})", joints,
                                                window, params_.joints(), params_.window));
    }
    r.scalar("head", head);
    r.scalar("filled", filled);
    if (head < 0 || head >= window || filled < 0 || filled > window)
      throw io::detail::FormatError("bad window indices");
    Eigen::MatrixXd m;
    Eigen::VectorXd previous, integral;
    r.matrix("window samples", m, joints, window);
    r.vector("previous", previous, joints);
    r.vector("integral", integral, joints);
    if (r.position() != payload.size()) throw io::detail::FormatError("trailing bytes");
    window_ = m;
    previous_ = previous;
    integral_ = integral;
    head_ = head;
    filled_ = filled;
  } catch (const io::detail::FormatError& e) {
    throw std::runtime_error(fmt::format("cannot restore PID state '{}': {}", where, e.what()));
  }
}

}  // namespace mcnn::control
