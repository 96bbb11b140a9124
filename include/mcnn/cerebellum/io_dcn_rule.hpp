#pragma once
/// @file
/// Inferior-olive → deep-cerebellar-nuclei plasticity (docs/model.md §3.2 step 6; thesis II.2.9).

#include "mcnn/cerebellum/rule_power.hpp"
#include "mcnn/io/field_table.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <tuple>

namespace mcnn::cerebellum {

/// What the IO–DCN rule reads of earlier ticks (each 0 before its tick): io(k − L) for the
/// sign-agreement drive, io(k − 1) for the fast penalty, and the turnover ratio r(k) for the
/// oscillation penalty (IoDcnRule::turnover).
struct IoPast {
  double lagged = 0.0;    ///< io(k − L)
  double previous = 0.0;  ///< io(k − 1)
  double turnover = 0.0;  ///< r(k) ≥ 0 (0 without an oscillation penalty)
};

/// The running means of the oscillation penalty for one microcircuit (state): with Δ(k) = io(k) −
/// io(k−1), m(k) the mean of −Δ(k) Δ(k−2) and v(k) that of Δ(k)², each over T ticks.
struct IoTurnover {
  double product = 0.0;  ///< m(k)
  double power = 0.0;    ///< v(k)
};

/// Δw_iodcn = MTP · [(1 − a) |io(k)| + a · io(k) sgn io(k−L) − κ |Δ(k)| − κ_o r(k)] − MTD / (1 + |io(k)|)^α,
/// with Δ(k) = io(k) − io(k−1) and the turnover ratio r(k) = max(0, m(k) − c v(k)) / √v(k) (IoTurnover),
/// c = √(1 / (2T − 1)).
/// With a = 0 (the thesis) and MTP = 1e−4, MTD = 1e−5, α = 100 the change is positive for
/// |io| > ≈ 0.0176: any persistent error grows the error-driven DCN input, no error shrinks it — also
/// the oscillation a too-large weight causes, so under an error the loop cannot remove the weight
/// grows for ever (docs/model.md §9.3). With a = 1 (sign agreement, the default of automatic settings)
/// the climbing-fibre signal of this tick is signed by the one L ticks earlier: an error that keeps its
/// sign (more feedback would help) potentiates as in the thesis, by MTP |io|, an error that has turned
/// over within L ticks (the loop is past its stability margin) depresses by as much. L = 1 catches the
/// tick-rate oscillation of a loop without delay; a loop with a sensor delay of d ticks oscillates with
/// a period of about 4(d + ½) ticks, whose half is L = 2d + 1 (docs/model.md §9.3). κ ≥ 0 (an mcnn option, 0 as
/// in the thesis) depresses by the error's tick-to-tick change: a slow error barely changes in a tick, an
/// oscillation of any period under about 8 ticks changes by about |io| or more, so the gain stops growing
/// once the chatter it causes is as large as the error it removes. κ_o ≥ 0 (an mcnn option, 0 as in
/// the thesis) depresses by the change where it keeps turning over two ticks later: an oscillation of
/// period 3–7 ticks has Δ(k) and Δ(k−2) of opposite signs, so m > 0 and r is of the order of its |Δ|;
/// white sensor noise makes them independent, so m averages 0, and c v is one standard deviation of
/// its mean over T ticks, which r does not count (docs/model.md §9.3). (The thesis prints MTP and MTD
/// with a minus sign in one footnote; Table C.1 and the authors' code use positive values, as here.)
struct IoDcnRule {
  static constexpr std::string_view name = "io_dcn";     ///< key in files: plasticity.io_dcn
  static constexpr std::string_view weight = "w_iodcn";  ///< name of its weight in the state and in CSV columns
  double mtp = 1e-4;                                     ///< potentiation modulating term (Appendix B)
  double mtd = 1e-5;                                     ///< depression modulating term (Appendix B)
  double alpha = 100;                                    ///< (Appendix B)
  double agreement = 0.0;  ///< a ∈ [0, 1]: weight of the sign-agreement drive (0: the thesis)
  /// b ≥ 0: a sign change of io between ticks depresses 1 + b times as much as agreement potentiates
  /// (0: symmetric); an error that oscillates with a period under 2(2 + b) ticks turns the gain down
  /// (docs/model.md §9.3).
  double crossing_penalty = 0.0;
  int agreement_lag = 1;             ///< L ≥ 1 [ticks]: the drive signs io(k) by io(k − L)
  double fast_penalty = 0.0;         ///< κ ≥ 0: depression by |io(k) − io(k−1)| (0: none, the thesis)
  double oscillation_penalty = 0.0;  ///< κ_o ≥ 0: depression by the turnover ratio r(k) (0: none, the thesis)
  int oscillation_ticks = 50;        ///< T ≥ 1 [ticks]: the turnover ratio's averaging time

  /// Parameters, per joint and channel (docs/model.md §3).
  static constexpr auto fields() {
    using R = IoDcnRule;
    return std::make_tuple(
        io::field("mtp", &R::mtp, "potentiation modulating term", "", io::non_negative),
        io::field("mtd", &R::mtd, "depression modulating term", "", io::non_negative),
        io::field("alpha", &R::alpha, "decay exponent α of the depression", "", io::non_negative),
        io::field("agreement", &R::agreement,
                  "weight a of the sign-agreement drive io(k)·sgn io(k−1) against |io(k)| (0: the thesis)", "",
                  io::Bounds{0.0, 1.0}),
        io::field("crossing_penalty", &R::crossing_penalty,
                  "b: a sign change of io depresses 1 + b times as much as agreement potentiates (0: symmetric)", "",
                  io::non_negative),
        io::field("agreement_lag", &R::agreement_lag, "L: the agreement drive signs io(k) by io(k − L)", "ticks",
                  io::Bounds{1.0, 1000.0}),
        io::field("fast_penalty", &R::fast_penalty,
                  "κ: the error's tick-to-tick change |io(k) − io(k−1)| depresses by MTP·κ per unit (0: none)", "",
                  io::non_negative),
        io::field("oscillation_penalty", &R::oscillation_penalty,
                  "κ_o: the turnover ratio of Δ(k) = io(k) − io(k−1), (mean of −Δ(k)Δ(k−2) less its noise margin) "
                  "over RMS Δ(k), depresses by MTP·κ_o per unit (0: none)",
                  "", io::non_negative),
        io::field("oscillation_ticks", &R::oscillation_ticks, "T: the turnover ratio's averaging time", "ticks",
                  io::Bounds{1.0, 1e7}));
  }

  /// The change for this tick's io and the earlier ticks' `past`: MTP · [(1 − a) |io| + a · g
  /// − κ |io − io(k−1)| − κ_o r] − MTD / (1 + |io|)^α with g = io · sgn io(k−L), times 1 + b where it
  /// is negative.
  double delta(double io, const IoPast& past) const {
    const double a = std::abs(io);
    const double sign_previous = past.lagged > 0.0 ? 1.0 : past.lagged < 0.0 ? -1.0 : 0.0;
    double agree = io * sign_previous;
    if (agree < 0.0) agree *= 1.0 + crossing_penalty;
    double drive = (1.0 - agreement) * a + agreement * agree;
    if (fast_penalty > 0.0) drive -= fast_penalty * std::abs(io - past.previous);
    if (oscillation_penalty > 0.0) drive -= oscillation_penalty * past.turnover;
    return mtp * drive - mtd / rule_power(1.0 + a, alpha);
  }

  /// One tick of the turnover means with this tick's change Δ(k) and that of two ticks earlier
  /// Δ(k−2): m += (−Δ(k) Δ(k−2) − m) / T, v += (Δ(k)² − v) / T; returns r = max(0, m − c v) / √v
  /// (0 while v = 0), c = √(1 / (2T − 1)), the standard deviation of such a mean of independent
  /// products over their v. r falls to 0 when the error stops changing.
  double turnover(IoTurnover& t, double change, double earlier_change) const {
    const double rate = 1.0 / static_cast<double>(oscillation_ticks);
    t.product += rate * (-change * earlier_change - t.product);
    t.power += rate * (change * change - t.power);
    if (!(t.power > 0.0)) return 0.0;
    const double margin = std::sqrt(rate / (2.0 - rate)) * t.power;
    return std::max(0.0, t.product - margin) / std::sqrt(t.power);
  }
};

}  // namespace mcnn::cerebellum
