// Circuit configuration files: every key, and an error naming the key for each kind of mistake.
#include "mcnn/cerebellum/circuit_config_yaml.hpp"

#include <gtest/gtest.h>

namespace mcnn::cerebellum {
namespace {

CircuitParameters parse(const std::string& yaml) { return circuit_parameters_from_yaml(YAML::Load(yaml), "c.yaml"); }

std::string error_of(const std::string& yaml) {
  try {
    (void)parse(yaml);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

const std::string kHead = "joints: 3\nchannels: 2\ninputs: 6\n";

TEST(CircuitConfigYaml, ReadsAllKeys) {
  const CircuitParameters p =
      parse(kHead +
            "granular: lwpr\nlwpr: {init_D: 5, w_gen: 0.3}\ndcn: plain_sum\npc_on: false\nmf_on: true\n"
            "io_on: false\nlearn_granular: false\nlearn_synapses: true\nclip: [-1, 1]\n"
            "output_gain: [0.45, 0.65, 0.65]\nrange_signal: [[-1, 1], [-2, 2], [-3, 3]]\n"
            "range_io: [[[-0.1, 0.1], [-0.2, 0.2]], [[-0.3, 0.3], [-0.4, 0.4]], [[-0.5, 0.5], [-0.6, 0.6]]]\n"
            "preset: table_c1_forward\nmf_dcn_loop_gain_max: 0.5\npc_dcn_gain_max: [1, 2, 3]\n"
            "io_dcn_nonnegative: [true, false, true]\n"
            "plasticity:\n  pf_pc: {alpha: [[1, 2], [3, 4], [5, 6]]}\n  io_dcn: {mtp: 0.5, crossing_penalty: 4}\n");
  EXPECT_EQ(p.joints, 3);
  EXPECT_EQ(p.inputs, 6);
  EXPECT_EQ(p.lwpr.init_D(0, 0), 5.0);
  EXPECT_EQ(p.lwpr.w_gen, 0.3);
  EXPECT_EQ(p.lwpr.init_alpha(0, 0), 100.0) << "docs/model.md §2 defaults for the keys not given";
  EXPECT_EQ(p.dcn, DcnKind::plain_sum);
  EXPECT_FALSE(p.pc_on);
  EXPECT_FALSE(p.io_on);
  EXPECT_FALSE(p.learn_granular);
  EXPECT_TRUE(p.clip_weights);
  EXPECT_EQ(p.weight_max, 1.0);
  EXPECT_EQ(p.joint[1].output_gain, 0.65);
  EXPECT_EQ(p.joint[2].range_signal.hi, 3.0);
  EXPECT_EQ(p.at(2, 1).range_io.lo, -0.6);
  EXPECT_EQ(p.at(1, 0).rule<PfPcRule>().alpha, 3.0);      // override
  EXPECT_EQ(p.at(0, 0).rule<PfPcRule>().ltp, 1e-2);       // from the preset
  EXPECT_EQ(p.at(2, 1).rule<IoDcnRule>().mtp, 0.5);       // override, every microcircuit
  EXPECT_EQ(p.at(2, 1).rule<IoDcnRule>().alpha, 1000.0);  // from the preset
  EXPECT_EQ(p.at(1, 0).rule<IoDcnRule>().crossing_penalty, 4.0);
  EXPECT_EQ(p.joint[2].mf_dcn_loop_gain_max, 0.5);
  EXPECT_EQ(p.joint[1].pc_dcn_gain_max, 2.0);
  EXPECT_TRUE(p.joint[0].io_dcn_nonnegative);
  EXPECT_FALSE(p.joint[1].io_dcn_nonnegative);
}

TEST(CircuitConfigYaml, ErrorsNameTheKey) {
  EXPECT_EQ(error_of("joints: 3\nchannels: 2\n"),
            "c.yaml:1: key 'inputs': missing required key");  // a whole section is not repeated
  EXPECT_EQ(
      error_of(kHead + "gain: 2\n"),
      "c.yaml:4: key 'gain': unknown key (expected one of: joints, channels, inputs, dcn, pc_on, mf_on, io_on, "
      "learn_granular, learn_synapses, granular_layout, granular_neighbours, leak, leak_rate, clip, dcn_range_factor, "
      "granular, io_dcn_nonnegative, lwpr, mf_dcn_loop_gain_max, "
      "output_gain, pc_dcn_gain_max, pc_dcn_needs_pf, "
      "plasticity, preset, purkinje_range_floor, purkinje_range_gain, purkinje_range_ticks, range_io, range_signal) "
      "(got gain)");
  EXPECT_EQ(error_of(kHead + "pc_on: maybe\n"), "c.yaml:4: key 'pc_on': expected true or false (got maybe)");
  EXPECT_EQ(error_of(kHead + "range_io: [[[-1, 1], [-1, 1]], [[-1, 1], [-1, 1]]]\n"),
            "c.yaml:4: key 'range_io': expected one value or 3 joints, each a list of 2 channels (got "
            "[[[-1, 1], [-1, 1]], [[-1, 1], [-1, 1]]])");
  EXPECT_EQ(error_of(kHead + "range_signal: [0.5, 0.5]\n"),
            "c.yaml:4: key 'range_signal': lo must be smaller than hi (got [0.5, 0.5])");
  EXPECT_EQ(error_of(kHead + "plasticity:\n  pf_pc: {alpha: -3}\n"),
            "c.yaml:5: key 'plasticity.pf_pc.alpha': must be finite and >= 0 (got -3)");
  EXPECT_EQ(error_of(kHead + "plasticity:\n  pf_pc: {beta: 1}\n"),
            "c.yaml:5: key 'plasticity.pf_pc.beta': unknown key (expected ltp, ltd, alpha) (got beta)");
  EXPECT_EQ(error_of(kHead + "plasticity:\n  io_dcn: {mtp: [[1, 2], [3, 4]]}\n"),
            "c.yaml:5: key 'plasticity.io_dcn.mtp': expected one value or 3 joints, each a list of 2 channels "
            "(got [[1, 2], [3, 4]])");
  EXPECT_EQ(error_of(kHead + "output_gain: [1, 2]\n"),
            "c.yaml:4: key 'output_gain': expected one value or a list of 3 (one per joint) (got [1, 2])");
  EXPECT_EQ(error_of(kHead + "dcn: max\n"), "c.yaml:4: key 'dcn': expected nested_tanh or plain_sum (got max)");
  EXPECT_EQ(error_of("joints: 2\nchannels: 2\ninputs: 4\npreset: table_c1_inverse\n")
                .rfind("c.yaml:4: key 'preset': plasticity preset table_c1_inverse is defined for 3 joints", 0),
            0u);
  EXPECT_EQ(error_of(kHead + "lwpr: {w_gen: 2}\n"), "c.yaml:4: key 'lwpr.w_gen': must be in (0, 1) (got 2)");
}

TEST(CircuitConfigYaml, ShippedExampleIsValid) {
  const CircuitParameters p = load_circuit_config(MCNN_DATA_DIR "/../examples/circuits/inverse_wrist.yaml");
  EXPECT_EQ(p.joints, 3);
  EXPECT_EQ(p.at(2, 0).rule<PfPcRule>().alpha, 500.0);  // Table C.1 inverse, joint 3, channel 1
  EXPECT_EQ(p.joint[0].output_gain, 0.45);
  EXPECT_EQ(p.at(1, 0).range_io.hi, 0.3);
}

}  // namespace
}  // namespace mcnn::cerebellum
