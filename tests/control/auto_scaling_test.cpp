// Automatic settings (docs/model.md §9.2): the scales derived from a PID-only phase whose reference,
// errors and torques are known by hand, the controller that uses them, its checkpoints, and the
// errors for what cannot be derived.
#include "mcnn/control/auto_scaling.hpp"
#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/control/controller_config_yaml.hpp"
#include "mcnn/control/presets.hpp"
#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/plants/two_link_arm.hpp"
#include "control/suite_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>
#include <string_view>
#include <type_traits>

namespace mcnn::control {
namespace {

constexpr double kPi = std::numbers::pi;

/// 4 s of one joint at 50 Hz: q_r = 0.3 + 0.4 sin(π t / 2) (peaks at t = 1 s and 3 s are samples),
/// ε = 0.1, e_fb = −0.2, q̇ = 0.5 cos(π t / 2), τ_fb alternating ±2 N·m.
AutoScaling observed_sinusoid(const AutoScalingParameters& p) {
  AutoScaling a(1, p);
  Eigen::VectorXd q_r(1), qdot_r(1), eps(1), efb(1), qdot(1), tau(1);
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.02 * k;
    q_r << 0.3 + 0.4 * std::sin(kPi * t / 2);
    qdot_r << 0.4 * kPi / 2 * std::cos(kPi * t / 2);
    eps << 0.1;
    efb << -0.2;
    qdot << 0.5 * std::cos(kPi * t / 2);
    tau << (k % 2 == 0 ? 2.0 : -2.0);
    a.observe(q_r, qdot_r, eps, efb, qdot, tau);
  }
  return a;
}

TEST(AutoScaling, ScalesFollowTheReferenceAndTheEffortLimit) {
  AutoScalingParameters p;
  p.effort_limit = Eigen::VectorXd::Constant(1, 8.0);
  AutoScaling a = observed_sinusoid(p);
  EXPECT_EQ(a.observed(), 201);
  EXPECT_DOUBLE_EQ(a.scale(LoopSignal::epsilon)[0], 1.0) << "unit scales until the phase ends";
  a.finalise();
  const double V = 0.4 * kPi / 2;                                  // peak reference speed, at t = 0
  EXPECT_NEAR(a.scale(LoopSignal::epsilon)[0], 0.5 * 0.4, 1e-12);  // f · A
  EXPECT_NEAR(a.scale(LoopSignal::e_fb)[0], 0.5 * V, 1e-12);       // f · V
  EXPECT_NEAR(a.scale(LoopSignal::e_tot)[0], 0.5 * V, 1e-12);
  EXPECT_NEAR(a.scale(LoopSignal::qdot_r)[0], V, 1e-12);
  EXPECT_NEAR(a.scale(LoopSignal::qdot)[0], V, 1e-12);
  EXPECT_DOUBLE_EQ(a.scale(LoopSignal::tau_prev)[0], 8.0);
  EXPECT_DOUBLE_EQ(a.output_gain(LoopSignal::dtau_c)[0], 8.0);
  EXPECT_NEAR(a.output_gain(LoopSignal::dqdot_c)[0], 2.0 * V, 1e-12);  // k · V
  EXPECT_NE(a.report_json().find("\"torque_source\":\"effort limits\""), std::string::npos) << a.report_json();
  // The teaching signals: c·T and c·v (c = teach_factor = 1 by default).
  EXPECT_DOUBLE_EQ(a.teach_scale(LoopSignal::tau_prev)[0], 8.0);
  EXPECT_NEAR(a.teach_scale(LoopSignal::qdot)[0], V, 1e-12);
  p.teach_factor = 4.0;
  AutoScaling b = observed_sinusoid(p);
  b.finalise();
  EXPECT_DOUBLE_EQ(b.teach_scale(LoopSignal::tau_prev)[0], 32.0);
  EXPECT_NEAR(b.teach_scale(LoopSignal::qdot)[0], 4.0 * V, 1e-12);
  EXPECT_DOUBLE_EQ(b.scale(LoopSignal::tau_prev)[0], 8.0) << "the mossy fibres keep T";
}

TEST(AutoScaling, WithoutEffortLimitsTheTorqueScaleComesFromThePidOnlyTorques) {
  AutoScaling a = observed_sinusoid({});
  a.finalise();
  EXPECT_DOUBLE_EQ(a.scale(LoopSignal::tau_prev)[0], 3.0 * 2.0);  // g · max |τ_fb|
  EXPECT_NE(a.report_json().find("PID-only torques"), std::string::npos);
}

TEST(AutoScaling, AFlatReferenceFallsBackToTheMeasuredErrorsAndVelocities) {
  AutoScaling a(1, {});
  Eigen::VectorXd q_r = Eigen::VectorXd::Constant(1, 0.7), zero = Eigen::VectorXd::Zero(1), eps(1), efb(1), qdot(1);
  for (int k = 0; k < 4; ++k) {
    eps << (k % 2 == 0 ? 0.3 : -0.1);  // RMS √((0.09 + 0.01) / 2)
    efb << (k < 2 ? 0.4 : 0.0);        // RMS √(0.16 / 2)
    qdot << -0.25 * k;                 // max |q̇| = 0.75
    a.observe(q_r, zero, eps, efb, qdot, zero);
  }
  a.finalise();
  EXPECT_NEAR(a.scale(LoopSignal::epsilon)[0], std::sqrt(0.05), 1e-12);
  EXPECT_NEAR(a.scale(LoopSignal::e_fb)[0], std::sqrt(0.08), 1e-12);
  EXPECT_NEAR(a.scale(LoopSignal::qdot)[0], 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(a.scale(LoopSignal::tau_prev)[0], 1e-3) << "no torque seen: the floor, not zero";
}

ControllerParameters automatic_arm2(double learn_start) {
  ControllerParameters p = arm2_spec_setting(Architecture::tandem);
  p.inverse_circuit = p.forward_circuit = cerebellum::CircuitParameters::make(2, 2, 4);
  p.automatic = AutoScalingParameters{};
  p.automatic->effort_limit = Eigen::Vector2d(8.0, 3.0);
  p.learn_start = learn_start;
  p.correct_start = learn_start + 1.0;
  return p;
}

TEST(AutoScaling, TheControllerFixesItsScalesAtLearnStartAndItsCheckpointsAreExact) {
  plants::TwoLinkArm arm(arm2_spec_plant());
  CerebellarController c(automatic_arm2(2.0), arm2_spec_reference());
  Eigen::VectorXd tau(2);
  const auto tick = [&](CerebellarController& ctl, plants::TwoLinkArm& plant, int k) {
    EXPECT_TRUE(succeeded(ctl.update(0.02 * k, 0.02, plant.q(), plant.qdot(), tau)));
    plant.step(tau, 0.02);
    return tau;
  };
  for (int k = 0; k < 100; ++k) tick(c, arm, k);  // t < 2 s: PID only
  EXPECT_FALSE(c.auto_scaling().finalised());
  EXPECT_EQ(c.auto_scaling().observed(), 100);
  for (int k = 100; k < 250; ++k) tick(c, arm, k);
  ASSERT_TRUE(c.auto_scaling().finalised());
  // The reference of arm2_spec_reference is offset + [0.4, 0.5] sin(π t / 2): 2 s cover its rise
  // from t = 0 to the peak at t = 1 s, then back to the offset, so A = half the 0 → peak range.
  EXPECT_NEAR(c.auto_scaling().scale(LoopSignal::epsilon)[1], 0.5 * 0.5 * 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(c.auto_scaling().output_gain(LoopSignal::dtau_c)[0], 8.0);
  EXPECT_GT(c.signals().dtau_c.cwiseAbs().maxCoeff(), 0.0) << "the inverse circuit corrects";
  // A checkpoint continues bit for bit, scales included.
  const std::string saved = c.save_state();
  const std::string plant_saved = arm.save_state();
  CerebellarController d(automatic_arm2(2.0), arm2_spec_reference());
  d.restore_state(saved, "memory");
  plants::TwoLinkArm arm_copy(arm2_spec_plant());
  arm_copy.restore_state(plant_saved, "memory");
  for (int k = 250; k < 300; ++k) {
    const Eigen::VectorXd a = tick(c, arm, k);
    const Eigen::VectorXd b = tick(d, arm_copy, k);
    ASSERT_EQ(a, b) << "tick " << k;
  }
}

// docs/model.md §9.6: in automatic mode the inverse circuit's output o(k) (output_gain ⊙ x_dcn times the
// torque scale T) reaches the robot as Δτ_c(k) = (o(k) + … + o(k−M+1)) / M, the o of ticks before
// correct_start counted as 0; with M = 1 it is o(k) itself.
TEST(AutoScaling, TheTorqueCorrectionReachesTheRobotAsTheMeanOfTheCircuitsLastOutputs) {
  for (const int M : {1, 2, 3}) {
    ControllerParameters p = automatic_arm2(2.0);
    p.automatic->correction_average = M;
    plants::TwoLinkArm arm(arm2_spec_plant());
    CerebellarController c(p, arm2_spec_reference());
    Eigen::VectorXd tau(2);
    std::deque<Eigen::VectorXd> outputs;  // o of the correcting ticks, newest first
    double largest_step = 0.0;            // the largest |o(k) − o(k−1)|: the average had work to do
    for (int k = 0; k < 400; ++k) {
      ASSERT_TRUE(succeeded(c.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau)));
      arm.step(tau, 0.02);
      if (!c.signals().correcting) {
        ASSERT_EQ(c.signals().dtau_c, Eigen::VectorXd::Zero(2)) << "tick " << k;
        continue;
      }
      const Eigen::VectorXd output =
          c.inverse_circuit()->state().output.cwiseProduct(c.auto_scaling().output_gain(LoopSignal::dtau_c));
      if (!outputs.empty()) largest_step = std::max(largest_step, (output - outputs.front()).cwiseAbs().maxCoeff());
      outputs.push_front(output);
      if (static_cast<int>(outputs.size()) > M) outputs.pop_back();
      Eigen::VectorXd expected = Eigen::VectorXd::Zero(2);
      for (const Eigen::VectorXd& o : outputs) expected += o / M;
      ASSERT_LT((c.signals().dtau_c - expected).cwiseAbs().maxCoeff(), 1e-12) << "M " << M << ", tick " << k;
      if (M == 1) {
        ASSERT_EQ(c.signals().dtau_c, output) << "tick " << k;
      }
    }
    EXPECT_GT(largest_step, 5e-3) << "the average had work to do: the output moved by more than 5 mN·m in a tick";
  }
}

// What the average is for (docs/model.md §9.6): on the 2-link arm with the suite's controller section,
// after 600 s the correction applied as it is alternates from tick to tick; averaged over 2 ticks it
// changes far less per tick, and the arm tracks about as well. Mean over both joints of
// |Δτ_c(k) − Δτ_c(k − 1)| over the last 20 s (measured 0.75 → 0.18 N·m), and of |ε| over the last 8 s
// (0.029 → 0.033 rad).
TEST(AutoScaling, TheCorrectionAverageCalmsTheLateCorrectionWithoutLosingTheTracking) {
  const auto run = [](int M) {
    const ControllerParameters p = test_support::suite_controller("{correction_average: " + std::to_string(M) + "}", 2,
                                                                  0.02, Eigen::Vector2d(8, 3));
    CerebellarController c(p, arm2_spec_reference());
    plants::TwoLinkArm arm(arm2_spec_plant());
    Eigen::VectorXd tau(2), previous = Eigen::VectorXd::Zero(2);
    double change = 0.0, error = 0.0;
    for (int k = 0; k < 30000; ++k) {
      EXPECT_TRUE(succeeded(c.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau)));
      arm.step(tau.cwiseMax(-Eigen::Vector2d(8, 3)).cwiseMin(Eigen::Vector2d(8, 3)), 0.02);
      if (k >= 29000) change += (c.signals().dtau_c - previous).cwiseAbs().mean() / 1000.0;
      if (k >= 29600) error += c.signals().epsilon.cwiseAbs().mean() / 400.0;
      previous = c.signals().dtau_c;
    }
    return std::make_pair(change, error);
  };
  const auto [change_raw, error_raw] = run(1);
  const auto [change_averaged, error_averaged] = run(2);
  EXPECT_LT(change_averaged, 0.5 * change_raw) << change_averaged << " against " << change_raw << " N·m per tick";
  EXPECT_LT(error_averaged, 1.3 * error_raw) << error_averaged << " against " << error_raw << " rad";
}

TEST(AutoScaling, NoPidOnlyPhaseIsAnErrorNamingWhatIsMissing) {
  ControllerParameters p = automatic_arm2(0.0);
  p.automatic->effort_limit.resize(0);
  try {
    p.validate();
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("learn_start must be > 0 (got 0)"), std::string::npos) << m;
    EXPECT_NE(m.find("reports no effort limits"), std::string::npos) << m;
  }
  p = automatic_arm2(1.0);
  p.automatic->effort_limit = Eigen::Vector3d(1, 2, 3);
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

std::string config_error(const std::string& yaml, const Eigen::VectorXd& limits = {}) {
  try {
    (void)controller_parameters_from_yaml(io::YamlReader("c.yaml"), YAML::Load(yaml), 2, 0.02, limits);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// The agreement drive's lag in automatic mode is L = 2d + 1 for a sensor delay of d ticks (docs/model.md
// §9.3): the experiment's sensors.delay, unless controller.auto.sensor_delay is given; a file that sets
// plasticity.io_dcn.agreement_lag keeps its own; the thesis's mode keeps L = 1.
TEST(AutoScaling, TheAgreementLagFollowsTheSensorDelay) {
  const std::string base = "{architecture: IV, pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 20, correct_start: 28";
  const auto lags = [&](const std::string& rest, int sensors_delay) {
    const ControllerParameters c = controller_parameters_from_yaml(io::YamlReader("c.yaml"), YAML::Load(base + rest), 2,
                                                                   0.02, Eigen::Vector2d(8, 3), sensors_delay);
    std::vector<int> out;
    for (const cerebellum::CircuitParameters* circuit : {&c.inverse_circuit, &c.forward_circuit})
      for (const cerebellum::ChannelParameters& ch : circuit->channel)
        out.push_back(ch.rule<cerebellum::IoDcnRule>().agreement_lag);
    return out;
  };
  EXPECT_EQ(lags("}", 0), std::vector<int>(8, 1));
  EXPECT_EQ(lags("}", 3), std::vector<int>(8, 7));
  EXPECT_EQ(lags(", auto: {sensor_delay: 1}}", 3), std::vector<int>(8, 3)) << "the file's own delay wins";
  EXPECT_EQ(lags(", mode: auto, inverse: {plasticity: {io_dcn: {agreement: 1, agreement_lag: 2}}}}", 3),
            (std::vector<int>{2, 2, 2, 2, 7, 7, 7, 7}));
  EXPECT_EQ(lags(", inverse: {output_gain: 5}, forward: {output_gain: 1}}", 3), std::vector<int>(8, 1))
      << "the thesis's mode";
  EXPECT_NE(config_error(base + ", auto: {sensor_delay: -1}}").find("sensor_delay"), std::string::npos);
  EXPECT_NE(config_error(base + ", inverse: {plasticity: {io_dcn: {agreement_lag: 0}}}}").find("agreement_lag"),
            std::string::npos);
}

// controller.auto.io_fast_penalty reaches the IO–DCN rule of every channel (0 by default); a circuit whose
// file sets plasticity.io_dcn.fast_penalty keeps its own; a negative κ is refused, naming the key.
TEST(AutoScaling, TheFastPenaltyReachesEveryChannel) {
  const std::string base = "{architecture: IV, pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 20, correct_start: 28";
  const auto penalties = [&](const std::string& rest) {
    const ControllerParameters c = controller_parameters_from_yaml(io::YamlReader("c.yaml"), YAML::Load(base + rest), 2,
                                                                   0.02, Eigen::Vector2d(8, 3), 0);
    std::vector<double> out;
    for (const cerebellum::CircuitParameters* circuit : {&c.inverse_circuit, &c.forward_circuit})
      for (const cerebellum::ChannelParameters& ch : circuit->channel)
        out.push_back(ch.rule<cerebellum::IoDcnRule>().fast_penalty);
    return out;
  };
  EXPECT_EQ(penalties("}"), std::vector<double>(8, 0.0));
  EXPECT_EQ(penalties(", auto: {io_fast_penalty: 1.5}}"), std::vector<double>(8, 1.5));
  EXPECT_EQ(
      penalties(", mode: auto, auto: {io_fast_penalty: 1.5}, forward: {plasticity: {io_dcn: {fast_penalty: 0.25}}}}"),
      (std::vector<double>{1.5, 1.5, 1.5, 1.5, 0.25, 0.25, 0.25, 0.25}));
  EXPECT_NE(config_error(base + ", auto: {io_fast_penalty: -1}}").find("io_fast_penalty"), std::string::npos);
}

// The oscillation penalty (docs/model.md §9.3) is on in automatic mode, κ_o = 2 over T = 1 s / dt =
// 50 ticks, on every channel of both circuits; a file's own key wins for its circuit, and the
// thesis's mode keeps the thesis's rule (none).
TEST(AutoScaling, TheOscillationPenaltyIsOnInAutomaticModeOnEveryChannel) {
  const std::string base = "{architecture: IV, pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 20, correct_start: 28";
  const auto settings = [&](const std::string& rest) {
    const ControllerParameters c = controller_parameters_from_yaml(io::YamlReader("c.yaml"), YAML::Load(base + rest), 2,
                                                                   0.02, Eigen::Vector2d(8, 3), 0);
    std::vector<std::pair<double, int>> out;
    for (const cerebellum::CircuitParameters* circuit : {&c.inverse_circuit, &c.forward_circuit})
      for (const cerebellum::ChannelParameters& ch : circuit->channel)
        out.emplace_back(ch.rule<cerebellum::IoDcnRule>().oscillation_penalty,
                         ch.rule<cerebellum::IoDcnRule>().oscillation_ticks);
    return out;
  };
  using P = std::vector<std::pair<double, int>>;
  EXPECT_EQ(settings("}"), P(8, {2.0, 50}));
  EXPECT_EQ(settings(", auto: {io_oscillation_penalty: 0, io_oscillation_time: 0.2}}"), P(8, {0.0, 10}));
  P mixed(4, {2.0, 50});
  mixed.insert(mixed.end(), 4, {1.0, 50});
  EXPECT_EQ(settings(", mode: auto, forward: {plasticity: {io_dcn: {oscillation_penalty: 1}}}}"), mixed);
  P ticks(4, {0.0, 7});  // a file's own averaging time counts as its own IO–DCN rule, with no penalty
  ticks.insert(ticks.begin(), 4, {2.0, 50});
  EXPECT_EQ(settings(", mode: auto, forward: {plasticity: {io_dcn: {oscillation_ticks: 7}}}}"), ticks);
  EXPECT_EQ(settings(", inverse: {output_gain: 5}, forward: {output_gain: 5}}"), P(8, {0.0, 50}));
  EXPECT_NE(config_error(base + ", auto: {io_oscillation_penalty: -1}}").find("io_oscillation_penalty"),
            std::string::npos);
  EXPECT_NE(config_error(base + ", auto: {io_oscillation_time: 0}}").find("io_oscillation_time"), std::string::npos);
}

TEST(AutoScaling, FilesWithoutCircuitKeysAreAutomaticAndDerivedKeysAreRefused) {
  const std::string base = "{architecture: IV, pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 20, correct_start: 28";
  const ControllerParameters a =
      controller_parameters_from_yaml(io::YamlReader("c.yaml"), YAML::Load(base + "}"), 2, 0.02, Eigen::Vector2d(8, 3));
  ASSERT_TRUE(a.automatic.has_value());
  EXPECT_EQ(a.automatic->effort_limit, Eigen::Vector2d(8, 3));
  const ControllerParameters t = controller_parameters_from_yaml(
      io::YamlReader("c.yaml"), YAML::Load(base + ", inverse: {output_gain: 5}}"), 2, 0.02);
  EXPECT_FALSE(t.automatic.has_value()) << "circuit keys: the thesis's hand-set mode";
  const ControllerParameters m = controller_parameters_from_yaml(
      io::YamlReader("c.yaml"),
      YAML::Load(base + ", mode: auto, auto: {error_fraction: 0.3}, inverse: {preset: appendix_b}}"), 2, 0.02);
  ASSERT_TRUE(m.automatic.has_value());
  EXPECT_DOUBLE_EQ(m.automatic->error_fraction, 0.3);
  // Automatic settings use the sign-agreement IO–DCN drive (docs/model.md §9.3) on every microcircuit
  // of both circuits, unless the file sets it; the thesis's mode keeps the thesis's rule.
  for (const ControllerParameters* p : {&a, &m}) {
    for (const cerebellum::CircuitParameters* circuit : {&p->inverse_circuit, &p->forward_circuit}) {
      // The crossing penalty on the position-error channel (b = 1) only; the velocity-error channel
      // keeps b_v = 0 (docs/model.md §9.3).
      for (int n = 0; n < circuit->joints; ++n) {
        for (int c = 0; c < circuit->channels; ++c) {
          EXPECT_EQ(circuit->at(n, c).rule<cerebellum::IoDcnRule>().agreement, 1.0);
          EXPECT_EQ(circuit->at(n, c).rule<cerebellum::IoDcnRule>().crossing_penalty, c == 0 ? 1.0 : 0.0)
              << "joint " << n << ", channel " << c;
        }
      }
      // The nuclear-weight bounds of §9.3 on every joint.
      for (const cerebellum::JointParameters& j : circuit->joint) {
        EXPECT_EQ(j.mf_dcn_loop_gain_max, 0.5);
        EXPECT_EQ(j.pc_dcn_gain_max, 0.5);
        EXPECT_TRUE(j.io_dcn_nonnegative);
        EXPECT_TRUE(j.pc_dcn_needs_pf) << "the PC–DCN gate of §9.3";
      }
    }
  }
  for (const cerebellum::ChannelParameters& ch : t.inverse_circuit.channel) {
    EXPECT_EQ(ch.rule<cerebellum::IoDcnRule>().agreement, 0.0);
    EXPECT_EQ(ch.rule<cerebellum::IoDcnRule>().crossing_penalty, 0.0);
  }
  for (const cerebellum::JointParameters& j : t.inverse_circuit.joint) {
    EXPECT_EQ(j.mf_dcn_loop_gain_max, 0.0) << "the thesis's mode: no bounds";
    EXPECT_EQ(j.pc_dcn_gain_max, 0.0);
    EXPECT_FALSE(j.io_dcn_nonnegative);
    EXPECT_FALSE(j.pc_dcn_needs_pf);
  }
  const ControllerParameters b = controller_parameters_from_yaml(
      io::YamlReader("c.yaml"),
      YAML::Load(base + ", auto: {io_crossing_penalty: 2, io_crossing_penalty_velocity: 0.5, mf_dcn_loop_gain: 0.9, "
                        "pc_dcn_gain: 0, io_dcn_nonnegative: false, pc_dcn_gate: false}}"),
      2, 0.02);
  EXPECT_FALSE(b.inverse_circuit.joint[0].io_dcn_nonnegative);
  for (const cerebellum::CircuitParameters* c : {&b.inverse_circuit, &b.forward_circuit}) {
    for (const cerebellum::JointParameters& j : c->joint) EXPECT_FALSE(j.pc_dcn_needs_pf);
  }
  EXPECT_EQ(b.inverse_circuit.at(1, 0).rule<cerebellum::IoDcnRule>().crossing_penalty, 2.0);
  EXPECT_EQ(b.inverse_circuit.at(1, 1).rule<cerebellum::IoDcnRule>().crossing_penalty, 0.5);
  EXPECT_EQ(b.forward_circuit.at(0, 1).rule<cerebellum::IoDcnRule>().crossing_penalty, 0.5);
  EXPECT_NE(config_error(base + ", auto: {io_crossing_penalty_velocity: -1}}")
                .find("controller.auto.io_crossing_penalty_velocity"),
            std::string::npos);
  EXPECT_EQ(b.forward_circuit.joint[1].mf_dcn_loop_gain_max, 0.9);
  EXPECT_EQ(b.forward_circuit.joint[1].pc_dcn_gain_max, 0.0) << "0: no bound";
  EXPECT_NE(config_error(base + ", auto: {mf_dcn_loop_gain: 1}}").find("controller.auto.mf_dcn_loop_gain"),
            std::string::npos)
      << "a loop gain of 1 is no contraction";
  // The activities' ranges: p's [−1, 1] and d's [−0.1, 0.1] by default, the file's
  // auto.purkinje_range / nuclear_range otherwise; unit error ranges and gains (the controller's
  // scales hold the units).
  const ControllerParameters r = controller_parameters_from_yaml(
      io::YamlReader("c.yaml"), YAML::Load(base + ", auto: {purkinje_range: 0.5, nuclear_range: 0.2}}"), 2, 0.02,
      Eigen::Vector2d(8, 3));
  for (const auto& [p, rho_p, kappa] : {std::tuple{&a, 1.0, 0.1}, std::tuple{&m, 1.0, 0.1}, std::tuple{&r, 0.5, 0.4}}) {
    for (const cerebellum::CircuitParameters* circuit : {&p->inverse_circuit, &p->forward_circuit}) {
      for (const cerebellum::JointParameters& j : circuit->joint) {
        EXPECT_EQ(j.range_signal.lo, -rho_p);
        EXPECT_EQ(j.range_signal.hi, rho_p);
        EXPECT_DOUBLE_EQ(j.dcn_range_factor, kappa);
        EXPECT_EQ(j.output_gain, 1.0);
        // The homeostatic Purkinje range: γ = 3, floor ρ_p,min / ρ_p = 0.1 / ρ_p, τ_h / dt = 200 / 0.02.
        EXPECT_EQ(j.purkinje_range_gain, 3.0);
        EXPECT_DOUBLE_EQ(j.purkinje_range_floor, 0.1 / rho_p);
        EXPECT_DOUBLE_EQ(j.purkinje_range_ticks, 10000.0);
      }
      for (const cerebellum::ChannelParameters& ch : circuit->channel) EXPECT_EQ(ch.range_io.hi, 1.0);
    }
  }
  EXPECT_NE(config_error(base + ", auto: {nuclear_range: 0}}").find("controller.auto.nuclear_range"),
            std::string::npos);
  std::string too_small = config_error(base + ", auto: {purkinje_range: 0.05}}");
  EXPECT_NE(too_small.find("key 'controller.auto.purkinje_range_min': must be at most purkinje_range = 0.05 (got 0.1)"),
            std::string::npos)
      << too_small;
  const std::string lag_one = config_error(base + ", auto: {ring_second_lag: 1}}");
  EXPECT_NE(lag_one.find("key 'controller.auto.ring_second_lag': must be 0 (no second pair) or at least 2"),
            std::string::npos)
      << lag_one;
  // The C++ API refuses it with the same words.
  AutoScalingParameters lag_one_params;
  lag_one_params.ring_second_lag = 1;
  try {
    lag_one_params.validate(2);
    ADD_FAILURE() << "ring_second_lag = 1 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "controller.auto.ring_second_lag: must be 0 (no second pair) or at least 2 ticks "
              "(got 1: the first pair's lag)");
  }
  too_small = config_error(base + ", mode: auto, inverse: {purkinje_range_gain: 1}}");
  EXPECT_NE(too_small.find("key 'controller.inverse.purkinje_range_gain': is derived in automatic mode"),
            std::string::npos)
      << too_small;
  const ControllerParameters own = controller_parameters_from_yaml(
      io::YamlReader("c.yaml"), YAML::Load(base + ", mode: auto, inverse: {plasticity: {io_dcn: {agreement: 0}}}}"), 2,
      0.02);
  EXPECT_EQ(own.inverse_circuit.at(1, 1).rule<cerebellum::IoDcnRule>().agreement, 0.0) << "the file's own value";
  EXPECT_EQ(own.forward_circuit.at(1, 1).rule<cerebellum::IoDcnRule>().agreement, 1.0);
  const ControllerParameters own_b = controller_parameters_from_yaml(
      io::YamlReader("c.yaml"),
      YAML::Load(base + ", mode: auto, inverse: {plasticity: {io_dcn: {crossing_penalty: 1}}}}"), 2, 0.02);
  EXPECT_EQ(own_b.inverse_circuit.at(0, 1).rule<cerebellum::IoDcnRule>().crossing_penalty, 1.0);
  EXPECT_EQ(own_b.inverse_circuit.at(0, 1).rule<cerebellum::IoDcnRule>().agreement, 0.0)
      << "a file that sets the IO-DCN drive's penalty keeps its own agreement too";
  too_small = config_error(base + ", mode: auto, forward: {pc_dcn_gain_max: 1}}");
  EXPECT_NE(too_small.find("key 'controller.forward.pc_dcn_gain_max': is derived in automatic mode"), std::string::npos)
      << too_small;
  std::string e = config_error(base + ", mode: auto, forward: {range_io: [-1, 1]}}");
  EXPECT_NE(e.find("key 'controller.forward.range_io': is derived in automatic mode"), std::string::npos) << e;
  e = config_error(base + ", mode: thesis, auto: {error_fraction: 0.3}}");
  EXPECT_NE(e.find("key 'controller.auto': applies to mode: auto only"), std::string::npos) << e;
  e = config_error(base + ", mode: automatic}");
  EXPECT_NE(e.find("expected thesis or auto"), std::string::npos) << e;
  e = config_error("{architecture: IV, pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 0}");
  EXPECT_NE(e.find("learn_start must be > 0"), std::string::npos) << e;
  e = config_error(base + ", auto: {forward_gain: -1}}");
  EXPECT_NE(e.find("controller.auto.forward_gain"), std::string::npos) << e;
}

// configure_circuit's contract (the ground for the refusals above): it writes every field of
// JointParameters' table and each channel's range_io, so two circuits that differ in all of them
// are equal there afterwards; every derived key is refused by the file reader.
TEST(AutoScaling, LwprLayersAreBoundedToTheirPreallocatedFieldsUnlessTheFileSetsALimit) {
  // docs/model.md §9.2: max_fields = capacity = max(granular_fields, capacity) when max_fields is unset;
  // a file's own max_fields (and capacity) stay; the thesis's mode keeps the reference's unlimited LWPR.
  const std::string base = "{architecture: IV, pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 20, correct_start: 28";
  const auto parse = [&](const std::string& rest) {
    return controller_parameters_from_yaml(io::YamlReader("c.yaml"), YAML::Load(base + rest + "}"), 2, 0.02,
                                           Eigen::Vector2d(8, 3));
  };
  const ControllerParameters plain = parse("");
  const ControllerParameters bigger = parse(", mode: auto, inverse: {lwpr: {capacity: 100}}");
  const ControllerParameters own = parse(", mode: auto, inverse: {lwpr: {max_fields: 500}}");
  const ControllerParameters wider = parse(", mode: auto, auto: {granular_fields: 32}");
  const ControllerParameters thesis = parse(", inverse: {output_gain: 5}");
  EXPECT_EQ(plain.inverse_circuit.lwpr.max_fields, 64);
  EXPECT_EQ(plain.inverse_circuit.lwpr.capacity, 64);
  EXPECT_EQ(plain.forward_circuit.lwpr.max_fields, 64);
  EXPECT_EQ(bigger.inverse_circuit.lwpr.max_fields, 100);
  EXPECT_EQ(bigger.inverse_circuit.lwpr.capacity, 100);
  EXPECT_EQ(own.inverse_circuit.lwpr.max_fields, 500);
  EXPECT_EQ(own.inverse_circuit.lwpr.capacity, 64);
  EXPECT_EQ(wider.inverse_circuit.lwpr.max_fields, 64) << "max(granular_fields, capacity)";
  EXPECT_EQ(thesis.inverse_circuit.lwpr.max_fields, 0);
  EXPECT_NE(config_error(base + ", mode: auto, auto: {granular_fields: 0}}").find("granular_fields"),
            std::string::npos);
}

TEST(AutoScaling, ConfigureCircuitWritesEveryDerivedKeyAndFilesMayNotSetThem) {
  const cerebellum::CircuitParameters fresh = cerebellum::CircuitParameters::make(2, 2, 4);
  cerebellum::CircuitParameters a = fresh, b = fresh;
  for (cerebellum::JointParameters& j : b.joint) {
    io::for_each_field(cerebellum::JointParameters::fields(), [&](const auto& f) {
      using T = typename std::decay_t<decltype(f)>::value_type;
      if constexpr (std::is_same_v<T, double>)
        f.of(j) = 1.5 * f.of(j) + 0.25;
      else if constexpr (std::is_same_v<T, bool>)
        f.of(j) = !f.of(j);
      else if constexpr (std::is_same_v<T, cerebellum::SignalRange>)
        f.of(j) = {-7.0, 3.0};
      else
        static_assert(sizeof(T) == 0, "a joint field of a new type: perturb it here");
    });
  }
  for (cerebellum::ChannelParameters& ch : b.channel) ch.range_io = {-0.3, 0.2};
  const AutoScalingParameters automatic;
  automatic.configure_circuit(a, 0.02);
  automatic.configure_circuit(b, 0.02);
  for (std::size_t n = 0; n < a.joint.size(); ++n) {
    io::for_each_field(cerebellum::JointParameters::fields(), [&](const auto& f) {
      using T = typename std::decay_t<decltype(f)>::value_type;
      if constexpr (std::is_same_v<T, cerebellum::SignalRange>) {
        EXPECT_EQ(f.of(a.joint[n]).lo, f.of(b.joint[n]).lo) << f.name;
        EXPECT_EQ(f.of(a.joint[n]).hi, f.of(b.joint[n]).hi) << f.name;
      } else {
        EXPECT_EQ(f.of(a.joint[n]), f.of(b.joint[n])) << f.name << " is not derived";
      }
    });
  }
  for (std::size_t c = 0; c < a.channel.size(); ++c) {
    EXPECT_EQ(a.channel[c].range_io.lo, b.channel[c].range_io.lo);
    EXPECT_EQ(a.channel[c].range_io.hi, b.channel[c].range_io.hi);
  }
  const std::vector<std::string_view> keys = AutoScalingParameters::derived_circuit_keys();
  EXPECT_EQ(keys.size(), io::field_names<cerebellum::JointParameters>().size() + 1);
  const std::string base = "{architecture: IV, pid: {kp: 2.9, ki: 1.94, kd: 0.005}, learn_start: 20, correct_start: 28";
  for (const std::string_view key : keys) {
    const bool flag = key == "io_dcn_nonnegative" || key == "pc_dcn_needs_pf";
    const std::string value = flag ? "true" : (key == "range_io" || key == "range_signal") ? "[-1, 1]" : "1";
    const std::string e = config_error(base + ", mode: auto, inverse: {" + std::string(key) + ": " + value + "}}");
    EXPECT_NE(e.find("key 'controller.inverse." + std::string(key) + "': is derived in automatic mode"),
              std::string::npos)
        << e;
  }
}

}  // namespace
}  // namespace mcnn::control

namespace mcnn::control {
namespace {

// The computed-torque baseline (docs/model.md §9.4) on the 2-link arm: with the plant's exact inverse
// dynamics the error decays as a critically damped system at ω = 12.15 rad/s (the delay rule at 50 Hz,
// below 2π·2), so after 5 s it is far below the weak PID's; without a model the controller refuses the
// tick.
TEST(ComputedTorque, WithTheExactModelTheArmTracksTheReferenceAndWithoutOneTheTickIsRefused) {
  ControllerParameters p = arm2_spec_setting(Architecture::feedback_only);
  p.computed_torque = ComputedTorqueParameters{};
  plants::TwoLinkArm arm(arm2_spec_plant());
  CerebellarController c(p, arm2_spec_reference());
  Eigen::VectorXd tau(2);
  EXPECT_EQ(c.update(0.0, 0.02, arm.q(), arm.qdot(), tau), ControllerStatus::no_inverse_model);
  c.set_inverse_model([&arm](const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                             const Eigen::Ref<const Eigen::VectorXd>& a,
                             Eigen::Ref<Eigen::VectorXd> t) { return arm.inverse_dynamics(q, v, a, t); });
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ(c.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau), ControllerStatus::ok);
    EXPECT_EQ(c.signals().tau_fb.norm(), 0.0) << "computed torque replaces the weak PID";
    arm.step(tau, 0.02);
    if (k >= 250) worst = std::max(worst, c.signals().epsilon.cwiseAbs().maxCoeff());
  }
  // The arm starts on the reference's offset; the remaining error comes from the zero-order hold of
  // the 50 Hz command and the finite-difference q̈_r.
  EXPECT_LT(worst, 2e-3);
}

// The bandwidth rule by hand: ω = min(2π·bandwidth, φ / (2.058 (d + 1) dt)).
TEST(ComputedTorque, TheBandwidthSpendsThePhaseBudgetOnTheDeadTime) {
  ComputedTorqueParameters p;                               // 2 Hz, φ = 0.5
  EXPECT_NEAR(p.omega(0.02), 0.5 / (2.058 * 0.02), 1e-12);  // 12.149 < 4π: the rule binds
  p.delay = 3;
  EXPECT_NEAR(p.omega(0.02), 0.5 / (2.058 * 0.08), 1e-12);  // 3.037 rad/s = 0.48 Hz
  p.bandwidth = 0.25;
  EXPECT_NEAR(p.omega(0.02), 2.0 * std::numbers::pi * 0.25, 1e-12);  // the cap binds
  p.delay = 0;
  p.bandwidth = 2.0;
  EXPECT_NEAR(p.omega(0.001), 4.0 * std::numbers::pi, 1e-12);  // 1 kHz: 243 rad/s allowed, the cap binds
}

// Why the rule: the same arm seen through a 3-tick sensor delay (what SensorModel does: the
// controller gets q, q̇ of 3 ticks ago). The error loop crosses over at 2.06 ω; at ω = 2π·2 the dead
// time (d + 1) dt = 80 ms costs 119° there, more than the 76° margin, so the loop rings up to the
// actuator's bound (an error of 1.5 rad); told the delay, the rule lowers ω to 3.04 rad/s and the
// error stays below 0.07 rad (what the model evaluated at the 60 ms old state leaves).
TEST(ComputedTorque, ToldTheSensorDelayTheExactModelLoopStaysStable) {
  const auto worst_error = [](int told_delay) {
    ControllerParameters p = arm2_spec_setting(Architecture::feedback_only);
    p.computed_torque = ComputedTorqueParameters{};
    p.computed_torque->delay = told_delay;
    plants::TwoLinkArm arm(arm2_spec_plant());
    CerebellarController c(p, arm2_spec_reference());
    c.set_inverse_model([&arm](const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                               const Eigen::Ref<const Eigen::VectorXd>& a,
                               Eigen::Ref<Eigen::VectorXd> t) { return arm.inverse_dynamics(q, v, a, t); });
    std::deque<std::pair<Eigen::VectorXd, Eigen::VectorXd>> line(4, {arm.q(), arm.qdot()});  // 3 ticks old at front
    const auto reference = arm2_spec_reference();
    Eigen::VectorXd tau(2), q_r(2), qdot_r(2);
    double worst = 0.0;
    for (int k = 0; k < 1000; ++k) {
      reference->sample(0.02 * k, q_r, qdot_r);
      if (k >= 500) worst = std::max(worst, (q_r - arm.q()).cwiseAbs().maxCoeff());  // the true error
      line.emplace_back(arm.q(), arm.qdot());
      line.pop_front();
      if (c.update(0.02 * k, 0.02, line.front().first, line.front().second, tau) != ControllerStatus::ok) return 1e9;
      arm.step(tau.cwiseMax(-20.0).cwiseMin(20.0), 0.02);  // a bounded actuator: an unstable loop rings, not NaN
    }
    return worst;
  };
  EXPECT_GT(worst_error(0), 0.5) << "2 Hz under an 80 ms dead time is past the margin: it rings at the limit";
  EXPECT_LT(worst_error(3), 0.1);
}

}  // namespace
}  // namespace mcnn::control

namespace mcnn::control {
namespace {

// Iterative learning control (docs/model.md §9.4) on the 2-link arm: trial to trial the feed-forward
// absorbs what the weak PID had to do, so the position offset the velocity PID leaves (≈ 0.5 rad)
// falls below 0.05 rad within 75 periods of 4 s; a checkpoint carries the table; a reference without a
// period is refused.
TEST(IterativeLearningControl, TheFeedForwardRemovesTheWeakPidsErrorAndIsCheckpointed) {
  ControllerParameters p = arm2_spec_setting(Architecture::feedback_only);
  p.ilc = IlcParameters{};
  p.learn_start = 0.0;
  p.correct_start = 0.0;
  plants::TwoLinkArm arm(arm2_spec_plant());
  CerebellarController c(p, arm2_spec_reference());
  Eigen::VectorXd tau(2);
  double first = 0.0, last = 0.0;
  int k = 0;
  for (; k < 15000; ++k) {
    ASSERT_EQ(c.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau), ControllerStatus::ok);
    arm.step(tau, 0.02);
    const double e = c.signals().epsilon.cwiseAbs().maxCoeff();
    if (k >= 200 && k < 400) first = std::max(first, e);
    if (k >= 14800) last = std::max(last, e);
  }
  EXPECT_GT(first, 0.3) << "the weak PID alone leaves a large error";
  EXPECT_LT(last, 0.05);
  const std::string saved = c.save_state();
  CerebellarController d(p, arm2_spec_reference());
  d.restore_state(saved, "memory");
  Eigen::VectorXd tau_d(2);
  ASSERT_EQ(c.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau), ControllerStatus::ok);
  ASSERT_EQ(d.update(0.02 * k, 0.02, arm.q(), arm.qdot(), tau_d), ControllerStatus::ok);
  EXPECT_EQ(tau, tau_d);
  auto flat = std::make_shared<MinimumJerkPlanner>(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), 0.0, 1.0);
  EXPECT_THROW(CerebellarController(p, flat), std::invalid_argument);
}

}  // namespace
}  // namespace mcnn::control
