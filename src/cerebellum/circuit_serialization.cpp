#include "mcnn/cerebellum/circuit_serialization.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/cerebellum/circuit.hpp"
#include "mcnn/io/atomic_file.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstring>
#include <stdexcept>

namespace mcnn::cerebellum {

namespace {

nlohmann::json range_json(const SignalRange& r) { return nlohmann::json::array({r.lo, r.hi}); }

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json lwpr_json(const learning::LwprParameters& l) {
  nlohmann::json j;
  j["n_in"] = l.n_in;
  j["n_out"] = l.n_out;
  j["norm_in"] = std::vector<double>(l.norm_in.data(), l.norm_in.data() + l.norm_in.size());
  j["norm_out"] = std::vector<double>(l.norm_out.data(), l.norm_out.data() + l.norm_out.size());
  j["kernel"] = learning::to_string(l.kernel);
  j["diag_only"] = l.diag_only;
  j["update_D"] = l.update_D;
  j["meta"] = l.meta;
  j["meta_rate"] = l.meta_rate;
  j["penalty"] = l.penalty;
  j["init_D"] = matrix_json(l.init_D);
  j["init_alpha"] = matrix_json(l.init_alpha);
  j["w_gen"] = l.w_gen;
  j["w_prune"] = l.w_prune;
  j["init_lambda"] = l.init_lambda;
  j["final_lambda"] = l.final_lambda;
  j["tau_lambda"] = l.tau_lambda;
  j["init_S2"] = l.init_S2;
  j["add_threshold"] = l.add_threshold;
  j["untrusted_offsets"] = l.untrusted_offsets;
  j["capacity"] = l.capacity;
  return j;
}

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
  nlohmann::json j;
  j["joints"] = p.joints;
  j["channels"] = p.channels;
  j["inputs"] = p.inputs;
  j["granular"] = to_string(p.granular);
  if (p.granular == GranularKind::lwpr) j["lwpr"] = lwpr_json(p.lwpr);
  j["dcn"] = to_string(p.dcn);
  j["pc_on"] = p.pc_on;
  j["mf_on"] = p.mf_on;
  j["io_on"] = p.io_on;
  j["learn_granular"] = p.learn_granular;
  j["learn_synapses"] = p.learn_synapses;
  j["clip_weights"] = p.clip_weights;
  if (p.clip_weights) j["clip"] = nlohmann::json::array({p.weight_min, p.weight_max});
  nlohmann::json joints = nlohmann::json::array();
  for (int n = 0; n < p.joints; ++n) {
    const JointParameters& jp = p.joint[static_cast<std::size_t>(n)];
    nlohmann::json jj;
    jj["range_signal"] = range_json(jp.range_signal);
    jj["output_gain"] = jp.output_gain;
    nlohmann::json channels = nlohmann::json::array();
    for (int c = 0; c < p.channels; ++c) {
      const ChannelParameters& ch = p.at(n, c);
      channels.push_back({{"range_io", range_json(ch.range_io)},
                          {"pf_pc", {{"ltp", ch.pf_pc.ltp}, {"ltd", ch.pf_pc.ltd}, {"alpha", ch.pf_pc.alpha}}},
                          {"pc_dcn", {{"ltp", ch.pc_dcn.ltp}, {"ltd", ch.pc_dcn.ltd}, {"alpha", ch.pc_dcn.alpha}}},
                          {"mf_dcn", {{"ltp", ch.mf_dcn.ltp}, {"ltd", ch.mf_dcn.ltd}, {"alpha", ch.mf_dcn.alpha}}},
                          {"io_dcn", {{"mtp", ch.io_dcn.mtp}, {"mtd", ch.io_dcn.mtd}, {"alpha", ch.io_dcn.alpha}}}});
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

// The order in which the state is written: weights first, then the last tick's signals.
std::array<Eigen::MatrixXd*, 11> state_matrices(CircuitState& s) {
  return {&s.w_pfpc, &s.w_pcdcn, &s.w_mfdcn, &s.w_iodcn, &s.io,     &s.x_pc,
          &s.p,      &s.d,       &s.x_pcdcn, &s.x_mfdcn, &s.x_iodcn};
}
std::array<Eigen::VectorXd*, 6> state_vectors(CircuitState& s) {
  return {&s.x_pf, &s.dcn_pc, &s.dcn_mf, &s.dcn_io, &s.x_dcn, &s.output};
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
  for (Eigen::MatrixXd* w : state_matrices(s)) body.matrix("state matrix", *w, N, C);
  for (Eigen::VectorXd* v : state_vectors(s)) body.vector("state vector", *v, N);
  for (int n = 0; n < N; ++n) body.scalar("receptive_fields", s.receptive_fields[n]);
  std::string granular = layer_ ? layer_->save_bytes() : std::string();
  body.scalar("granular", granular);
  std::string file(kMagic, sizeof(kMagic));
  io::detail::put_le<std::int32_t>(file, kVersion);
  io::detail::put_le<std::int64_t>(file, static_cast<std::int64_t>(body.out.size()));
  file += body.out;
  io::detail::put_le<std::uint64_t>(file, io::detail::fnv1a(body.out.data(), body.out.size()));
  return file;
}

void Circuit::load_state_bytes(const std::string& bytes, const std::string& path) {
  const auto fail = [&](const std::string& why) {
    throw std::runtime_error(fmt::format("cannot load circuit state '{}': {}", path, why));
  };
  try {
    if (bytes.size() < sizeof(kMagic) + 12 + 8 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
      fail("not an mcnn circuit state file");
    }
    io::detail::BinaryReader header(bytes.data() + sizeof(kMagic), 12);
    int version = 0;
    header.scalar("version", version);
    if (version != kVersion)
      fail(fmt::format("format version {} is not supported (this build reads version {})", version, kVersion));
    std::int64_t payload = 0;
    header.scalar("payload size", payload);
    const std::size_t start = sizeof(kMagic) + 12;
    if (payload < 0 || bytes.size() != start + static_cast<std::size_t>(payload) + 8)
      fail("truncated or extended file");
    std::uint64_t checksum;
    std::memcpy(&checksum, bytes.data() + start + payload, 8);
    if (checksum != io::detail::fnv1a(bytes.data() + start, static_cast<std::size_t>(payload)))
      fail("checksum mismatch: the file is corrupt");
    io::detail::BinaryReader body(bytes.data() + start, static_cast<std::size_t>(payload));
    std::string config;
    body.scalar("config", config);
    const std::string mine = circuit_parameters_json(params_);
    if (config != mine) fail("its configuration differs from this circuit's: " + first_json_difference(config, mine));
    // Read everything into a copy, then commit.
    CircuitState s = state_;
    body.scalar("ticks", s.ticks);
    const int N = params_.joints, C = params_.channels;
    for (Eigen::MatrixXd* w : state_matrices(s)) body.matrix("state matrix", *w, N, C);
    for (Eigen::VectorXd* v : state_vectors(s)) body.vector("state vector", *v, N);
    for (int n = 0; n < N; ++n) body.scalar("receptive_fields", s.receptive_fields[n]);
    std::string granular;
    body.scalar("granular", granular);
    if (body.position() != static_cast<std::size_t>(payload)) fail("trailing bytes");
    std::unique_ptr<GranularLayer> layer = layer_ ? layer_->clone() : nullptr;
    if (layer) layer->load_bytes(granular, path);
    state_ = std::move(s);
    layer_ = std::move(layer);
  } catch (const io::detail::FormatError& e) {
    fail(e.what());
  }
}

}  // namespace mcnn::cerebellum
