#pragma once
/// @file
/// A random-feature RLS granular layer (docs/model.md §2.3), registered as "rff_rls": F random Fourier
/// features of the D mossy fibres, shared by the N joints' outputs, learned by exact recursive least
/// squares. Settings (`granular: {type: rff_rls, ...}`): every field of RffRlsParameters' table
/// (features, length_scale as a number or one per input, noise, forgetting, calibration, ...), read
/// through that table; the dimensions come from the circuit, and `length_scale_rule` /
/// `likelihood_iterations` (a marginal-likelihood fit, minutes of work in one tick) are refused. What
/// is not given keeps the defaults of RffRlsParameters; length scales not given come from the median
/// rule.

#include "mcnn/cerebellum/circuit_parameters.hpp"
#include "mcnn/cerebellum/granular_layer.hpp"
#include "mcnn/learning/rff_rls.hpp"

namespace mcnn::cerebellum {

/// The registered name of the layer.
inline constexpr const char* kRffRlsGranular = "rff_rls";

/// The RffRls settings of a circuit: D = params.inputs, N = params.joints, and the keys of
/// params.granular_settings. Throws std::invalid_argument naming a bad or unknown setting.
learning::RffRlsParameters rff_rls_parameters(const CircuitParameters& params);

/// x̂_pf = RffRls(mf); learning updates the model with (mf, x_teach) before the prediction.
class RffRlsGranularLayer final : public GranularLayer {
 public:
  explicit RffRlsGranularLayer(const learning::RffRlsParameters& params) : model_(params) {}
  GranularStatus step(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                      bool learn, Eigen::Ref<Eigen::VectorXd> x_pf) noexcept override;
  /// Every joint's output reads all F features.
  int units(int /*joint*/) const override { return model_.parameters().features; }
  std::string_view unit_name() const override { return "features"; }
  std::string_view type() const override { return kRffRlsGranular; }
  std::unique_ptr<GranularLayer> clone() const override { return std::make_unique<RffRlsGranularLayer>(*this); }
  std::string save_bytes() const override { return model_.to_binary(); }
  void load_bytes(const std::string& bytes, const std::string& where) override;
  void reset() override { model_ = learning::RffRls(model_.parameters()); }
  /// The underlying model (read-only).
  const learning::RffRls& model() const { return model_; }

 private:
  learning::RffRls model_;
};

}  // namespace mcnn::cerebellum
