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
/// (a command alternating with amplitude A has H = 4A², L = 0; a slow one H ≈ 0; white noise H = L),
/// and, with a second lag m ≥ 2, the same pair H′_n, L′_n over τ_n(k) ∓ τ_n(k − m) (a cycle of period 2m,
/// such as the period-4 cycle behind a 1-tick sensor delay for m = 2, has H′ = 4A², L′ = 0, and H = L
/// like white noise). The second pair is for the PID's own cycle, so it acts on joint n only if it showed
/// one before the guard adapts: H′_n > ρ L′_n on more than half of the non-adapting ticks after the
/// first W (the PID-only phase). The guard calls the joint ringing when H_n > ρ L_n and H_n > (2 a T_n)²,
/// or (second pair on) H′_n > ρ L′_n and H′_n > (2 a T_n)² (the band dominates and the cycle's amplitude
/// exceeds a T_n, T_n the joint's torque scale), and, while it adapts, scales the error the PID sees by
/// σ_n:
///
///     σ_n ← σ_n (1 − 1/W) while ringing,   σ_n ← σ_n + (1 − σ_n) / R otherwise,
///
/// R the recovery time in ticks. σ_n starts at 1 and stays in (0, 1]. Nothing is read from the
/// plant's model. Parameters are fixed at construction; the state (the energies, the last m commands,
/// σ) is preallocated, and observe() is real-time safe: O(1) per joint.

#include <Eigen/Core>

#include <cstdint>

namespace mcnn::control {

class PidRingGuard {
 public:
  PidRingGuard() = default;
  /// `joints` ≥ 1; `amplitude` = a > 0; `band_ratio` = ρ > 0; `window_ticks` = W ≥ 2; `recovery_ticks`
  /// = R ≥ 1; `second_lag` = m, 0 (no second pair) or ≥ 2. std::invalid_argument naming the value otherwise.
  PidRingGuard(int joints, double amplitude, double band_ratio, double window_ticks, double recovery_ticks,
               int second_lag = 0);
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
    a.vector("ring guard lag change energy", lag_change_energy_, N);
    a.vector("ring guard lag sum energy", lag_sum_energy_, N);
    a.matrix("ring guard lag commands", lag_history_, N, static_cast<int>(lag_history_.cols()));
    a.scalar("ring guard lag slot", lag_slot_);
    a.vector("ring guard lag votes", lag_votes_, static_cast<int>(lag_votes_.size()));
    a.scalar("ring guard observed", observed_);
    a.scalar("ring guard voting ticks", voting_ticks_);
  }
  /// Whether joint n's second pair acts (a second lag, and the PID alone rang in its band; see above).
  bool second_pair_on(Eigen::Index n) const noexcept {
    return lag_history_.size() > 0 && voting_ticks_ > 0 && lag_votes_[n] > 0.5 * static_cast<double>(voting_ticks_);
  }
  /// Whether every σ is in (0, 1], every energy and count ≥ 0 and the lag slot in [0, m) (what a state file
  /// read by describe() must satisfy).
  bool consistent() const noexcept;

 private:
  double amplitude_ = 0.0, band_ratio_ = 0.0, window_ = 0.0, recovery_ = 0.0;
  Eigen::VectorXd scale_;              // σ_n
  Eigen::VectorXd change_energy_;      // H_n
  Eigen::VectorXd sum_energy_;         // L_n
  Eigen::VectorXd previous_command_;   // τ_n(k − 1)
  Eigen::VectorXd lag_change_energy_;  // H′_n (empty without a second lag)
  Eigen::VectorXd lag_sum_energy_;     // L′_n
  Eigen::MatrixXd lag_history_;        // N × m: τ_n(k − m) … τ_n(k − 1), column lag_slot_ the oldest
  int lag_slot_ = 0;
  Eigen::VectorXd lag_votes_;      // non-adapting ticks (after the first W) with H′_n > ρ L′_n
  std::int64_t observed_ = 0;      // ticks observed
  std::int64_t voting_ticks_ = 0;  // non-adapting ticks after the first W
};

}  // namespace mcnn::control
