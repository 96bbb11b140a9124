#pragma once
// The trampoline that lets a Python subclass of mcnn.control.Planner serve as a reference.

#include "bindings.hpp"

#include "mcnn/control/planner.hpp"

#include <optional>

namespace mcnn::python {

/// A Planner whose sample() is a Python method. joints and period are fixed at construction, so only
/// sample() takes the GIL. An exception raised by it is kept (q_r, q̇_r become NaN, so the update that
/// asked is rejected) and raised again by `raise_pending`.
class PythonPlanner : public control::Planner {
 public:
  PythonPlanner(int joints, double period) : joints_(joints), period_(period) {
    if (joints < 1) throw py::value_error("Planner: joints must be >= 1");
    if (!(period >= 0.0) || !std::isfinite(period)) throw py::value_error("Planner: period must be finite and >= 0");
  }
  int joints() const noexcept override { return joints_; }
  double period() const noexcept override { return period_; }
  void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qdot) const noexcept override;
  /// Raises the exception the last sample() kept, if any.
  void raise_pending() const;

 private:
  int joints_;
  double period_;
  mutable std::optional<py::error_already_set> error_;
};

}  // namespace mcnn::python
