#pragma once
/// @file
/// The granular layer of a circuit (SPEC §5.1): maps the mossy fibres mf ∈ R^D to the parallel-fibre
/// signal x̂_pf ∈ R^N, learning the teaching signal online. An interface, so that users can bring
/// their own regressor; LWPR is the first implementation.

#include "mcnn/learning/lwpr.hpp"

#include <Eigen/Core>

#include <memory>
#include <string>

namespace mcnn::cerebellum {

/// An online regressor used as granular layer. `step` is called once per tick on the control path:
/// implementations must not allocate, lock, do I/O or throw there.
class GranularLayer {
 public:
  virtual ~GranularLayer() = default;
  /// One tick, in the order of SPEC §5.3: if `learn`, update with (mf, teach); then x_pf = prediction(mf).
  /// Inputs have the sizes the circuit validated (D, N, N) and are finite.
  virtual learning::LwprStatus step(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                    const Eigen::Ref<const Eigen::VectorXd>& teach, bool learn,
                                    Eigen::Ref<Eigen::VectorXd> x_pf) noexcept = 0;
  /// Number of "granule cells" (receptive fields) serving joint n.
  virtual int receptive_fields(int joint) const = 0;
  /// A deep copy.
  virtual std::unique_ptr<GranularLayer> clone() const = 0;
  /// The complete learned state as bytes (for saving a circuit), and its inverse. `load_bytes`
  /// throws std::runtime_error naming `where` for bad data and leaves the layer untouched then.
  virtual std::string save_bytes() const = 0;
  virtual void load_bytes(const std::string& bytes, const std::string& where) = 0;
};

/// The granular layer as one LWPR model with D inputs and N outputs.
class LwprGranularLayer final : public GranularLayer {
 public:
  explicit LwprGranularLayer(const learning::LwprParameters& params) : model_(params) {}
  learning::LwprStatus step(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                            bool learn, Eigen::Ref<Eigen::VectorXd> x_pf) noexcept override;
  int receptive_fields(int joint) const override { return model_.num_receptive_fields(joint); }
  std::unique_ptr<GranularLayer> clone() const override { return std::make_unique<LwprGranularLayer>(*this); }
  std::string save_bytes() const override { return model_.to_binary(); }
  void load_bytes(const std::string& bytes, const std::string& where) override;
  /// The underlying model (read-only: e.g. for plots of its receptive fields).
  const learning::Lwpr& model() const { return model_; }

 private:
  learning::Lwpr model_;
};

}  // namespace mcnn::cerebellum
