#pragma once
/// @file
/// The tuned position-PID baseline (docs/model.md §9.4): per joint
///   τ_fb,n = KP_n ε_n + KD_n e_fb,n + KI_n ∫ε_n dt,
/// with ε = q_r − q, e_fb = q̇_r − q̇ and a true (unwindowed) integral that stops while the command is
/// at the effort limit (conditional anti-windup). The gains come from one rule, independent-joint
/// pole placement: on the joint's own inertia J_n (the largest diagonal entry of the mass matrix
/// along the reference, inverse_model.hpp) the closed loop J s³ + KD s² + KP s + KI = J (s + ω)³, so
///   KP = 3 J ω²,  KI = J ω³,  KD = 3 J ω.
/// That loop crosses over at 3.06 ω with a 71° phase margin. Where the joint is lighter, by up to
/// r = J_max / J_min along the reference, the crossover rises to about 3.06 r ω (the loop stays
/// stable for any lighter inertia and for up to 9× heavier). The bandwidth spends `phase_budget` of
/// the margin on the loop's dead time τ_d = (d + 1) dt (d sensor ticks, one tick from measurement
/// to actuation) at that highest crossover:
///   ω_n = phase_budget / (3.06 r_n τ_d).

#include "mcnn/io/field_table.hpp"

#include <Eigen/Core>

#include <tuple>

namespace mcnn::control {

struct PositionPidParameters {
  double phase_budget = 0.5;  ///< [rad] phase lag the dead time may cost at crossover (0.5 rad: ≥ 40° margin left)
  /// What the rule is told (the experiment runner fills them in from the plant and the sensors).
  Eigen::VectorXd inertia;        ///< J_n = J_max [kg·m²] (N entries > 0)
  Eigen::VectorXd inertia_ratio;  ///< r_n = J_max / J_min ≥ 1 (N entries), or empty: 1
  int delay = 0;                  ///< d: sensor delay [ticks]
  Eigen::VectorXd effort_limit;   ///< |τ_n| limits for the anti-windup (N entries > 0), or empty: none

  static constexpr auto fields() {
    using P = PositionPidParameters;
    return std::make_tuple(io::field("phase_budget", &P::phase_budget,
                                     "phase lag the loop's dead time may cost at crossover", "rad",
                                     io::Bounds{0.0, 1.2, true}));
  }
  /// The inputs the runner derives (not read from a file; recorded with the configuration).
  static constexpr auto derived_fields() {
    using P = PositionPidParameters;
    using io::field;
    return std::make_tuple(field("inertia", &P::inertia, "J_max per joint along the reference", "kg m^2"),
                           field("inertia_ratio", &P::inertia_ratio, "J_max / J_min per joint along the reference"),
                           field("delay", &P::delay, "sensor delay", "ticks"),
                           field("effort_limit", &P::effort_limit, "anti-windup limit per joint", "N m"));
  }
};

/// The gains of the rule and the bandwidth they place.
struct PositionPidGains {
  Eigen::VectorXd kp, ki, kd;
  Eigen::VectorXd bandwidth;  ///< ω_n [rad/s]
};

/// The rule above for a control period dt. Throws std::invalid_argument naming the problem (no
/// inertia, an entry not finite and > 0, a ratio below 1 or of the wrong size, a negative delay, dt ≤ 0).
PositionPidGains tune_position_pid(const PositionPidParameters& p, double dt);

}  // namespace mcnn::control
