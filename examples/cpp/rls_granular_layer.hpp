// A user's own granular layer: linear recursive least squares on [mf; 1], registered as "rls".
// The worked example of docs/extending.md ("A new granular layer"); tests/cerebellum/user_granular_layer_test.cpp
// and examples/cpp/rls_experiment.cpp use it.
//
// Model: x̂_pf[i] = θ_iᵀ φ with φ = [mf; 1]. All outputs share φ, so they share the inverse
// correlation matrix P. One update with forgetting factor λ ∈ (0, 1]:
//   k = P φ / (λ + φᵀ P φ);  θ_i += k (teach_i − θ_iᵀ φ);  P = (P − k φᵀ P) / λ;  P(0) = δ I.
// Everything is preallocated at construction: `step` allocates nothing.
#pragma once

#include <mcnn/cerebellum/granular_layer_registry.hpp>

#include <Eigen/Core>

#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

namespace example {

class RlsGranularLayer final : public mcnn::cerebellum::GranularLayer {
 public:
  /// D inputs, N outputs, forgetting factor λ ∈ (0, 1], initial P = δ I (δ > 0).
  RlsGranularLayer(int inputs, int outputs, double forgetting, double delta)
      : lambda_(forgetting), delta_(delta), outputs_(outputs) {
    if (!(forgetting > 0.0 && forgetting <= 1.0)) throw std::invalid_argument("rls: forgetting must be in (0, 1]");
    if (!(delta > 0.0)) throw std::invalid_argument("rls: delta must be > 0");
    const int m = inputs + 1;
    phi_ = Eigen::VectorXd::Zero(m);
    k_ = Eigen::VectorXd::Zero(m);
    phi_P_ = Eigen::RowVectorXd::Zero(m);
    reset_to(m);
  }

  mcnn::cerebellum::GranularStatus step(const Eigen::Ref<const Eigen::VectorXd>& mf,
                                        const Eigen::Ref<const Eigen::VectorXd>& teach, bool learn,
                                        Eigen::Ref<Eigen::VectorXd> x_pf) noexcept override {
    const Eigen::Index d = mf.size();
    phi_.head(d) = mf;
    phi_[d] = 1.0;
    if (learn) {
      k_.noalias() = P_ * phi_;
      const double denominator = lambda_ + phi_.dot(k_);
      if (!(denominator > 0.0)) return mcnn::cerebellum::GranularStatus::rejected;
      k_ /= denominator;
      for (int i = 0; i < outputs_; ++i) {
        const double error = teach[i] - theta_.row(i).dot(phi_);
        theta_.row(i) += error * k_.transpose();
      }
      phi_P_.noalias() = phi_.transpose() * P_;
      P_.noalias() -= k_ * phi_P_;
      P_ /= lambda_;
    }
    x_pf.noalias() = theta_ * phi_;
    return mcnn::cerebellum::GranularStatus::ok;
  }

  int units(int) const override { return static_cast<int>(phi_.size()); }  // one weight per regressor entry
  std::string_view unit_name() const override { return "features"; }
  std::string_view type() const override { return "rls"; }
  std::unique_ptr<mcnn::cerebellum::GranularLayer> clone() const override {
    return std::make_unique<RlsGranularLayer>(*this);
  }
  std::string save_bytes() const override {
    std::string bytes(sizeof(double) * static_cast<std::size_t>(P_.size() + theta_.size()), '\0');
    std::memcpy(bytes.data(), P_.data(), sizeof(double) * static_cast<std::size_t>(P_.size()));
    std::memcpy(bytes.data() + sizeof(double) * static_cast<std::size_t>(P_.size()), theta_.data(),
                sizeof(double) * static_cast<std::size_t>(theta_.size()));
    return bytes;
  }
  void load_bytes(const std::string& bytes, const std::string& where) override {
    if (bytes.size() != sizeof(double) * static_cast<std::size_t>(P_.size() + theta_.size())) {
      throw std::runtime_error(where + ": the rls layer's state has the wrong size");
    }
    std::memcpy(P_.data(), bytes.data(), sizeof(double) * static_cast<std::size_t>(P_.size()));
    std::memcpy(theta_.data(), bytes.data() + sizeof(double) * static_cast<std::size_t>(P_.size()),
                sizeof(double) * static_cast<std::size_t>(theta_.size()));
  }
  void reset() override { reset_to(static_cast<int>(phi_.size())); }

  /// The learned weights θ (N × (D + 1)).
  const Eigen::MatrixXd& weights() const { return theta_; }

  /// Registers the layer as "rls" with the settings `forgetting` (default 0.999) and `delta` (100).
  static void register_once() {
    if (mcnn::cerebellum::granular_layer_registered("rls")) return;
    mcnn::cerebellum::register_granular_layer(
        "rls", "linear recursive least squares on [mf; 1] (settings: forgetting, delta)",
        [](const mcnn::cerebellum::CircuitParameters& p) {
          mcnn::cerebellum::check_granular_settings(p, {"forgetting", "delta"});
          return std::make_unique<RlsGranularLayer>(p.inputs, p.joints,
                                                    mcnn::cerebellum::granular_setting(p, "forgetting", 0.999),
                                                    mcnn::cerebellum::granular_setting(p, "delta", 100.0));
        });
  }

 private:
  void reset_to(int m) {
    P_ = delta_ * Eigen::MatrixXd::Identity(m, m);
    theta_ = Eigen::MatrixXd::Zero(outputs_, m);
  }

  double lambda_, delta_;
  int outputs_;
  Eigen::MatrixXd P_, theta_;
  Eigen::VectorXd phi_, k_;
  Eigen::RowVectorXd phi_P_;
};

}  // namespace example
