#pragma once
/// @file
/// Random-Fourier-feature recursive least squares (docs/model.md §2.3), after I-SSGP (Gijsberts &
/// Metta 2013), written for mcnn: a sparse-spectrum approximation of Gaussian-process regression
/// with a Gaussian kernel, learned online at a constant cost per sample.
///
///   φ(x) = √(2/F) [cos(Ω_ℓ x); sin(Ω_ℓ x)],  Ω_ℓ = Ω diag(1/ℓ),  Ω ~ N(0, 1) seeded (F/2 × D)
///   ŷ(x) = μ + σ ⊙ (Wᵀ φ(x)),   W = A⁻¹ b,
///   A ← β A + φφᵀ,  b ← β b + φ ỹᵀ,  ỹ = (y − μ) ⊘ σ,  A₀ = noise² I,  b₀ = 0.
/// All N outputs share φ and A. The weight update W ← W + (A⁻¹φ)(ỹ − Wᵀφ)ᵀ is exact; A is kept as
/// its Cholesky factor (a rank-1 update per sample) or as P = A⁻¹ (the inversion lemma).
///
/// Calibration (when `RffRlsParameters::calibration` B > 0): the first B samples are stored, and
/// predictions are the ridge regression ŷ = ȳ + Vᵀ(x − x̄), V = (S + I)⁻¹ S_xy, S and S_xy the scatter
/// matrices of the samples so far (the intercept is not penalised, the slopes by a unit ridge in input
/// units), kept exactly by rank-1 updates, or with `calibration_predictor: mean` their running mean ȳ
/// (either serves the predictions only, and changes nothing of what is learned). At the
/// B-th sample, the input spreads s_d, the output means μ and spreads σ are taken from them; every
/// length scale left at 0 becomes ℓ_d = median_factor · median_{i<j} ‖(x_i − x_j) ⊘ s‖ · s_d (the
/// median heuristic on standardised inputs); with `length_scale_rule: marginal_likelihood` these
/// values are then refined by type-II maximum likelihood of an ARD Gaussian process on the stored
/// samples (docs/model.md §2.3). The stored samples are then learned one per later update, on top of
/// the new sample, so that no update does more than two samples' work.
///
/// Real-time contract: `update` and `predict` allocate nothing, take no lock, do no I/O and do not
/// throw; the work per call is O(F·D + F² + F·N) (a calibration update is O(D² + D·N), and the last
/// one adds O(B²·D), or, with the marginal-likelihood rule, allocates and adds O(iterations · B'³), B' =
/// min(B, likelihood_samples):
/// that rule is for offline learning). Invalid input is rejected with a status and leaves the model
/// untouched. Not safe to use from two threads at once.

#include "mcnn/learning/lwpr_status.hpp"
#include "mcnn/learning/rff_rls_parameters.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace mcnn::learning {

/// A random-feature RLS model: immutable `RffRlsParameters` plus preallocated mutable state.
class RffRls {
 public:
  /// Builds an untrained model (draws Ω from `params.seed`, allocates everything). Throws
  /// std::invalid_argument when `params.validate()` fails.
  explicit RffRls(RffRlsParameters params);

  /// The configuration in use.
  const RffRlsParameters& parameters() const noexcept { return params_; }
  int n_in() const noexcept { return params_.n_in; }
  int n_out() const noexcept { return params_.n_out; }
  /// Whether the calibration is complete (always true when calibration = 0).
  bool calibrated() const noexcept { return calibrated_; }
  /// The length scales in use (the calibrated ones once calibrated(); before, the given ones, 0 = unset).
  const Eigen::VectorXd& length_scale() const noexcept { return length_scale_; }
  /// The rule whose values length_scale() holds once calibrated: `parameters().length_scale_rule`, except
  /// median when the marginal-likelihood fit could not run (memory for its B × B matrices ran out).
  /// Before calibration, and when calibration = 0, the rule asked for.
  LengthScaleRule length_scale_rule_applied() const noexcept {
    return likelihood_fit_failed_ ? LengthScaleRule::median : params_.length_scale_rule;
  }
  /// Output means μ and spreads σ in use (0 and 1 when calibration = 0).
  const Eigen::VectorXd& output_mean() const noexcept { return y_mean_; }
  const Eigen::VectorXd& output_scale() const noexcept { return y_scale_; }
  /// Samples learned (into W) so far, and samples given to `update`.
  std::int64_t samples_learned() const noexcept { return learned_; }
  std::int64_t updates() const noexcept { return updates_; }

  /// Learns the sample (x, y): stores it while calibrating, else the exact RLS step (plus one stored
  /// sample while any is left). Sizes must be n_in and n_out, values finite.
  LwprStatus update(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y) noexcept;
  /// ŷ(x) into `y` (n_out entries).
  LwprStatus predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const noexcept;

  /// The feature vector φ(x) (F entries) of a calibrated model; for tests and analysis. Not real-time.
  Eigen::VectorXd features(const Eigen::VectorXd& x) const;
  /// The learned weights W (F × N) and the regularised Gram matrix A = β-weighted Σ φφᵀ + β^T noise² I.
  const Eigen::MatrixXd& weights() const noexcept { return W_; }
  Eigen::MatrixXd gram() const;

  /// Bytes allocated by the model's state (matrices and buffers), an upper bound of what it holds.
  std::size_t allocated_bytes() const noexcept;

  /// The versioned, checksummed binary format (exact: a loaded model continues bit for bit).
  std::string to_binary() const;
  /// Parses `to_binary` bytes; std::runtime_error naming `where` for bad data.
  static RffRls from_binary(const std::string& bytes, const std::string& where);
  /// Writes `to_binary()` atomically; std::runtime_error naming the file.
  void save(const std::string& path) const;
  /// Reads a file written by `save`; std::runtime_error naming the file.
  static RffRls load(const std::string& path);

 private:
  template <class A, class M>
  friend void describe_rff_state(A& a, M& m);
  void compute_features(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& phi) const noexcept;
  void learn(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y) noexcept;
  void finish_calibration() noexcept;
  void learn_linear(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y) noexcept;

  RffRlsParameters params_;
  Eigen::MatrixXd omega_;    ///< Ω (F/2 × D), unscaled standard normal draws
  Eigen::MatrixXd omega_l_;  ///< Ω diag(1/ℓ), set once calibrated
  Eigen::MatrixXd factor_;   ///< Cholesky factor L of A (lower), or P = A⁻¹ (its lower triangle is used)
  Eigen::MatrixXd W_;        ///< weights, F × N
  Eigen::VectorXd length_scale_, y_mean_, y_scale_;
  Eigen::MatrixXd cal_x_, cal_y_;   ///< calibration samples, D × B and N × B
  Eigen::VectorXd pair_distances_;  ///< scratch of the median heuristic
  // The linear calibration predictor (empty when unused): x̄ (D), P = (S + I)⁻¹ (D × D, lower
  // triangle), V = P S_xy (D × N), and scratch: δ = x − x̄ (of update and of the const predict) and
  // the gain.
  Eigen::VectorXd linear_x_mean_;
  Eigen::MatrixXd linear_P_, linear_V_;
  mutable Eigen::VectorXd linear_delta_;
  Eigen::VectorXd linear_gain_;
  int cal_count_ = 0, replayed_ = 0;
  bool calibrated_ = false;
  bool likelihood_fit_failed_ = false;  ///< the marginal-likelihood rule fell back to the median rule's values
  std::int64_t learned_ = 0, updates_ = 0;
  // Scratch (mutable: predict is const).
  mutable Eigen::VectorXd phi_, angle_;
  Eigen::VectorXd gain_, v_, ytil_, spread_;
};

}  // namespace mcnn::learning
