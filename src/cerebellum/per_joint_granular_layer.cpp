#include "mcnn/cerebellum/per_joint_granular_layer.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/cerebellum/granular_layer_registry.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

namespace mcnn::cerebellum {

std::vector<int> per_joint_inputs(int n, int N, int D, int k) {
  std::vector<int> out;
  const int groups = D / N;
  for (int m = 0; m < groups; ++m)
    for (int j = std::max(0, n - k); j <= std::min(N - 1, n + k); ++j) out.push_back(m * N + j);
  std::sort(out.begin(), out.end());
  return out;
}

CircuitParameters per_joint_parameters(const CircuitParameters& params, int n) {
  const std::vector<int> idx = per_joint_inputs(n, params.joints, params.inputs, params.granular_neighbours);
  const auto d = static_cast<int>(idx.size());
  CircuitParameters sub = params;
  sub.joints = 1;
  sub.inputs = d;
  sub.granular_layout = GranularLayout::all_inputs;
  sub.granular_neighbours = 0;
  sub.joint = {params.joint[static_cast<std::size_t>(n)]};
  sub.channel.assign(params.channel.begin() + n * params.channels, params.channel.begin() + (n + 1) * params.channels);
  const learning::LwprParameters& L = params.lwpr;
  learning::LwprParameters& l = sub.lwpr;
  l.n_in = d;
  l.n_out = 1;
  l.norm_in.resize(d);
  l.init_D.resize(d, d);
  l.init_alpha.resize(d, d);
  for (int a = 0; a < d; ++a) {
    l.norm_in[a] = L.norm_in[idx[static_cast<std::size_t>(a)]];
    for (int b = 0; b < d; ++b) {
      l.init_D(a, b) = L.init_D(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
      l.init_alpha(a, b) = L.init_alpha(idx[static_cast<std::size_t>(a)], idx[static_cast<std::size_t>(b)]);
    }
  }
  l.norm_out = Eigen::VectorXd::Constant(1, L.norm_out[n]);
  nlohmann::json settings = nlohmann::json::parse(params.granular_settings);
  if (settings.is_object() && settings.contains("length_scale") && settings["length_scale"].is_array() &&
      static_cast<int>(settings["length_scale"].size()) == params.inputs) {
    nlohmann::json mine = nlohmann::json::array();
    for (const int i : idx) mine.push_back(settings["length_scale"][static_cast<std::size_t>(i)]);
    settings["length_scale"] = mine;
  }
  sub.granular_settings = settings.dump();
  return sub;
}

PerJointGranularLayer::PerJointGranularLayer(const CircuitParameters& params)
    : one_teach_(Eigen::VectorXd::Zero(1)), one_out_(Eigen::VectorXd::Zero(1)) {
  for (int n = 0; n < params.joints; ++n) {
    const CircuitParameters sub = per_joint_parameters(params, n);
    layers_.push_back(make_granular_layer(sub));
    if (!layers_.back()) throw std::invalid_argument("granular_layout: per_joint needs a granular layer");
    inputs_.push_back(per_joint_inputs(n, params.joints, params.inputs, params.granular_neighbours));
    mf_.push_back(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(inputs_.back().size())));
  }
}

PerJointGranularLayer::PerJointGranularLayer(const PerJointGranularLayer& other)
    : inputs_(other.inputs_), mf_(other.mf_), one_teach_(other.one_teach_), one_out_(other.one_out_) {
  for (const auto& l : other.layers_) layers_.push_back(l->clone());
}

GranularStatus PerJointGranularLayer::step(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                           const Eigen::Ref<const Eigen::VectorXd>& teach, bool learn,
                                           Eigen::Ref<Eigen::VectorXd> x_pf) noexcept {
  GranularStatus status = GranularStatus::ok;
  for (std::size_t n = 0; n < layers_.size(); ++n) {
    Eigen::VectorXd& in = mf_[n];
    const std::vector<int>& idx = inputs_[n];
    for (std::size_t a = 0; a < idx.size(); ++a) in[static_cast<Eigen::Index>(a)] = mf[idx[a]];
    one_teach_[0] = teach[static_cast<Eigen::Index>(n)];
    const GranularStatus s = layers_[n]->step(in, one_teach_, learn, one_out_);
    if (!succeeded(s)) return GranularStatus::rejected;  // inputs are checked by the circuit: not reached
    if (s == GranularStatus::grew) status = GranularStatus::grew;
    x_pf[static_cast<Eigen::Index>(n)] = one_out_[0];
  }
  return status;
}

std::string PerJointGranularLayer::save_bytes() const {
  io::detail::BinaryWriter w;
  int count = static_cast<int>(layers_.size());
  w.count("layers", count);
  for (const auto& l : layers_) {
    std::string bytes = l->save_bytes();
    w.scalar("layer", bytes);
  }
  return w.out;
}

void PerJointGranularLayer::load_bytes(const std::string& bytes, const std::string& where) {
  std::vector<std::unique_ptr<GranularLayer>> loaded;
  try {
    io::detail::BinaryReader r(bytes.data(), bytes.size());
    int count = 0;
    r.count("layers", count);
    if (count != static_cast<int>(layers_.size()))
      throw std::runtime_error(
          fmt::format("{}: {} per-joint granular layers stored, this circuit has {}", where, count, layers_.size()));
    for (int n = 0; n < count; ++n) {
      std::string part;
      r.scalar("layer", part);
      loaded.push_back(layers_[static_cast<std::size_t>(n)]->clone());
      loaded.back()->load_bytes(part, fmt::format("{} (granular layer of joint {})", where, n + 1));
    }
    if (r.position() != bytes.size()) throw std::runtime_error(where + ": trailing bytes after the granular layers");
  } catch (const io::detail::FormatError& e) {
    throw std::runtime_error(fmt::format("{}: per-joint granular layers: {}", where, e.what()));
  }
  layers_ = std::move(loaded);
}

void PerJointGranularLayer::reset() {
  for (auto& l : layers_) l->reset();
}

}  // namespace mcnn::cerebellum
