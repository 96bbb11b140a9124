#pragma once
/// @file
/// The weak feedback controller of the thesis (docs/model.md §4): an independent-joint PID on an error e_n,
///   τ_n = KP_n e_n(k) + KI_n I_n(k) + KD_n (e_n(k) − e_n(k−1)) / dt,
/// where I_n(k) is the trapezoidal integral of e_n over the sliding window of the last W samples,
///   I_n(k) = dt Σ_{i=k−W+2}^{k} (e_n(i) + e_n(i−1)) / 2   (W samples, W − 1 intervals),
/// with e_n(i) = 0 for i < 0 (the window fills up over the first W ticks, and e(−1) = 0).
/// Optional symmetric output saturation |τ_n| ≤ limit_n.

#include <Eigen/Core>

#include <string>
#include <vector>

namespace mcnn::control {

/// Gains and settings; the defaults are those of the experiments (docs/model.md §4, W = 10, dt = 0.02 s) for 3 joints.
struct PidParameters {
  Eigen::VectorXd kp;     ///< proportional gains (one per joint)
  Eigen::VectorXd ki;     ///< integral gains
  Eigen::VectorXd kd;     ///< derivative gains
  int window = 10;        ///< W ≥ 2 samples in the integral window
  double dt = 0.02;       ///< control period [s]
  Eigen::VectorXd limit;  ///< output saturation per joint; empty = none

  /// docs/model.md §4: KP = [2.9, 2.3, 2.35], KI = [1.94, 1.9, 1.9], KD = [0.005, 0.0001, 0.0004], W = 10, dt = 0.02.
  static PidParameters thesis_wrist();
  /// Throws std::invalid_argument naming the member for size mismatches, window < 2, dt ≤ 0,
  /// negative or non-finite gains or limits.
  void validate() const;
  int joints() const { return static_cast<int>(kp.size()); }
};

/// A PID with its preallocated state (the error window and the previous error).
class Pid {
 public:
  explicit Pid(PidParameters params);
  /// One control step: τ from the error e (both `joints()` entries) with the configured period dt.
  /// Real-time safe.
  void step(const Eigen::Ref<const Eigen::VectorXd>& e, Eigen::Ref<Eigen::VectorXd> tau) noexcept;
  /// One control step of length `period` [s] (> 0): the integral's trapezoids and the derivative use
  /// it instead of dt. With period == dt it is `step(e, tau)`, bit for bit.
  void step(const Eigen::Ref<const Eigen::VectorXd>& e, double period, Eigen::Ref<Eigen::VectorXd> tau) noexcept;
  /// Forgets the history (window and previous error).
  void reset() noexcept;
  const PidParameters& parameters() const noexcept { return params_; }
  /// The history (window, previous error, integral) as bytes, and its inverse (std::runtime_error
  /// naming `where` for bytes of a PID of another size). Not real-time.
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& where);
  /// The current window integral I_n (after the last step).
  const Eigen::VectorXd& integral() const noexcept { return integral_; }

 private:
  PidParameters params_;
  Eigen::MatrixXd window_;  // joints × W ring buffer of the last W errors
  int head_ = 0;            // index of the newest sample
  int filled_ = 0;          // samples in the window
  Eigen::VectorXd previous_, integral_;
};

}  // namespace mcnn::control
