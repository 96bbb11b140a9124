#include "mcnn/cerebellum/circuit_serialization.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/field_json.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <array>
#include <type_traits>
#include <vector>
#include <cstring>
#include <stdexcept>

namespace mcnn::cerebellum {

namespace {

nlohmann::json range_json(const SignalRange& r) { return nlohmann::json::array({r.lo, r.hi}); }

using io::fields_json;

std::string difference(const nlohmann::json& a, const nlohmann::json& b, const std::string& path) {
  if (a.type() != b.type()) return fmt::format("{}: {} vs {}", path.empty() ? "(root)" : path, a.dump(), b.dump());
  if (a.is_object()) {
    for (const auto& [k, v] : a.items()) {
      const std::string p = path.empty() ? k : path + "." + k;
      if (!b.contains(k)) return fmt::format("{}: present vs missing", p);
      if (std::string d = difference(v, b[k], p); !d.empty()) return d;
    }
    for (const auto& [k, v] : b.items()) {
      if (!a.contains(k)) return fmt::format("{}: missing vs present", path.empty() ? k : path + "." + k);
    }
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return fmt::format("{}: {} entries vs {}", path, a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      if (std::string d = difference(a[i], b[i], fmt::format("{}[{}]", path, i)); !d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : fmt::format("{}: {} vs {}", path, a.dump(), b.dump());
}

}  // namespace

std::string circuit_parameters_json(const CircuitParameters& p) {
  nlohmann::json j = fields_json(p);
  j["granular"] = p.granular;
  if (p.granular == kLwprGranular) {
    j["lwpr"] = fields_json(p.lwpr);
  } else if (p.granular != kExternalGranular) {
    j["granular_settings"] = nlohmann::json::parse(p.granular_settings);
  }
  j["clip_weights"] = p.clip_weights;
  if (p.clip_weights) j["clip"] = nlohmann::json::array({p.weight_min, p.weight_max});
  nlohmann::json joints = nlohmann::json::array();
  for (int n = 0; n < p.joints; ++n) {
    nlohmann::json jj = fields_json(p.joint[static_cast<std::size_t>(n)]);
    nlohmann::json channels = nlohmann::json::array();
    for (int c = 0; c < p.channels; ++c) {
      const ChannelParameters& ch = p.at(n, c);
      nlohmann::json cj = {{"range_io", range_json(ch.range_io)}};
      PlasticityRules::for_each(
          [&]<class R>(std::type_identity<R>, std::size_t) { cj[std::string(R::name)] = fields_json(ch.rule<R>()); });
      channels.push_back(cj);
    }
    jj["channels"] = channels;
    joints.push_back(jj);
  }
  j["joint"] = joints;
  return j.dump();
}

std::string first_json_difference(const std::string& a, const std::string& b) {
  return difference(nlohmann::json::parse(a), nlohmann::json::parse(b), "");
}

// ---- circuit state files -------------------------------------------------------------------------

namespace {
constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'C', 'I', 'R', 'C'};
constexpr std::int32_t kVersion = 1;

/// The state in the order of the file: the weights (PlasticityRules' order), the signals of
/// CircuitState::signal_fields() in their order (the units as one int32 per joint), then the io
/// history of H ticks (N × C·H; nothing when H = 0), then the oscillation penalty's running means
/// (N × 2C; nothing without the penalty).
template <class A>
void describe_state(A& a, CircuitState& s, int N, int C, int H, bool turnover) {
  for (Eigen::MatrixXd& w : s.weights) a.matrix("state matrix", w, N, C);
  io::for_each_field(CircuitState::signal_fields(), [&](const auto& f) {
    auto& v = s.*f.member;
    using T = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
      a.matrix("state matrix", v, N, C);
    } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
      a.vector("state vector", v, N);
    } else {
      for (int n = 0; n < N; ++n) a.scalar("receptive_fields", v[n]);
    }
  });
  a.matrix("io history", s.io_history, N, C * H);
  a.matrix("io turnover", s.io_turnover, N, turnover ? 2 * C : 0);
}
}  // namespace

void Circuit::save(const std::string& path) const { io::write_file_atomically(path, state_bytes()); }

void Circuit::load_state(const std::string& path) { load_state_bytes(io::read_file(path), path); }

std::string Circuit::state_bytes() const {
  io::detail::BinaryWriter body;
  std::string config = circuit_parameters_json(params_);
  body.scalar("config", config);
  std::int64_t ticks = state_.ticks;
  body.scalar("ticks", ticks);
  const int N = params_.joints, C = params_.channels;
  CircuitState s = state_;
  describe_state(body, s, N, C, params_.io_history_ticks(), params_.io_turnover_used());
  std::string granular = layer_ ? layer_->save_bytes() : std::string();
  body.scalar("granular", granular);
  return io::detail::seal(kMagic, kVersion, body.out);
}

void Circuit::load_state_bytes(const std::string& bytes, const std::string& path) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(fmt::format("cannot load circuit state '{}': {}", path, why));
  };
  try {
    const std::string payload = io::detail::unseal(bytes, kMagic, kVersion, "circuit state");
    io::detail::BinaryReader body(payload.data(), payload.size());
    std::string config;
    body.scalar("config", config);
    const std::string mine = circuit_parameters_json(params_);
    if (config != mine) fail("its configuration differs from this circuit's: " + first_json_difference(config, mine));
    // Read everything into a copy, then commit.
    CircuitState s = state_;
    body.scalar("ticks", s.ticks);
    const int N = params_.joints, C = params_.channels;
    describe_state(body, s, N, C, params_.io_history_ticks(), params_.io_turnover_used());
    std::string granular;
    body.scalar("granular", granular);
    if (body.position() != payload.size()) fail("trailing bytes");
    std::unique_ptr<GranularLayer> layer = layer_ ? layer_->clone() : nullptr;
    if (layer) layer->load_bytes(granular, path);
    state_ = s;  // copy-assignment: the state's arrays keep their addresses (views of them stay valid)
    layer_ = std::move(layer);
  } catch (const io::detail::FormatError& e) {
    fail(e.what());
  }
}

}  // namespace mcnn::cerebellum
