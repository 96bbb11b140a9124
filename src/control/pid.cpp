#include "mcnn/control/pid.hpp"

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
  if (limit.size() != 0 && (limit.size() != n || !limit.allFinite() || !(limit.minCoeff() > 0.0))) {
    fail(fmt::format("limit: needs {} finite entries > 0, or none", n));
  }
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
  const int W = params_.window;
  head_ = (head_ + 1) % W;
  window_.col(head_) = e;
  filled_ = std::min(filled_ + 1, W);
  const double dt = params_.dt;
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

}  // namespace mcnn::control
