#pragma once
/// @file
/// The dead-time predictor (docs/model.md §9.5): a Smith predictor whose plant model, delay included,
/// is learned online, the forward model's answer to a sensor delay. A robot that reports its velocity
/// d ticks late, q̇_m(k) = q̇(k − d), shows each torque's effect d ticks late, so a velocity loop that
/// is stable without the delay can ring. Per joint n, in unit scales (x = τ / T_n, y = q̇ / v_n, the
/// automatic settings' torque and velocity scales), for every candidate delay j = 0..D (D the delay the
/// user declared, an upper bound) it fits the one-tick velocity change to the torque applied j + 1
/// ticks earlier,
///
///     y_m(k) − y_m(k − 1) = b_nj x(k − j − 1) + c_nj,
///
/// by recursive least squares with forgetting β (P₀ = 10³ I, trace P ≤ 2·10³ against wind-up without
/// excitation), tracks each fit's a-priori squared errors r_nj ← β_r r_nj + e² over ten times the
/// fits' memory (β_r = 1 − (1 − β) / 10: the delay is a constant of the robot), takes the joint's delay
/// d_n = argmin_j r_nj (ties to the larger j), and predicts what that delay still hides,
///
///     Δq̇_d,n(k) = −v_n Σ_{i=1..d_n} (max(b_nd, 0) x(k − i) + c_nd)   ≈ −(q̇(k) − q̇_m(k)),
///
/// so that e_fb + Δq̇_d = q̇_r − (q̇_m + predicted change) is the velocity error without the delay. x is
/// the torque the robot applied: the command of the last tick saturated at its effort limits.
/// Parameters (N, D, β) are fixed at construction; the state (fits, errors, the D + 1 last torques,
/// the last velocity) is preallocated, and step() is real-time safe: O(D) per joint, no allocation.

#include <Eigen/Core>

#include <cstdint>

namespace mcnn::control {

class DeadTimePredictor {
 public:
  DeadTimePredictor() = default;
  /// `joints` ≥ 1, `max_delay` = D ≥ 1 ticks, `forgetting` = β in (0, 1]; std::invalid_argument otherwise.
  DeadTimePredictor(int joints, int max_delay, double forgetting);
  /// Whether a predictor was configured (false for the default-constructed one, which predicts 0).
  bool active() const noexcept { return max_delay_ > 0; }
  /// D: the largest delay considered [ticks].
  int max_delay() const noexcept { return max_delay_; }
  /// d_n: the delay joint n's prediction uses now, in 0..D [ticks].
  int delay(int joint) const noexcept { return chosen_[joint]; }
  /// (b_nd, c_nd) of joint n's chosen delay (unit scales; zero before it has learned).
  Eigen::Vector2d model(int joint) const noexcept { return fit_.row(joint).segment<2>(2 * chosen_[joint]); }
  /// One tick k: `qdot` = q̇_m(k), `tau_applied` = the torque applied over the last tick, x(k − 1) in
  /// N·m, `torque_scale` = T and `velocity_scale` = v (N entries > 0). If `learn`, one RLS step per
  /// candidate delay (once D + 1 torques are known) and the choice of d_n; then `prediction` = Δq̇_d(k)
  /// [rad/s].
  void step(const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& tau_applied,
            const Eigen::Ref<const Eigen::VectorXd>& torque_scale,
            const Eigen::Ref<const Eigen::VectorXd>& velocity_scale, bool learn,
            Eigen::Ref<Eigen::VectorXd> prediction) noexcept;
  /// Back to the state after construction.
  void reset();
  /// Whether every chosen delay is in 0..D (what a state file read by describe() must satisfy).
  bool consistent() const noexcept { return (chosen_.array() >= 0).all() && (chosen_.array() <= max_delay_).all(); }

  /// The state in the order a state file holds it (A: io::detail binary writer/reader).
  template <class A>
  void describe(A& a) {
    const auto N = static_cast<int>(fit_.rows());
    const int H = max_delay_ > 0 ? max_delay_ + 1 : 0;
    a.scalar("predictor ticks", ticks_);
    a.matrix("predictor fits", fit_, N, 2 * H);
    a.matrix("predictor covariances", covariance_, N, 3 * H);
    a.matrix("predictor errors", error_, N, H);
    a.matrix("predictor torques", torques_, N, H);
    a.vector("predictor velocity", previous_velocity_, N);
    chosen_.resize(N);
    for (int n = 0; n < N; ++n) a.scalar("predictor delay", chosen_[n]);
  }

 private:
  int max_delay_ = 0;
  double forgetting_ = 1.0;            // β of the fits
  double evidence_forgetting_ = 1.0;   // β_r = 1 − (1 − β) / 10 of the errors that choose the delay
  std::int64_t ticks_ = 0;             // k: ticks stepped since the start
  Eigen::MatrixXd fit_;                // N × 2(D + 1): b_nj, c_nj for j = 0..D
  Eigen::MatrixXd covariance_;         // N × 3(D + 1): P00, P01, P11 of each fit (P symmetric)
  Eigen::MatrixXd error_;              // N × (D + 1): r_nj
  Eigen::MatrixXd torques_;            // N × (D + 1): x(i) in column i mod (D + 1)
  Eigen::VectorXd previous_velocity_;  // y_m(k − 1)
  Eigen::VectorXi chosen_;             // d_n
};

}  // namespace mcnn::control
