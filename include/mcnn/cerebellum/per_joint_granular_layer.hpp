#pragma once
/// @file
/// The per-joint granular layout (docs/model.md §2.4): one granular layer of the circuit's type per
/// joint n, with one output (x̂_pf[n]) and the inputs I_n = {m·N + j : j ∈ [n − k, n + k] ∩ [0, N),
/// m = 0 … D/N − 1} — its own mossy fibres and those of k neighbours on each side. The thesis's
/// "one unit per joint": the cost of a tick grows linearly in N instead of as N².

#include "mcnn/cerebellum/circuit_parameters.hpp"
#include "mcnn/cerebellum/granular_layer.hpp"

#include <memory>
#include <vector>

namespace mcnn::cerebellum {

/// The input indices of joint n's layer (sorted), for N joints, D inputs (a multiple of N) and k
/// neighbours on each side.
std::vector<int> per_joint_inputs(int n, int N, int D, int k);

/// The circuit parameters of joint n's own layer: joints = 1, inputs = |I_n|, the joint's own joint
/// and channel settings; the LWPR settings restricted to I_n (norm_in, init_D and init_alpha
/// sub-blocks, norm_out[n]); an rff_rls length_scale list restricted to I_n.
CircuitParameters per_joint_parameters(const CircuitParameters& params, int n);

/// N layers built by the registry from `per_joint_parameters`. Its type is the inner layers' type.
class PerJointGranularLayer final : public GranularLayer {
 public:
  /// Builds the N layers; std::invalid_argument as make_granular_layer.
  explicit PerJointGranularLayer(const CircuitParameters& params);
  PerJointGranularLayer(const PerJointGranularLayer& other);
  PerJointGranularLayer& operator=(const PerJointGranularLayer&) = delete;

  GranularStatus step(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                      bool learn, Eigen::Ref<Eigen::VectorXd> x_pf) noexcept override;
  int units(int joint) const override { return layers_[static_cast<std::size_t>(joint)]->units(0); }
  std::string_view unit_name() const override { return layers_.front()->unit_name(); }
  std::string_view type() const override { return layers_.front()->type(); }
  std::unique_ptr<GranularLayer> clone() const override { return std::make_unique<PerJointGranularLayer>(*this); }
  /// The N layers' bytes, in joint order.
  std::string save_bytes() const override;
  void load_bytes(const std::string& bytes, const std::string& where) override;
  void reset() override;
  /// Joint n's layer (read-only).
  const GranularLayer& layer(int n) const { return *layers_[static_cast<std::size_t>(n)]; }
  /// Joint n's input indices.
  const std::vector<int>& inputs(int n) const { return inputs_[static_cast<std::size_t>(n)]; }

 private:
  std::vector<std::unique_ptr<GranularLayer>> layers_;
  std::vector<std::vector<int>> inputs_;
  std::vector<Eigen::VectorXd> mf_;  ///< gathered inputs per joint (preallocated)
  Eigen::VectorXd one_teach_, one_out_;
};

}  // namespace mcnn::cerebellum
