#include "mcnn/control/inverse_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace mcnn::control {

Eigen::VectorXd joint_inertia(const InverseModel& model, const Eigen::VectorXd& q) {
  const Eigen::Index N = q.size();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(N);
  Eigen::VectorXd tau0(N), tau(N), unit(N), inertia(N);
  if (!model || !model(q, zero, zero, tau0))
    throw std::invalid_argument("joint inertia: the plant has no inverse model (analytic and MuJoCo plants have one)");
  for (Eigen::Index n = 0; n < N; ++n) {
    unit = zero;
    unit[n] = 1.0;
    if (!model(q, zero, unit, tau)) throw std::invalid_argument("joint inertia: the plant's inverse model failed");
    inertia[n] = tau[n] - tau0[n];
    if (!std::isfinite(inertia[n]) || !(inertia[n] > 0.0))
      throw std::invalid_argument(fmt::format(
          "joint inertia: joint {} has inertia {} at the start configuration (must be > 0)", n + 1, inertia[n]));
  }
  return inertia;
}

JointInertiaRange reference_joint_inertia(const InverseModel& model, const Planner& reference, double span,
                                          int samples) {
  if (!(span > 0.0) || !std::isfinite(span) || samples < 1)
    throw std::invalid_argument("joint inertia: the reference span must be finite and > 0, with at least one sample");
  const int N = reference.joints();
  Eigen::VectorXd q(N), qdot(N);
  JointInertiaRange range{Eigen::VectorXd::Constant(N, std::numeric_limits<double>::infinity()),
                          Eigen::VectorXd::Zero(N)};
  for (int k = 0; k < samples; ++k) {
    reference.sample(span * k / samples, q, qdot);
    const Eigen::VectorXd J = joint_inertia(model, q);
    range.smallest = range.smallest.cwiseMin(J);
    range.largest = range.largest.cwiseMax(J);
  }
  return range;
}

}  // namespace mcnn::control
