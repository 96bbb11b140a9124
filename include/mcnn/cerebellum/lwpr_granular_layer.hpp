#pragma once
/// @file
/// The thesis's granular layer: one LWPR model with D inputs and N outputs (docs/model.md §1–2),
/// registered as "lwpr".

#include "mcnn/cerebellum/granular_layer.hpp"
#include "mcnn/learning/lwpr.hpp"

namespace mcnn::cerebellum {

/// x̂_pf = LWPR(mf); learning updates the model with (mf, x_teach) before the prediction.
class LwprGranularLayer final : public GranularLayer {
 public:
  explicit LwprGranularLayer(const learning::LwprParameters& params) : model_(params) {}
  GranularStatus step(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                      bool learn, Eigen::Ref<Eigen::VectorXd> x_pf) noexcept override;
  int units(int joint) const override { return model_.num_receptive_fields(joint); }
  std::string_view unit_name() const override { return "receptive_fields"; }
  std::string_view type() const override { return "lwpr"; }
  std::unique_ptr<GranularLayer> clone() const override { return std::make_unique<LwprGranularLayer>(*this); }
  std::string save_bytes() const override { return model_.to_binary(); }
  void load_bytes(const std::string& bytes, const std::string& where) override;
  void reset() override { model_ = learning::Lwpr(model_.parameters()); }
  /// The underlying model (read-only: e.g. for plots of its receptive fields).
  const learning::Lwpr& model() const { return model_; }

 private:
  learning::Lwpr model_;
};

}  // namespace mcnn::cerebellum
