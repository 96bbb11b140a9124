#include "mcnn/cerebellum/circuit_parameters.hpp"

#include <fmt/format.h>

#include <algorithm>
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
  p.lwpr.set_init_D_spherical(0.5);  // docs/model.md §2: the authors' granular layer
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
      ch.rule<PfPcRule>() = PfPcRule{1e-3, 1e-3, 170};
      ch.rule<PcDcnRule>() = PcDcnRule{1e-4, 1e-4, 2};
      ch.rule<MfDcnRule>() = MfDcnRule{1e-4, 1e-4, 2};
      ch.rule<IoDcnRule>() = IoDcnRule{1e-4, 1e-5, 100};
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
      ch.rule<PfPcRule>() = PfPcRule{row.pfpc_ltp[cc], row.pfpc_ltd[cc], row.pfpc_alpha[cc]};
      ch.rule<PcDcnRule>() = PcDcnRule{1e-4, 1e-4, 2};
      ch.rule<MfDcnRule>() = MfDcnRule{1e-4, 1e-4, 2};
      ch.rule<IoDcnRule>() = IoDcnRule{row.iodcn_mtp[cc], row.iodcn_mtd[cc], row.iodcn_alpha[cc]};
    }
  }
}

namespace {
void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("circuit parameter " + message);
}
void check_range(const SignalRange& r, const std::string& name) {
  if (const char* problem = io::NumberList<SignalRange>::problem(r)) {
    require(false, fmt::format("{}: {} (got [{}, {}])", name, problem, r.lo, r.hi));
  }
}
}  // namespace

int CircuitParameters::io_history_ticks() const {
  int back = 1;  // the earliest tick k − m any channel's IO–DCN rule reads (docs/model.md §9.3)
  for (const ChannelParameters& ch : channel) {
    const IoDcnRule& r = ch.rule<IoDcnRule>();
    back = std::max({back, r.agreement_lag, r.oscillation_penalty > 0.0 ? 3 : 1});
  }
  return back - 1;
}

bool CircuitParameters::io_turnover_used() const {
  return std::any_of(channel.begin(), channel.end(),
                     [](const ChannelParameters& ch) { return ch.rule<IoDcnRule>().oscillation_penalty > 0.0; });
}

void CircuitParameters::validate() const {
  io::check_bounds(*this, "circuit parameter ");
  require(static_cast<int>(joint.size()) == joints,
          fmt::format("joint: {} entries for {} joints", joint.size(), joints));
  require(static_cast<int>(channel.size()) == joints * channels,
          fmt::format("channel: {} entries for {} joints x {} channels", channel.size(), joints, channels));
  for (int n = 0; n < joints; ++n) {
    const JointParameters& j = joint[static_cast<std::size_t>(n)];
    const std::string joint_where = fmt::format("[joint {}]", n + 1);
    check_range(j.range_signal, "range_signal" + joint_where);
    io::check_bounds(j, "circuit parameter ", joint_where);
    for (int c = 0; c < channels; ++c) {
      const ChannelParameters& ch = at(n, c);
      const std::string where = fmt::format("[joint {}][channel {}]", n + 1, c + 1);
      check_range(ch.range_io, "range_io" + where);
      PlasticityRules::for_each([&]<class R>(std::type_identity<R>, std::size_t) {
        io::check_bounds(ch.rule<R>(), fmt::format("circuit parameter plasticity.{}.", R::name), where);
      });
    }
  }
  if (clip_weights) {
    require(!std::isnan(weight_min) && !std::isnan(weight_max) && weight_min < weight_max,
            fmt::format("clip: weight_min must be < weight_max (got [{}, {}])", weight_min, weight_max));
  }
  require(!granular.empty(), "granular: must name a layer (lwpr, external or a registered one)");
  if (granular_layout == GranularLayout::per_joint) {
    require(granular != kExternalGranular, "granular_layout: per_joint needs a granular layer (not external)");
    require(inputs % joints == 0,
            fmt::format("granular_layout: per_joint needs the inputs to be a multiple of the joints (joint n's are "
                        "n, N + n, 2N + n, ...; got {} inputs for {} joints)",
                        inputs, joints));
  }
  if (granular == kLwprGranular) {
    require(lwpr.n_in == inputs && lwpr.n_out == joints,
            fmt::format("lwpr: must have n_in = inputs = {} and n_out = joints = {} (got {} and {})", inputs, joints,
                        lwpr.n_in, lwpr.n_out));
    lwpr.validate();
  }
}

std::string to_string(DcnKind k) { return std::string(io::enum_name(k)); }
std::string to_string(PlasticityPreset p) { return std::string(io::enum_name(p)); }

}  // namespace mcnn::cerebellum
