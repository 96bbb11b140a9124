// The circuit: agreement with an independent implementation of docs/model.md §3.2, behaviour, switches,
// rejection of bad input, presets, and exact save/restore.
#include "mcnn/cerebellum/circuit.hpp"
#include "../test_temp.hpp"
#include "mcnn/cerebellum/circuit_config_yaml.hpp"
#include "mcnn/cerebellum/network.hpp"
#include "mcnn/cerebellum/replay.hpp"
#include "mcnn/io/csv_table.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <filesystem>
#include <limits>

namespace mcnn::cerebellum {
namespace {

const std::string kData = MCNN_TEST_DATA_DIR "/cerebellum/";

std::string temp(const std::string& name) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_circuit_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

TEST(Circuit, EverySignalMatchesAnIndependentImplementationOfTheSpec) {
  // tests/data/cerebellum/reference_mcc.py implements docs/model.md §3.2 in plain Python (written from the
  // specification, not from this code) and produced stream_2x2.csv and expected_2x2.csv: 2 joints, 2 channels,
  // external granular signal, asymmetric ranges, 50 ticks.
  const CircuitParameters p = load_circuit_config(kData + "circuit_2x2_external.yaml");
  const std::string out = temp("replay_2x2.csv");
  EXPECT_EQ(replay_stream(p, kData + "stream_2x2.csv", out), 50);
  const io::CsvTable ours = io::read_csv_table(out), expected = io::read_csv_table(kData + "expected_2x2.csv");
  // The same columns (the order is ours: weights first, from PlasticityRules), every value to 1e-12.
  std::vector<std::string> a = ours.names, b = expected.names;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  ASSERT_EQ(a, b);
  ASSERT_EQ(ours.data.rows(), 50);
  for (std::size_t e = 0; e < expected.names.size(); ++e) {
    const int c = ours.column(expected.names[e]);
    for (Eigen::Index r = 0; r < 50; ++r) {
      ASSERT_NEAR(ours.data(r, c), expected.data(r, static_cast<Eigen::Index>(e)), 1e-12)
          << "tick " << r + 1 << ", " << expected.names[e];
    }
  }
}

CircuitParameters one_joint_external() {
  CircuitParameters p = CircuitParameters::make(1, 2, 1);
  p.granular = kExternalGranular;
  p.at(0, 0).range_io = {-0.4, 0.4};
  p.at(0, 1).range_io = {-0.4, 0.4};
  return p;
}

TEST(Circuit, ConstantPositiveErrorDrivesTheOutputUpWhileTheIoDcnWeightGrows) {
  Circuit c(one_joint_external());
  Eigen::VectorXd mf(1), teach(1), pf(1), y(1);
  mf << 0.0;
  teach << 0.0;
  pf << 0.0;
  Eigen::MatrixXd e(1, 2);
  e << 0.2, 0.0;  // constant position error, io = 0.5 > 0.0176: ΔIO–DCN = 1e−4·0.5 − 1e−5/1.5^100 > 0
  double previous_out = 0.0, previous_w = 0.0;
  for (int t = 0; t < 500; ++t) {
    ASSERT_EQ(c.tick(mf, teach, e, pf, y), CircuitStatus::ok);
    EXPECT_GT(y[0], previous_out) << t;
    EXPECT_GT(c.state().weight<IoDcnRule>()(0, 0), previous_w) << t;
    previous_out = y[0];
    previous_w = c.state().weight<IoDcnRule>()(0, 0);
  }
  EXPECT_NEAR(c.state().weight<IoDcnRule>()(0, 0), 500 * (1e-4 * 0.5 - 1e-5 / std::pow(1.5, 100)), 1e-15);
}

// The agreement drive's lag L (docs/model.md §9.3): a position error of ±0.2 that turns over every 3
// ticks (+ + + − − −, io = ±0.5) is what a loop with a sensor delay rings at. Signed by io(k − 3)
// every tick disagrees from tick 3 on, so w_iodcn falls by MTP · 0.5 a tick; signed by io(k − 1) it
// agrees on 4 ticks of 6 and grows. The io history is state: a circuit saved at tick 20 and reloaded
// continues bit for bit.
TEST(Circuit, TheAgreementLagSignsTheErrorByTheOneLTicksEarlier) {
  const auto circuit = [](int lag) {
    CircuitParameters p = one_joint_external();
    for (ChannelParameters& ch : p.channel) {
      ch.rule<IoDcnRule>().agreement = 1.0;
      ch.rule<IoDcnRule>().agreement_lag = lag;
    }
    return Circuit(p);
  };
  Eigen::VectorXd mf = Eigen::VectorXd::Zero(1), teach = Eigen::VectorXd::Zero(1), pf = Eigen::VectorXd::Zero(1), y(1);
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(1, 2);
  const auto run = [&](Circuit& c, int from, int to) {
    for (int k = from; k < to; ++k) {
      e(0, 0) = (k / 3) % 2 == 0 ? 0.2 : -0.2;
      ASSERT_EQ(c.tick(mf, teach, e, pf, y), CircuitStatus::ok);
    }
  };
  const double mtd = 1e-5 / std::pow(1.5, 100);  // the depression at |io| = 0.5 (negligible)
  Circuit lagged = circuit(3);
  EXPECT_EQ(lagged.state().io_history.cols(), 2 * 2) << "C · (L − 1) older ticks";
  run(lagged, 0, 60);
  EXPECT_NEAR(lagged.state().weight<IoDcnRule>()(0, 0), -57 * 1e-4 * 0.5 - 60 * mtd, 1e-15);
  Circuit last = circuit(1);
  EXPECT_EQ(last.state().io_history.cols(), 0);
  run(last, 0, 60);
  // Ticks 1 … 59: agreement except at the 19 turns (k = 3, 6, …, 57), tick 0 has no earlier io.
  EXPECT_NEAR(last.state().weight<IoDcnRule>()(0, 0), (40 - 19) * 1e-4 * 0.5 - 60 * mtd, 1e-15);

  Circuit whole = circuit(3), first = circuit(3), second = circuit(3);
  run(whole, 0, 40);
  run(first, 0, 20);
  second.load_state_bytes(first.state_bytes(), "memory");
  run(second, 20, 40);
  EXPECT_EQ(second.state().weight<IoDcnRule>(), whole.state().weight<IoDcnRule>());
  EXPECT_EQ(second.state().io_history, whole.state().io_history);
}

// The oscillation penalty (docs/model.md §9.3) in a circuit: a position error of ±0.2 that turns over
// every 2 ticks (+ + − −, io = ±0.5) changes by ±1 on every other tick, opposite to its change two
// ticks earlier. With κ_o = 1 the weight falls by MTP · r(k) a tick more than without, r(k) from the
// running means computed here by hand from the same io. The means are state: a circuit saved at tick 21 and reloaded
// continues bit for bit.
TEST(Circuit, TheOscillationPenaltyFollowsTheTurnoverOfTheErrorsChange) {
  const auto circuit = [](double penalty) {
    CircuitParameters p = one_joint_external();
    for (ChannelParameters& ch : p.channel) {
      ch.rule<IoDcnRule>().agreement = 1.0;
      ch.rule<IoDcnRule>().oscillation_penalty = penalty;
      ch.rule<IoDcnRule>().oscillation_ticks = 10;
    }
    return Circuit(p);
  };
  Eigen::VectorXd mf = Eigen::VectorXd::Zero(1), teach = Eigen::VectorXd::Zero(1), pf = Eigen::VectorXd::Zero(1), y(1);
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(1, 2);
  const auto io_at = [](int k) { return k < 0 ? 0.0 : (k / 2) % 2 == 0 ? 0.5 : -0.5; };
  const auto run = [&](Circuit& c, int from, int to) {
    for (int k = from; k < to; ++k) {
      e(0, 0) = io_at(k) * 0.4;  // range_io is [−0.4, 0.4]
      ASSERT_EQ(c.tick(mf, teach, e, pf, y), CircuitStatus::ok);
    }
  };
  Circuit plain = circuit(0.0), penalised = circuit(1.0);
  EXPECT_EQ(plain.state().io_turnover.cols(), 0);
  EXPECT_EQ(penalised.state().io_turnover.cols(), 2 * 2) << "m and s per channel";
  EXPECT_EQ(penalised.state().io_history.cols(), 2 * 2) << "io(k − 2) and io(k − 3) per channel";
  run(plain, 0, 60);
  run(penalised, 0, 60);
  double m = 0.0, v = 0.0, sum_ratio = 0.0;
  for (int k = 0; k < 60; ++k) {
    const double change = io_at(k) - io_at(k - 1), earlier = io_at(k - 2) - io_at(k - 3);
    m += (-change * earlier - m) / 10.0;
    v += (change * change - v) / 10.0;
    if (v > 0.0) sum_ratio += std::max(0.0, m - std::sqrt(1.0 / 19.0) * v) / std::sqrt(v);
  }
  EXPECT_GT(sum_ratio, 20.0);  // r → (1 − √(1/19)) / √2 ≈ 0.54 once the means have filled
  EXPECT_NEAR(penalised.state().weight<IoDcnRule>()(0, 0), plain.state().weight<IoDcnRule>()(0, 0) - 1e-4 * sum_ratio,
              1e-12);
  EXPECT_NEAR(penalised.state().io_turnover(0, 0), m, 1e-12);
  EXPECT_NEAR(penalised.state().io_turnover(0, 1), v, 1e-12);

  Circuit whole = circuit(1.0), first = circuit(1.0), second = circuit(1.0);
  run(whole, 0, 40);
  run(first, 0, 21);
  second.load_state_bytes(first.state_bytes(), "memory");
  run(second, 21, 40);
  EXPECT_EQ(second.state().weight<IoDcnRule>(), whole.state().weight<IoDcnRule>());
  EXPECT_EQ(second.state().io_turnover, whole.state().io_turnover);
}

TEST(Circuit, WithZeroErrorTheWeightsMoveAtTheRatesTheRulesPredict) {
  // io = 0, x_pf = 0 → x_pc = 0 → p = 0: ΔPF–PC = +LTP, ΔPC–DCN = −LTD, ΔMF–DCN = +LTP, ΔIO–DCN = −MTD.
  Circuit c(one_joint_external());
  Eigen::VectorXd mf = Eigen::VectorXd::Zero(1), teach = Eigen::VectorXd::Constant(1, 0.3),
                  pf = Eigen::VectorXd::Zero(1), y(1);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Zero(1, 2);
  for (int t = 0; t < 100; ++t) ASSERT_EQ(c.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  for (int ch = 0; ch < 2; ++ch) {
    EXPECT_NEAR(c.state().weight<PfPcRule>()(0, ch), 100 * 1e-3, 1e-15);
    EXPECT_NEAR(c.state().weight<PcDcnRule>()(0, ch), -100 * 1e-4, 1e-15);
    EXPECT_NEAR(c.state().weight<MfDcnRule>()(0, ch), 100 * 1e-4, 1e-15);
    EXPECT_NEAR(c.state().weight<IoDcnRule>()(0, ch), -100 * 1e-5, 1e-15);
  }
  // Only the MF path carries signal: x_dcn = k(k(Σ w_mfdcn · teach)).
  EXPECT_NEAR(c.state().x_dcn[0], std::tanh(std::tanh(2 * 100 * 1e-4 * 0.3)), 1e-15);
}

// The PC–DCN gate (docs/model.md §9.3): with pc_dcn_needs_pf, a tick whose x̂_pf is exactly 0 leaves
// PC–DCN where it is, while PF–PC (+LTP = 1e−3 at io = 0), MF–DCN (+LTP = 1e−4 at p = 0) and IO–DCN
// (−MTD = 1e−5) learn as before. 50 ticks at x̂_pf = 0, then 50 at x̂_pf = 1e−6: x_pc = w_pfpc · 1e−6 is
// at most 1e−7, so |p| ≤ 1e−7 and PC–DCN moves by −LTD (1 − |p|) per tick, −50e−4 to within 1e−8.
TEST(Circuit, ThePcDcnGateHoldsPcDcnWhileTheGranularLayerPredictsNothing) {
  CircuitParameters p = one_joint_external();
  p.joint[0].pc_dcn_needs_pf = true;
  Circuit c(p);
  Eigen::VectorXd mf = Eigen::VectorXd::Zero(1), teach = Eigen::VectorXd::Constant(1, 0.3),
                  pf = Eigen::VectorXd::Zero(1), y(1);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Zero(1, 2);
  for (int t = 0; t < 50; ++t) ASSERT_EQ(c.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  for (int ch = 0; ch < 2; ++ch) {
    EXPECT_EQ(c.state().weight<PcDcnRule>()(0, ch), 0.0);
    EXPECT_NEAR(c.state().weight<MfDcnRule>()(0, ch), 50 * 1e-4, 1e-15);
    EXPECT_NEAR(c.state().weight<PfPcRule>()(0, ch), 50 * 1e-3, 1e-15);
    EXPECT_NEAR(c.state().weight<IoDcnRule>()(0, ch), -50 * 1e-5, 1e-15);
  }
  pf[0] = 1e-6;
  for (int t = 0; t < 50; ++t) ASSERT_EQ(c.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  for (int ch = 0; ch < 2; ++ch) EXPECT_NEAR(c.state().weight<PcDcnRule>()(0, ch), -50 * 1e-4, 1e-8);
  // Off (the thesis's), the same 50 ticks at x̂_pf = 0 move it: the rate of the test above.
  p.joint[0].pc_dcn_needs_pf = false;
  Circuit ungated(p);
  pf[0] = 0.0;
  for (int t = 0; t < 50; ++t) ASSERT_EQ(ungated.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_NEAR(ungated.state().weight<PcDcnRule>()(0, 0), -50 * 1e-4, 1e-15);
}

// The homeostatic Purkinje range (docs/model.md §3.2): with io = 0 each channel's w_pfpc grows by
// LTP = 1e−3 per tick, so x_pc = 1e−3 · k · 400 = 0.4 k at tick k. With range_signal [−2, 2] (h = 2),
// γ = 3, λ_min = 0.25 and τ = 1 tick the running mean is the last tick's x_pc²:
// tick 1: m = 0, λ = 0.25, p = 0.4 / 0.5 = 0.8; tick 2: m = 0.16, λ = 3 · 0.4 / 2 = 0.6, p = 0.8 / 1.2;
// tick 3: m = 0.64, λ = min(1.2, 1) = 1, p = 1.2 / 2 = 0.6. With τ = 4: tick 2 has m = 0.04, λ = 0.3 and
// p = 0.8 / 0.6 saturated at 1; without learning m (and so λ) stays; with γ = 0, λ = 1.
TEST(Circuit, ThePurkinjeRangeFollowsTheRmsOfXpcBetweenItsFloorAndRangeSignal) {
  CircuitParameters p = one_joint_external();
  p.joint[0].range_signal = {-2.0, 2.0};
  p.joint[0].purkinje_range_gain = 3.0;
  p.joint[0].purkinje_range_floor = 0.25;
  p.joint[0].purkinje_range_ticks = 1.0;
  Eigen::VectorXd mf = Eigen::VectorXd::Zero(1), teach = Eigen::VectorXd::Zero(1),
                  pf = Eigen::VectorXd::Constant(1, 400), y(1);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Zero(1, 2);
  Circuit fast(p);
  const double expected_lambda[] = {0.25, 0.6, 1.0}, expected_p[] = {0.8, 0.8 / 1.2, 0.6};
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(fast.tick(mf, teach, e, pf, y), CircuitStatus::ok);
    EXPECT_NEAR(fast.state().p_scale[0], expected_lambda[k], 1e-12) << "tick " << k + 1;
    for (int c = 0; c < 2; ++c) EXPECT_NEAR(fast.state().p(0, c), expected_p[k], 1e-12) << "tick " << k + 1;
  }
  EXPECT_NEAR(fast.state().x_pc_power[0], 0.64, 1e-12);

  p.joint[0].purkinje_range_ticks = 4.0;
  Circuit slow(p);
  ASSERT_EQ(slow.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  ASSERT_EQ(slow.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_NEAR(slow.state().x_pc_power[0], 0.04, 1e-12);
  EXPECT_NEAR(slow.state().p_scale[0], 0.3, 1e-12);
  EXPECT_EQ(slow.state().p(0, 0), 1.0);
  slow.set_learning(false);
  ASSERT_EQ(slow.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_NEAR(slow.state().x_pc_power[0], 0.04, 1e-12) << "no learning: the running mean stays";
  EXPECT_NEAR(slow.state().p_scale[0], 0.3, 1e-12);

  p.joint[0].purkinje_range_gain = 0.0;
  Circuit fixed(p);
  ASSERT_EQ(fixed.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_EQ(fixed.state().p_scale[0], 1.0);
  EXPECT_NEAR(fixed.state().p(0, 0), 0.2, 1e-12);
  EXPECT_EQ(fixed.state().x_pc_power[0], 0.0);
}

// The nuclear-weight bounds (docs/model.md §9.3). With x̂_pf = 0, p = 0 and io = 0, each channel's
// MF–DCN weight grows by LTP = 0.1 per tick and its PC–DCN weight falls by LTD (1 − |p|) = 0.1:
// after tick 3 each would be ±0.3, |Σ_c w_mfdcn| = Σ_c |w_pcdcn| = 0.6 > 0.5, so both are scaled to
// ±0.25 per channel; tick 3's outputs used ±0.3 (the projection follows the joint's learning).
// IO–DCN with io = 0 falls by MTD = 1e−5 per tick, floored at 0 with io_dcn_nonnegative.
// Without bounds (0, false) the weights are ±0.1 k and −1e−5 k.
TEST(Circuit, TheNuclearWeightBoundsScaleTheMfDcnLoopGainAndThePcDcnWeightsBack) {
  CircuitParameters p = one_joint_external();
  for (int c = 0; c < 2; ++c) {
    p.at(0, c).rule<MfDcnRule>().ltp = 0.1;
    p.at(0, c).rule<PcDcnRule>().ltd = 0.1;
  }
  p.joint[0].mf_dcn_loop_gain_max = 0.5;
  p.joint[0].pc_dcn_gain_max = 0.5;
  p.joint[0].io_dcn_nonnegative = true;
  Eigen::VectorXd mf = Eigen::VectorXd::Zero(1), teach = Eigen::VectorXd::Constant(1, 2.0),
                  pf = Eigen::VectorXd::Zero(1), y(1);
  const Eigen::MatrixXd e = Eigen::MatrixXd::Zero(1, 2);
  Circuit bounded(p);
  for (int k = 1; k <= 3; ++k) ASSERT_EQ(bounded.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_NEAR(bounded.state().x_mfdcn(0, 0), 0.3 * 2.0, 1e-12) << "tick 3 used the weight before the bound";
  for (int c = 0; c < 2; ++c) {
    EXPECT_NEAR(bounded.state().weight<MfDcnRule>()(0, c), 0.25, 1e-12);
    EXPECT_NEAR(bounded.state().weight<PcDcnRule>()(0, c), -0.25, 1e-12);
    EXPECT_EQ(bounded.state().weight<IoDcnRule>()(0, c), 0.0);
  }
  ASSERT_EQ(bounded.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_NEAR(bounded.state().x_mfdcn(0, 1), 0.35 * 2.0, 1e-12);
  EXPECT_NEAR(bounded.state().weight<MfDcnRule>()(0, 1), 0.25, 1e-12) << "held at the bound";
  bounded.set_learning(false);
  ASSERT_EQ(bounded.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_NEAR(bounded.state().x_mfdcn(0, 1), 0.25 * 2.0, 1e-12);

  p.joint[0].mf_dcn_loop_gain_max = 0.0;
  p.joint[0].pc_dcn_gain_max = 0.0;
  p.joint[0].io_dcn_nonnegative = false;
  Circuit free(p);
  for (int k = 1; k <= 4; ++k) ASSERT_EQ(free.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_NEAR(free.state().weight<MfDcnRule>()(0, 0), 0.4, 1e-12);
  EXPECT_NEAR(free.state().weight<PcDcnRule>()(0, 1), -0.4, 1e-12);
  EXPECT_NEAR(free.state().weight<IoDcnRule>()(0, 0), -4e-5, 1e-15);
}

TEST(Circuit, SwitchesGainsAndPlainSumDcn) {
  CircuitParameters p = one_joint_external();
  p.pc_on = false;
  p.io_on = false;
  p.dcn = DcnKind::plain_sum;
  p.joint[0].output_gain = 4.0;
  Circuit c(p);
  Eigen::VectorXd mf = Eigen::VectorXd::Zero(1), teach = Eigen::VectorXd::Constant(1, 0.5),
                  pf = Eigen::VectorXd::Constant(1, 2.0), y(1);
  Eigen::MatrixXd e(1, 2);
  e << 0.1, -0.3;
  for (int t = 0; t < 20; ++t) ASSERT_EQ(c.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  const CircuitState& s = c.state();
  EXPECT_EQ(s.dcn_pc[0], 0.0);
  EXPECT_EQ(s.dcn_io[0], 0.0);
  EXPECT_DOUBLE_EQ(s.x_dcn[0], s.x_mfdcn(0, 0) + s.x_mfdcn(0, 1));
  EXPECT_DOUBLE_EQ(y[0], 4.0 * s.x_dcn[0]);
  EXPECT_NE(s.weight<IoDcnRule>()(0, 0), 0.0) << "switched-off paths still learn";

  p.learn_synapses = false;
  Circuit frozen(p);
  for (int t = 0; t < 5; ++t) ASSERT_EQ(frozen.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  EXPECT_EQ(frozen.state().weight<PfPcRule>().cwiseAbs().maxCoeff(), 0.0);

  p.learn_synapses = true;
  p.clip_weights = true;
  p.weight_min = -0.001;
  p.weight_max = 0.002;
  Circuit clipped(p);
  for (int t = 0; t < 50; ++t) ASSERT_EQ(clipped.tick(mf, teach, e, pf, y), CircuitStatus::ok);
  // Channel 1: io = 0.1/0.4 = 0.25 > 0.0226, PF–PC depresses by ≈ 2.5e−4 per tick → held at the lower bound.
  EXPECT_DOUBLE_EQ(clipped.state().weight<PfPcRule>()(0, 0), -0.001);
  // And every weight of every synapse stays inside the interval.
  for (const Eigen::MatrixXd* w : {&clipped.state().weight<PfPcRule>(), &clipped.state().weight<PcDcnRule>(),
                                   &clipped.state().weight<MfDcnRule>(), &clipped.state().weight<IoDcnRule>()}) {
    EXPECT_GE(w->minCoeff(), -0.001);
    EXPECT_LE(w->maxCoeff(), 0.002);
  }
}

TEST(Circuit, InvalidInputIsRejectedAndChangesNothing) {
  CircuitParameters p = CircuitParameters::make(2, 2, 3);
  Circuit c(p);
  Eigen::VectorXd mf = Eigen::VectorXd::Constant(3, 0.1), teach = Eigen::VectorXd::Constant(2, 0.2), y(2);
  Eigen::MatrixXd e = Eigen::MatrixXd::Constant(2, 2, 0.05);
  ASSERT_EQ(c.tick(mf, teach, e, y), CircuitStatus::ok);
  const CircuitState before = c.state();
  Eigen::VectorXd bad_mf = Eigen::VectorXd::Zero(2), y3(3);
  EXPECT_EQ(c.tick(bad_mf, teach, e, y), CircuitStatus::wrong_mossy_size);
  EXPECT_EQ(c.tick(mf, mf, e, y), CircuitStatus::wrong_teach_size);
  EXPECT_EQ(c.tick(mf, teach, Eigen::MatrixXd::Zero(2, 3), y), CircuitStatus::wrong_error_size);
  EXPECT_EQ(c.tick(mf, teach, e, y3), CircuitStatus::wrong_output_size);
  e(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.tick(mf, teach, e, y), CircuitStatus::non_finite_input);
  EXPECT_EQ(c.state().ticks, before.ticks);
  EXPECT_EQ(c.state().weight<IoDcnRule>(), before.weight<IoDcnRule>());
  EXPECT_EQ(c.state().x_dcn, before.x_dcn);
  CircuitParameters ext = CircuitParameters::make(2, 2, 3);
  ext.granular = kExternalGranular;
  Circuit needs_pf(ext);
  e(1, 1) = 0.0;
  EXPECT_EQ(needs_pf.tick(mf, teach, e, y), CircuitStatus::missing_granular_signal);
}

TEST(Circuit, TableC1PresetsCarryTheThesisValues) {
  CircuitParameters p = CircuitParameters::make(3, 2, 6);
  p.apply_preset(PlasticityPreset::table_c1_forward);
  EXPECT_EQ(p.at(0, 0).rule<PfPcRule>().alpha, 800.0);
  EXPECT_NEAR(p.at(0, 1).rule<PfPcRule>().ltp, std::pow(10.0, -3.3), 1e-18);
  EXPECT_EQ(p.at(2, 1).rule<PfPcRule>().ltd, 1e-1);
  EXPECT_EQ(p.at(1, 0).rule<IoDcnRule>().alpha, 600.0);
  EXPECT_EQ(p.at(2, 1).rule<IoDcnRule>().alpha, 1000.0);
  p.apply_preset(PlasticityPreset::table_c1_inverse);
  EXPECT_EQ(p.at(2, 0).rule<PfPcRule>().alpha, 500.0);
  EXPECT_EQ(p.at(1, 1).rule<IoDcnRule>().alpha, 200.0);
  EXPECT_EQ(p.at(0, 0).rule<MfDcnRule>().alpha, 2.0);
  CircuitParameters two = CircuitParameters::make(2, 2, 4);
  EXPECT_THROW(two.apply_preset(PlasticityPreset::table_c1_forward), std::invalid_argument);
}

/// 2000 ticks, save, reload into a fresh circuit, 2000 more: equal to 4000 uninterrupted ticks, bit for bit.
TEST(Circuit, SavedAndReloadedCircuitContinuesBitForBit) {
  CircuitParameters p = CircuitParameters::make(3, 2, 6);
  p.lwpr.set_init_D_spherical(5.0);
  for (auto& j : p.joint) j.range_signal = {-2.0, 2.0};
  p.joint[1].purkinje_range_gain = 2.0;  // its running mean is state the file must carry
  p.joint[1].purkinje_range_ticks = 50.0;
  const auto inputs = [](int t, Eigen::VectorXd& mf, Eigen::VectorXd& teach, Eigen::MatrixXd& e) {
    for (int i = 0; i < 6; ++i) mf[i] = std::sin(0.01 * t * (i + 1) + i);
    for (int n = 0; n < 3; ++n) teach[n] = std::cos(0.013 * t + n);
    for (int n = 0; n < 3; ++n) {
      e(n, 0) = 0.3 * std::sin(0.02 * t + n);
      e(n, 1) = 0.2 * std::cos(0.03 * t - n);
    }
  };
  Eigen::VectorXd mf(6), teach(3), y(3), y2(3);
  Eigen::MatrixXd e(3, 2);
  Circuit straight(p), first(p);
  for (int t = 0; t < 2000; ++t) {
    inputs(t, mf, teach, e);
    ASSERT_TRUE(succeeded(straight.tick(mf, teach, e, y)));
    ASSERT_TRUE(succeeded(first.tick(mf, teach, e, y)));
  }
  const std::string path = temp("circuit.state");
  first.save(path);
  Circuit second(p);
  second.load_state(path);
  EXPECT_EQ(second.state().ticks, 2000);
  for (int t = 2000; t < 4000; ++t) {
    inputs(t, mf, teach, e);
    ASSERT_TRUE(succeeded(straight.tick(mf, teach, e, y)));
    ASSERT_TRUE(succeeded(second.tick(mf, teach, e, y2)));
    ASSERT_EQ(y, y2) << "tick " << t;
  }
  EXPECT_EQ(straight.state().weight<PfPcRule>(), second.state().weight<PfPcRule>());
  EXPECT_GT(straight.state().units.minCoeff(), 1);
  EXPECT_EQ(straight.state().units, second.state().units);

  // A circuit of another configuration refuses the state and stays as it was.
  CircuitParameters other = p;
  other.joint[1].output_gain = 3.0;
  Circuit wrong(other);
  try {
    wrong.load_state(path);
    ADD_FAILURE();
  } catch (const std::runtime_error& ex) {
    EXPECT_NE(std::string(ex.what()).find("joint[1].output_gain: 1.0 vs 3.0"), std::string::npos) << ex.what();
  }
  EXPECT_EQ(wrong.state().ticks, 0);
}

TEST(Network, SavesAndRestoresAllItsCircuits) {
  CircuitParameters a = CircuitParameters::make(2, 2, 4), b = CircuitParameters::make(2, 2, 4);
  b.joint[0].output_gain = 2.0;
  Network net({a, b}), copy({a, b});
  Eigen::VectorXd mf = Eigen::VectorXd::Constant(4, 0.2), teach = Eigen::VectorXd::Constant(2, 0.1), y(2);
  Eigen::MatrixXd e = Eigen::MatrixXd::Constant(2, 2, 0.1);
  for (int t = 0; t < 30; ++t) {
    for (int m = 0; m < 2; ++m) ASSERT_TRUE(succeeded(net.circuit(m).tick(mf, teach, e, y)));
  }
  net.save(temp("net.state"));
  copy.load_state(temp("net.state"));
  EXPECT_EQ(copy.circuit(1).state().weight<IoDcnRule>(), net.circuit(1).state().weight<IoDcnRule>());
  Eigen::VectorXd y2(2);
  for (int t = 0; t < 200; ++t) {
    mf.setConstant(std::sin(0.05 * t));
    e.setConstant(0.2 * std::cos(0.03 * t));
    for (int m = 0; m < 2; ++m) {
      ASSERT_TRUE(succeeded(net.circuit(m).tick(mf, teach, e, y)));
      ASSERT_TRUE(succeeded(copy.circuit(m).tick(mf, teach, e, y2)));
      ASSERT_EQ(y, y2) << "tick " << t << ", circuit " << m;
    }
  }
  Network swapped({b, a});
  EXPECT_THROW(swapped.load_state(temp("net.state")), std::runtime_error);
}

}  // namespace
}  // namespace mcnn::cerebellum
