#pragma once
/// @file
/// The PID ring guard (docs/model.md §9.8): lowers the weak PID's gain on a joint whose command
/// alternates at the tick rate with a large amplitude. A velocity PID of gain K on a joint of inertia
/// I, sampled every h seconds, has the per-tick loop gain g ≈ K h / I; for g > 2 (light joints, a slow
/// control rate) or a smaller g behind a sensor delay, the loop is unstable and settles into a limit
/// cycle at the tick rate at the effort limit, which no additive correction removes. Per joint n, with
/// τ_n(k) the PID's command and W the window in ticks, the guard keeps the energies of the command's
/// tick-to-tick change and of its two-tick sum,
///
///     H_n ← H_n + ((τ_n(k) − τ_n(k−1))² − H_n) / W,   L_n ← L_n + ((τ_n(k) + τ_n(k−1))² − L_n) / W,
///
/// (a command alternating with amplitude A has H = 4A², L = 0; a slow one H ≈ 0), calls the joint
/// ringing when H_n > ρ L_n and H_n > (2 a T_n)² (the tick-rate band dominates and the alternation's
/// amplitude exceeds a T_n, T_n the joint's torque scale), and, while it adapts, scales the error the PID
/// sees by σ_n:
///
///     σ_n ← σ_n (1 − 1/W) while ringing,   σ_n ← σ_n + (1 − σ_n) / R otherwise,
///
/// R the recovery time in ticks. σ_n starts at 1 and stays in (0, 1]. Nothing is read from the
/// plant's model. Parameters are fixed at construction; the state (H, L, the last command, σ) is
/// preallocated, and observe() is real-time safe: O(1) per joint.

#include <Eigen/Core>

namespace mcnn::control {

class PidRingGuard {
 public:
  PidRingGuard() = default;
  /// `joints` ≥ 1; `amplitude` = a > 0; `band_ratio` = ρ > 0; `window_ticks` = W ≥ 2; `recovery_ticks`
  /// = R ≥ 1. std::invalid_argument naming the value otherwise.
  PidRingGuard(int joints, double amplitude, double band_ratio, double window_ticks, double recovery_ticks);
  /// Whether a guard was configured (false for the default-constructed one, whose scale is 1).
  bool active() const noexcept { return window_ > 0.0; }
  /// σ: the scale of each joint's PID error (N entries in (0, 1]; empty when inactive).
  const Eigen::VectorXd& scale() const noexcept { return scale_; }
  /// e ← σ ⊙ e (unchanged when inactive). `e` has N entries.
  void apply(Eigen::Ref<Eigen::VectorXd> e) const noexcept;
  /// One tick: `command` = the PID's command τ(k) [N·m], `torque_scale` = T (N entries > 0). Updates H
  /// and L; if `adapt`, then σ by the rule above.
  void observe(const Eigen::Ref<const Eigen::VectorXd>& command, const Eigen::Ref<const Eigen::VectorXd>& torque_scale,
               bool adapt) noexcept;
  /// Back to the state after construction.
  void reset();

  /// The state in the order a state file holds it (A: io::detail binary writer/reader).
  template <class A>
  void describe(A& a) {
    const auto N = static_cast<int>(scale_.size());
    a.vector("ring guard scale", scale_, N);
    a.vector("ring guard change energy", change_energy_, N);
    a.vector("ring guard sum energy", sum_energy_, N);
    a.vector("ring guard command", previous_command_, N);
  }
  /// Whether every σ is in (0, 1] and every energy ≥ 0 (what a state file read by describe() must satisfy).
  bool consistent() const noexcept;

 private:
  double amplitude_ = 0.0, band_ratio_ = 0.0, window_ = 0.0, recovery_ = 0.0;
  Eigen::VectorXd scale_;             // σ_n
  Eigen::VectorXd change_energy_;     // H_n
  Eigen::VectorXd sum_energy_;        // L_n
  Eigen::VectorXd previous_command_;  // τ_n(k − 1)
};

}  // namespace mcnn::control
