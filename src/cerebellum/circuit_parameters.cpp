#include "mcnn/cerebellum/circuit_parameters.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace mcnn::cerebellum {

CircuitParameters CircuitParameters::make(int joints, int channels, int inputs) {
  if (joints < 1 || channels < 1 || inputs < 1) {
    throw std::invalid_argument(
        fmt::format("circuit: joints, channels and inputs must be >= 1 (got {}, {}, {})", joints, channels, inputs));
  }
  CircuitParameters p;
  p.joints = joints;
  p.channels = channels;
  p.inputs = inputs;
  p.lwpr = learning::LwprParameters::defaults(inputs, joints);
  p.lwpr.set_init_D_spherical(0.5);  // SPEC §5.1: the authors' granular layer
  p.lwpr.set_init_alpha(100.0);
  p.lwpr.w_gen = 0.4;
  p.lwpr.w_prune = 0.95;
  p.lwpr.diag_only = true;
  p.lwpr.update_D = false;
  p.lwpr.meta = false;
  p.joint.assign(static_cast<std::size_t>(joints), JointParameters{});
  p.channel.assign(static_cast<std::size_t>(joints * channels), ChannelParameters{});
  p.apply_preset(PlasticityPreset::appendix_b);
  return p;
}

namespace {
// Table C.1 of the thesis (Appendix C, IEEE RA-L 2020), per joint n = 1..3 and channel [ccm1, ccm2].
struct TableRow {
  std::array<double, 2> pfpc_ltp, pfpc_ltd, pfpc_alpha;
  std::array<double, 2> iodcn_mtp, iodcn_mtd, iodcn_alpha;
};
constexpr double p33 = 5.011872336272722e-04;  // 10^−3.3
const std::array<TableRow, 3> kTableC1Forward = {{
    {{1e-2, p33}, {1e-2, p33}, {800, 170}, {1e-3, 1e-4}, {1e-4, 1e-5}, {1000, 100}},
    {{1e-2, p33}, {1e-2, p33}, {800, 170}, {1e-3, 1e-3}, {1e-4, 1e-4}, {600, 100}},
    {{1e-2, 1e-1}, {1e-2, 1e-1}, {800, 170}, {1e-4, 1e-4}, {1e-5, 1e-5}, {300, 1000}},
}};
const std::array<TableRow, 3> kTableC1Inverse = {{
    {{1e-2, 1e-3}, {1e-2, 1e-3}, {300, 70}, {1e-3, 1e-4}, {1e-4, 1e-5}, {100, 100}},
    {{1e-2, 1e-3}, {1e-2, 1e-3}, {300, 70}, {1e-3, 1e-3}, {1e-4, 1e-4}, {100, 200}},
    {{1e-2, 1e-3}, {1e-2, 1e-3}, {500, 70}, {1e-4, 1e-4}, {1e-5, 1e-5}, {500, 200}},
}};
}  // namespace

void CircuitParameters::apply_preset(PlasticityPreset preset) {
  if (preset == PlasticityPreset::appendix_b) {
    for (ChannelParameters& ch : channel) {
      ch.pf_pc = PfPcRule{1e-3, 1e-3, 170};
      ch.pc_dcn = PcDcnRule{1e-4, 1e-4, 2};
      ch.mf_dcn = MfDcnRule{1e-4, 1e-4, 2};
      ch.io_dcn = IoDcnRule{1e-4, 1e-5, 100};
    }
    return;
  }
  if (joints != 3 || channels != 2) {
    throw std::invalid_argument(
        fmt::format("plasticity preset {} is defined for 3 joints and 2 channels (got {} and {})", to_string(preset),
                    joints, channels));
  }
  const auto& table = preset == PlasticityPreset::table_c1_forward ? kTableC1Forward : kTableC1Inverse;
  for (int n = 0; n < 3; ++n) {
    const TableRow& row = table[static_cast<std::size_t>(n)];
    for (int c = 0; c < 2; ++c) {
      const auto cc = static_cast<std::size_t>(c);
      ChannelParameters& ch = at(n, c);
      ch.pf_pc = PfPcRule{row.pfpc_ltp[cc], row.pfpc_ltd[cc], row.pfpc_alpha[cc]};
      ch.pc_dcn = PcDcnRule{1e-4, 1e-4, 2};
      ch.mf_dcn = MfDcnRule{1e-4, 1e-4, 2};
      ch.io_dcn = IoDcnRule{row.iodcn_mtp[cc], row.iodcn_mtd[cc], row.iodcn_alpha[cc]};
    }
  }
}

namespace {
void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("circuit parameter " + message);
}
bool ok_rate(double v) { return std::isfinite(v) && v >= 0.0; }
void check_range(const SignalRange& r, const std::string& name) {
  require(std::isfinite(r.lo) && std::isfinite(r.hi),
          fmt::format("{}: bounds must be finite (got [{}, {}])", name, r.lo, r.hi));
  require(r.lo < r.hi, fmt::format("{}: lo must be < hi (got [{}, {}])", name, r.lo, r.hi));
}
}  // namespace

void CircuitParameters::validate() const {
  require(joints >= 1, fmt::format("joints must be >= 1 (got {})", joints));
  require(channels >= 1, fmt::format("channels must be >= 1 (got {})", channels));
  require(inputs >= 1, fmt::format("inputs must be >= 1 (got {})", inputs));
  require(static_cast<int>(joint.size()) == joints,
          fmt::format("joint: {} entries for {} joints", joint.size(), joints));
  require(static_cast<int>(channel.size()) == joints * channels,
          fmt::format("channel: {} entries for {} joints x {} channels", channel.size(), joints, channels));
  for (int n = 0; n < joints; ++n) {
    const JointParameters& j = joint[static_cast<std::size_t>(n)];
    check_range(j.range_signal, fmt::format("range_signal[joint {}]", n + 1));
    require(std::isfinite(j.output_gain) && j.output_gain > 0.0,
            fmt::format("output_gain[joint {}] must be finite and > 0 (got {})", n + 1, j.output_gain));
    for (int c = 0; c < channels; ++c) {
      const ChannelParameters& ch = at(n, c);
      const std::string where = fmt::format("[joint {}][channel {}]", n + 1, c + 1);
      check_range(ch.range_io, "range_io" + where);
      const auto rule = [&](const char* name, const char* a_name, const char* b_name, double a, double b,
                            double alpha) {
        require(ok_rate(a) && ok_rate(b) && ok_rate(alpha),
                fmt::format("plasticity.{}{}: {}, {}, alpha must be finite and >= 0 (got {}, {}, {})", name, where,
                            a_name, b_name, a, b, alpha));
      };
      rule("pf_pc", "ltp", "ltd", ch.pf_pc.ltp, ch.pf_pc.ltd, ch.pf_pc.alpha);
      rule("pc_dcn", "ltp", "ltd", ch.pc_dcn.ltp, ch.pc_dcn.ltd, ch.pc_dcn.alpha);
      rule("mf_dcn", "ltp", "ltd", ch.mf_dcn.ltp, ch.mf_dcn.ltd, ch.mf_dcn.alpha);
      rule("io_dcn", "mtp", "mtd", ch.io_dcn.mtp, ch.io_dcn.mtd, ch.io_dcn.alpha);
    }
  }
  if (clip_weights) {
    require(!std::isnan(weight_min) && !std::isnan(weight_max) && weight_min < weight_max,
            fmt::format("clip: weight_min must be < weight_max (got [{}, {}])", weight_min, weight_max));
  }
  if (granular == GranularKind::lwpr) {
    require(lwpr.n_in == inputs && lwpr.n_out == joints,
            fmt::format("lwpr: must have n_in = inputs = {} and n_out = joints = {} (got {} and {})", inputs, joints,
                        lwpr.n_in, lwpr.n_out));
    lwpr.validate();
  }
}

std::string to_string(GranularKind k) { return k == GranularKind::lwpr ? "lwpr" : "external"; }
std::string to_string(DcnKind k) { return k == DcnKind::nested_tanh ? "nested_tanh" : "plain_sum"; }
std::string to_string(PlasticityPreset p) {
  switch (p) {
    case PlasticityPreset::appendix_b:
      return "appendix_b";
    case PlasticityPreset::table_c1_forward:
      return "table_c1_forward";
    case PlasticityPreset::table_c1_inverse:
      return "table_c1_inverse";
  }
  return "?";
}

}  // namespace mcnn::cerebellum
