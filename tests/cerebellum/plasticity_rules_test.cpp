// The four plasticity rules, Nsym and k(·) against values computed by hand from their formulas.
#include "mcnn/cerebellum/io_dcn_rule.hpp"
#include "mcnn/cerebellum/microcircuit.hpp"
#include "mcnn/cerebellum/mf_dcn_rule.hpp"
#include "mcnn/cerebellum/pc_dcn_rule.hpp"
#include "mcnn/cerebellum/pf_pc_rule.hpp"
#include "mcnn/cerebellum/rule_power.hpp"
#include "mcnn/cerebellum/signal_range.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

namespace mcnn::cerebellum {
namespace {

/// The root of a decreasing-then-increasing (or reverse) scalar function between a and b, by bisection.
double root(const std::function<double(double)>& f, double a, double b) {
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    (f(a) > 0) == (f(m) > 0) ? a = m : b = m;
  }
  return 0.5 * (a + b);
}

// docs/model.md §9.3: with a leak λ the weight of a rule whose Δw is constant converges to Δw / λ
// (w ← w + Δw − λ w); without one it grows without bound. A constant error io = 0.5 makes the
// PF–PC and IO–DCN changes constant; an x_pf of 0 keeps p = 0, so PC–DCN and MF–DCN are constant too.
TEST(WeightLeak, AConstantErrorDrivesEveryWeightToItsChangeOverTheLeak) {
  ChannelParameters ch;
  ch.rule<PfPcRule>() = PfPcRule{1e-3, 1e-3, 170};
  ch.rule<PcDcnRule>() = PcDcnRule{1e-4, 1e-4, 2};
  ch.rule<MfDcnRule>() = MfDcnRule{1e-4, 1e-4, 2};
  ch.rule<IoDcnRule>() = IoDcnRule{1e-4, 1e-5, 100};
  const double io = 0.5;
  const double d_pfpc = 1e-3 / std::pow(1.5, 170) - 1e-3 * io;
  const double d_pcdcn = -1e-4;  // p = 0: LTP·0 − LTD·(1 − 0)
  const double d_mfdcn = 1e-4;   // p = 0: LTP / 1 − 0
  const double d_iodcn = 1e-4 * io - 1e-5 / std::pow(1.5, 100);
  for (const auto& [leak, lambda] : {std::pair{WeightLeak::sigma, 2e-3}, std::pair{WeightLeak::error, 4e-3 * io}}) {
    const WeightBounds bound{false, 0.0, 0.0, leak, leak == WeightLeak::sigma ? 2e-3 : 4e-3};
    MicrocircuitWeights w{};
    for (int k = 0; k < 40000; ++k)
      (void)microcircuit_step(ch, {-1.0, 1.0}, {-1.0, 1.0}, bound, true, io, 0.0, 1.0, 0.0, {io, io}, w);
    EXPECT_NEAR(w[0], d_pfpc / lambda, 1e-9);
    EXPECT_NEAR(w[1], d_pcdcn / lambda, 1e-9);
    EXPECT_NEAR(w[2], d_mfdcn / lambda, 1e-9);
    EXPECT_NEAR(w[3], d_iodcn / lambda, 1e-9);
  }
  MicrocircuitWeights w{};
  for (int k = 0; k < 40000; ++k)
    (void)microcircuit_step(ch, {-1.0, 1.0}, {-1.0, 1.0}, WeightBounds{}, true, io, 0.0, 1.0, 0.0, {io, io}, w);
  EXPECT_NEAR(w[3], 40000 * d_iodcn, 1e-9) << "no leak: the thesis's rule integrates the error without bound";
}

// Binary exponentiation is exact where every partial product is a double (powers of 2 and 1.5^2),
// gives 1 for α = 0 (0^0 = 1, as std::pow), stays within a relative α·ε of std::pow for the
// thesis's exponents on the rules' domain 1 + |x| ∈ [1, 2] (squaring doubles the relative error of
// its operand, so the k-th squaring's rounding reaches the result times 2^(bits left), < α/2 in
// all), and is std::pow itself for a fractional or huge α.
TEST(RulePower, WholeExponentsByRepeatedSquaringAgreeWithPow) {
  EXPECT_EQ(rule_power(2.0, 10.0), 1024.0);
  EXPECT_EQ(rule_power(2.0, 170.0), std::ldexp(1.0, 170));
  EXPECT_EQ(rule_power(1.5, 2.0), 2.25);
  EXPECT_EQ(rule_power(0.0, 0.0), 1.0);
  EXPECT_EQ(rule_power(0.7, 0.0), 1.0);
  EXPECT_EQ(rule_power(0.0, 2.0), 0.0);
  EXPECT_EQ(rule_power(0.3, 1.0), 0.3);
  for (const double alpha : {2.0, 3.0, 100.0, 170.0}) {
    for (int i = 0; i <= 1000; ++i) {
      const double x = 1.0 + i / 1000.0;
      const double reference = std::pow(x, alpha);
      EXPECT_NEAR(rule_power(x, alpha), reference, alpha * std::numeric_limits<double>::epsilon() * reference)
          << "x = " << x << ", alpha = " << alpha;
    }
  }
  EXPECT_EQ(rule_power(1.3, 2.5), std::pow(1.3, 2.5));
  EXPECT_EQ(rule_power(1.001, 2000.0), std::pow(1.001, 2000.0));
}

TEST(Nsym, SymmetricRangeIsAClampedRatio) {
  const SignalRange r{-0.4, 0.4};
  EXPECT_DOUBLE_EQ(nsym(0.1, r), 0.25);
  EXPECT_DOUBLE_EQ(nsym(-0.2, r), -0.5);
  EXPECT_DOUBLE_EQ(nsym(3.0, r), 1.0);
  EXPECT_DOUBLE_EQ(nsym(-3.0, r), -1.0);
  EXPECT_DOUBLE_EQ(nsym(0.0, r), 0.0);
}

TEST(Nsym, AsymmetricRangeMapsBothSidesOfItsMidpoint) {
  // [−1, 3]: z = 3 − (1 + 3)/2 = 1; [1, 3] → [0, 1] and [−1, 1] → [−1, 0].
  const SignalRange r{-1.0, 3.0};
  EXPECT_DOUBLE_EQ(nsym(1.0, r), 0.0);
  EXPECT_DOUBLE_EQ(nsym(2.0, r), 0.5);
  EXPECT_DOUBLE_EQ(nsym(3.0, r), 1.0);
  EXPECT_DOUBLE_EQ(nsym(0.0, r), -0.5);
  EXPECT_DOUBLE_EQ(nsym(-1.0, r), -1.0);
  EXPECT_DOUBLE_EQ(nsym(7.0, r), 1.0);
}

TEST(DcnActivation, IsTwoOverOnePlusExpMinusTwoZMinusOne) {
  for (double z : {-3.0, -0.5, 0.0, 0.2, 1.7})
    EXPECT_NEAR(dcn_activation(z), 2.0 / (1.0 + std::exp(-2.0 * z)) - 1.0, 1e-15);
}

TEST(PfPcRule, HandValuesAndZeroCrossing) {
  const PfPcRule r{1e-3, 1e-3, 170};
  EXPECT_DOUBLE_EQ(r.delta(0.0), 1e-3);                                   // LTP / 1 − 0
  EXPECT_NEAR(r.delta(0.5), 1e-3 / std::pow(1.5, 170) - 5e-4, 1e-18);     // ≈ −5e−4
  EXPECT_NEAR(r.delta(-0.01), 1e-3 / std::pow(1.01, 170) - 1e-5, 1e-18);  // |io|: sign of io irrelevant
  EXPECT_DOUBLE_EQ(r.delta(-0.01), r.delta(0.01));
  const double crossing = root([&](double a) { return r.delta(a); }, 0.0, 1.0);
  EXPECT_NEAR(crossing, 0.0226, 5e-5);
  EXPECT_GT(r.delta(0.02), 0.0);
  EXPECT_LT(r.delta(0.025), 0.0);
}

TEST(PcDcnRule, HandValues) {
  const PcDcnRule r{1e-4, 1e-4, 2};
  EXPECT_DOUBLE_EQ(r.delta(0.0, 0.7), -1e-4);                  // idle Purkinje cell: −LTD
  EXPECT_NEAR(r.delta(1.0, 1.0), 1e-4 * (1.0 - 0.25), 1e-20);  // |p|² (1 − 1/(1+|d|)²)
  EXPECT_NEAR(r.delta(0.5, 0.0), -5e-5, 1e-20);                // no DCN activity: no LTP
  EXPECT_NEAR(r.delta(-0.5, -1.0), 1e-4 * 0.25 * 0.75 - 1e-4 * 0.5, 1e-20);
}

TEST(MfDcnRule, HandValuesAndZeroCrossing) {
  const MfDcnRule r{1e-4, 1e-4, 2};
  EXPECT_DOUBLE_EQ(r.delta(0.0), 1e-4);
  EXPECT_NEAR(r.delta(1.0), 1e-4 / 4.0 - 1e-4, 1e-20);
  const double crossing = root([&](double a) { return r.delta(a); }, 0.0, 1.0);
  EXPECT_NEAR(crossing, 0.466, 5e-4);  // root of 1/(1+p)² = p: 0.46557…
  EXPECT_NEAR(crossing, 0.4655712319, 1e-9);
}

TEST(IoDcnRule, HandValuesAndZeroCrossing) {
  const IoDcnRule r{1e-4, 1e-5, 100};                 // a = 0: only |io(k)| drives it, the last tick is ignored
  EXPECT_DOUBLE_EQ(r.delta(0.0, {0.0, 0.0}), -1e-5);  // no error: −MTD
  EXPECT_NEAR(r.delta(1.0, {0.3, 0.3}), 1e-4 - 1e-5 / std::pow(2.0, 100), 1e-20);
  EXPECT_NEAR(r.delta(-0.3, {0.9, 0.9}), 3e-5 - 1e-5 / std::pow(1.3, 100), 1e-20);
  const double crossing = root([&](double a) { return r.delta(a, {-a, -a}); }, 0.0, 1.0);
  EXPECT_NEAR(crossing, 0.0176, 5e-5);
  EXPECT_LT(r.delta(0.015, {0.015, 0.015}), 0.0);
  EXPECT_GT(r.delta(0.02, {-0.02, -0.02}), 0.0);
}

TEST(IoDcnRule, SignAgreementPotentiatesAPersistentErrorAndDepressesAnAlternatingOne) {
  IoDcnRule r{1e-4, 1e-5, 100};
  r.agreement = 1.0;
  EXPECT_NEAR(r.delta(0.5, {0.4, 0.4}), 1e-4 * 0.5 - 1e-5 / std::pow(1.5, 100), 1e-20);     // same sign: +MTP |io|
  EXPECT_NEAR(r.delta(0.5, {-0.4, -0.4}), -1e-4 * 0.5 - 1e-5 / std::pow(1.5, 100), 1e-20);  // alternating: −MTP |io|
  EXPECT_NEAR(r.delta(-0.5, {-0.01, -0.01}), r.delta(0.5, {0.4, 0.4}), 1e-20)
      << "only the signs of the last tick count";
  EXPECT_NEAR(r.delta(0.5, {0.0, 0.0}), -1e-5 / std::pow(1.5, 100), 1e-20) << "no last error: no drive";
  r.agreement = 0.25;  // a blend: 0.75 |io| + 0.25 io sgn(io')
  EXPECT_NEAR(r.delta(0.5, {-0.4, -0.4}), 1e-4 * (0.75 * 0.5 - 0.25 * 0.5) - 1e-5 / std::pow(1.5, 100), 1e-20);
  // The crossing penalty b = 4: a sign change depresses 1 + b = 5 times as much; agreement is unchanged.
  r.crossing_penalty = 4.0;
  EXPECT_NEAR(r.delta(0.5, {-0.4, -0.4}), 1e-4 * (0.75 * 0.5 - 0.25 * 5 * 0.5) - 1e-5 / std::pow(1.5, 100), 1e-20);
  EXPECT_NEAR(r.delta(0.5, {0.4, 0.4}), 1e-4 * 0.5 - 1e-5 / std::pow(1.5, 100), 1e-20);
  r.agreement = 0.0;
  EXPECT_NEAR(r.delta(0.5, {-0.4, -0.4}), 1e-4 * 0.5 - 1e-5 / std::pow(1.5, 100), 1e-20) << "a = 0: the thesis's rule";
  r.agreement = 0.25;
  r.crossing_penalty = 0.0;
  // An error alternating at the tick rate, ±0.3, on a microcircuit: the weight falls every tick.
  ChannelParameters ch;
  ch.rule<IoDcnRule>() = r;
  ch.rule<IoDcnRule>().agreement = 1.0;
  MicrocircuitWeights w{};
  double io_previous = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double e = k % 2 == 0 ? 0.3 : -0.3;
    io_previous = microcircuit_step(ch, {-1.0, 1.0}, {-1.0, 1.0}, WeightBounds{}, true, e, 0.0, 0.0, 0.0,
                                    {io_previous, io_previous}, w)
                      .io;
  }
  EXPECT_NEAR(w[PlasticityRules::index<IoDcnRule>()], -1e-4 * (99 * 0.3) - 100 * 1e-5 / std::pow(1.3, 100), 1e-15);
}

TEST(IoDcnRule, TheFastPenaltyDepressesByTheErrorsTickToTickChange) {
  IoDcnRule r{1e-4, 1e-5, 100};
  r.agreement = 1.0;
  const double mtd = 1e-5 / std::pow(1.5, 100);
  // κ = 0 (the default): the last tick's io does not count.
  EXPECT_DOUBLE_EQ(r.delta(0.5, {0.4, -0.9}), r.delta(0.5, {0.4, 0.4}));
  r.fast_penalty = 2.0;
  EXPECT_NEAR(r.delta(0.5, {0.4, 0.5}), 1e-4 * 0.5 - mtd, 1e-20);                   // no change: no penalty
  EXPECT_NEAR(r.delta(0.5, {0.4, 0.3}), 1e-4 * (0.5 - 2.0 * 0.2) - mtd, 1e-20);     // |Δio| = 0.2
  EXPECT_NEAR(r.delta(0.5, {0.4, 0.9}), 1e-4 * (0.5 - 2.0 * 0.4) - mtd, 1e-20);     // either direction
  EXPECT_NEAR(r.delta(0.5, {-0.4, -0.4}), 1e-4 * (-0.5 - 2.0 * 0.9) - mtd, 1e-20);  // with the sign drive
  // A slow sinusoidal error (period 200 ticks) still potentiates; one of period 6 ticks depresses.
  const auto mean_drive = [&](double period) {
    double sum = 0.0;
    for (int k = 1000; k < 1600; ++k) {
      const double io = 0.3 * std::sin(2.0 * std::numbers::pi * k / period),
                   previous = 0.3 * std::sin(2.0 * std::numbers::pi * (k - 1) / period);
      sum += r.delta(io, {previous, previous});
    }
    return sum;
  };
  EXPECT_GT(mean_drive(200.0), 0.0);
  EXPECT_LT(mean_drive(6.0), 0.0);
}

TEST(IoDcnRule, TheOscillationPenaltyDepressesByTheTurnoverRatio) {
  IoDcnRule r{1e-4, 1e-5, 100};
  r.agreement = 1.0;
  const double mtd = 1e-5 / std::pow(1.5, 100);
  EXPECT_DOUBLE_EQ(r.delta(0.5, {0.4, 0.3, 0.7}), r.delta(0.5, {0.4, 0.3})) << "κ_o = 0: r does not count";
  r.oscillation_penalty = 2.0;
  EXPECT_NEAR(r.delta(0.5, {0.4, 0.3, 0.25}), 1e-4 * (0.5 - 2.0 * 0.25) - mtd, 1e-20);
  // The running means by hand, T = 4 (c = √(1/7)): m = (0 − 0.2·(−0.6)) / 4 = 0.03, v = 0.04 / 4 =
  // 0.01, r = (0.03 − 0.01 c) / 0.1; then a change of the same sign as two ticks earlier:
  // m = 0.03 + (−0.01 − 0.03)/4 = 0.02, v = 0.01 + (0.01 − 0.01)/4 = 0.01, r = (0.02 − 0.01 c) / 0.1.
  r.oscillation_ticks = 4;
  const double c = std::sqrt(1.0 / 7.0);
  IoTurnover t;
  EXPECT_NEAR(r.turnover(t, 0.2, -0.6), (0.03 - 0.01 * c) / 0.1, 1e-15);
  EXPECT_NEAR(r.turnover(t, 0.1, 0.1), (0.02 - 0.01 * c) / 0.1, 1e-15);
  EXPECT_NEAR(t.product, 0.02, 1e-15);
  EXPECT_NEAR(t.power, 0.01, 1e-15);
  EXPECT_EQ(r.turnover(t, 0.5, 0.5), 0.0) << "m < 0: none";
  IoTurnover fresh;
  EXPECT_EQ(r.turnover(fresh, 0.0, 0.3), 0.0) << "no change yet: v = 0, r = 0";
  // An error that stops changing: m and v decay, and r = m / √v with them.
  IoTurnover held{0.04, 0.04};
  double last = r.turnover(held, 0.0, 0.0);
  for (int k = 0; k < 40; ++k) last = r.turnover(held, 0.0, 0.0);
  EXPECT_LT(last, 1e-3);
}

TEST(IoDcnRule, TheTurnoverRatioSeesAnOscillationAndBarelySeesWhiteNoise) {
  IoDcnRule r{1e-4, 1e-5, 100};
  r.oscillation_ticks = 50;
  // The mean of r over 2 000 ticks after 1 000 of io = a sin(2πk/P) + U(±n).
  const auto mean_ratio = [&](double amplitude, double period, double noise) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-noise, noise);
    std::vector<double> io(3000);
    for (int k = 0; k < 3000; ++k) io[k] = amplitude * std::sin(2.0 * std::numbers::pi * k / period) + u(rng);
    IoTurnover t;
    double sum = 0.0;
    for (int k = 3; k < 3000; ++k) {
      const double ratio = r.turnover(t, io[k] - io[k - 1], io[k - 2] - io[k - 3]);
      if (k >= 1000) sum += ratio;
    }
    return sum / 2000;
  };
  // Sampled at the ticks, period 4 is a · (0, 1, 0, −1): Δ² = a² every tick and Δ(k−2) = −Δ(k), so
  // m = v = a² and r = a (1 − c). Period 6 is a · (0, h, h, 0, −h, −h), h = √3/2: Δ = a (h, h, 0, −h, −h,
  // 0), v = (2/3) h² a² = a²/2, and −Δ(k)Δ(k−2) is h² a² on 2 ticks of 6, m = a²/4: r = a (1/4 − c/2) / √(1/2).
  const double c = std::sqrt(1.0 / 99.0);  // T = 50
  EXPECT_NEAR(mean_ratio(0.1, 4.0, 0.0), 0.1 * (1.0 - c), 1e-9);
  EXPECT_NEAR(mean_ratio(0.1, 6.0, 0.0), 0.1 * (0.25 - 0.5 * c) / std::sqrt(0.5), 1e-5);  // the means ripple
  EXPECT_EQ(mean_ratio(0.1, 2.0, 0.0), 0.0) << "the tick-rate alternation has Δ(k) = Δ(k−2): m < 0";
  EXPECT_EQ(mean_ratio(0.1, 200.0, 0.0), 0.0) << "a slow error: Δ(k) and Δ(k−2) agree";
  // White noise U(±0.1): E|Δ| = 0.067, what the fast penalty depresses by; r is under a fiftieth of it.
  EXPECT_LT(mean_ratio(0.0, 200.0, 0.1), 0.067 / 50);
  // The oscillation under that noise: m = a² still, v = a² + 2 · 0.1²/3 (the noise's Δ adds its variance).
  const double v = 0.01 + 2.0 * 0.01 / 3.0;
  EXPECT_NEAR(mean_ratio(0.1, 4.0, 0.1), (0.01 - c * v) / std::sqrt(v), 0.005) << "still seen under the noise";
}

}  // namespace
}  // namespace mcnn::cerebellum

namespace mcnn::cerebellum {
namespace {

// d = Nsym(x_dcn(k−1); range_dcn) and p = Nsym(x_pc; range_signal): the nuclear activity has its own
// range (a joint's dcn_range_factor times range_signal), the Purkinje one keeps range_signal.
TEST(Microcircuit, TheNuclearActivityUsesItsOwnRange) {
  ChannelParameters ch;
  MicrocircuitWeights w{};
  w[PlasticityRules::index<PfPcRule>()] = 0.5;  // x_pc = 0.5 · x_pf
  const MicrocircuitSignals same =
      microcircuit_step(ch, {-1.0, 1.0}, {-1.0, 1.0}, WeightBounds{}, false, 0.0, 0.1, 0.0, 0.05, {}, w);
  EXPECT_DOUBLE_EQ(same.p, 0.05);
  EXPECT_DOUBLE_EQ(same.d, 0.05);
  const MicrocircuitSignals own =
      microcircuit_step(ch, {-1.0, 1.0}, {-0.1, 0.1}, WeightBounds{}, false, 0.0, 0.1, 0.0, 0.05, {}, w);
  EXPECT_DOUBLE_EQ(own.p, 0.05);
  EXPECT_DOUBLE_EQ(own.d, 0.5);
  const MicrocircuitSignals saturated =
      microcircuit_step(ch, {-1.0, 1.0}, {-0.1, 0.1}, WeightBounds{}, false, 0.0, 0.1, 0.0, -0.3, {}, w);
  EXPECT_DOUBLE_EQ(saturated.d, -1.0);
}

}  // namespace
}  // namespace mcnn::cerebellum
