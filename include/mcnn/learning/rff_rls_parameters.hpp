#pragma once
/// @file
/// Settings of the random-feature RLS regressor (rff_rls.hpp, docs/model.md §2.3): D inputs, N outputs,
/// F random Fourier features of a Gaussian kernel with per-input length scales, ridge and forgetting.
/// What a user leaves at 0 (length scales) is set by the calibration rule of docs/model.md §2.3 from
/// the first `calibration` samples.

#include "mcnn/io/field_table.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace mcnn::learning {

/// How the regularised least-squares solution is tracked (docs/model.md §2.3).
enum class RlsSolver : std::uint8_t {
  cholesky,  ///< square-root form: A = L Lᵀ, a rank-1 Cholesky update per sample (positive definite by construction)
  covariance,  ///< covariance form: P = A⁻¹ by the matrix-inversion lemma on its lower triangle (2–3× faster)
};

/// How the length scales not given are set at the end of calibration (docs/model.md §2.3).
enum class LengthScaleRule : std::uint8_t {
  median,  ///< median_factor × the median distance between the standardised calibration samples (O(B²·D), real-time
           ///< safe)
  marginal_likelihood,  ///< type-II maximum likelihood of an ARD Gaussian process on the calibration samples,
                        ///< from the median rule's values (O(B³) per iteration: seconds to minutes, offline only)
};

/// What predicts while the calibration samples are collected (docs/model.md §2.3).
enum class CalibrationPredictor : std::uint8_t {
  mean,    ///< the running mean of the outputs so far
  linear,  ///< ȳ + Vᵀ(x − x̄), the ridge regression of the samples so far (unit ridge on the slopes, input units,
           ///< intercept free), by rank-1 updates: O(D² + D·N) per sample
};

/// Random-Fourier-feature RLS settings. The feature map, for z = x ⊘ ℓ and Ω ~ N(0, I) (F/2 × D):
///   φ(x) = √(2/F) [cos(Ω z); sin(Ω z)] ∈ R^F,  so that φ(x)ᵀφ(x') → exp(−½‖(x − x') ⊘ ℓ‖²) as F → ∞.
/// The weights minimise Σ_t β^(T−t) ‖ỹ_t − Wᵀφ(x_t)‖² + β^T noise² ‖W‖², ỹ the normalised output.
struct RffRlsParameters {
  int n_in = 1;
  int n_out = 1;
  int features = 500;
  Eigen::VectorXd length_scale;  ///< ℓ per input; 0 entries come from the calibration rule
  double noise = 0.2;
  double forgetting = 1.0;
  int calibration = 500;
  double median_factor = 2.0;
  int seed = 1;
  RlsSolver solver = RlsSolver::covariance;
  LengthScaleRule length_scale_rule = LengthScaleRule::median;
  int likelihood_iterations = 100;
  int likelihood_samples = 300;
  CalibrationPredictor calibration_predictor = CalibrationPredictor::linear;

  static int inputs(const RffRlsParameters& p) { return p.n_in; }

  /// The field table; its order is the order of the binary format.
  static constexpr auto fields() {
    using P = RffRlsParameters;
    using io::field;
    constexpr io::Bounds dims{1.0, 100000.0};
    constexpr io::Bounds feature_count{2.0, 20000.0};
    constexpr io::Bounds unit_lo_open{0.0, 1.0, true, false};
    constexpr io::Bounds seed_range{0.0, 2147483647.0};
    return std::make_tuple(
        field("n_in", &P::n_in, "number of inputs D", "", dims),
        field("n_out", &P::n_out, "number of outputs N; all share the features", "", dims),
        field("features", &P::features, "number F of random features (even: F/2 frequencies, a cos and a sin each)", "",
              feature_count),
        field("noise", &P::noise,
              "noise standard deviation relative to the output scale (ridge λ = noise²); in output units when "
              "calibration is 0",
              "", io::positive),
        field("forgetting", &P::forgetting, "forgetting factor β of the recursive least squares (1: none)", "",
              unit_lo_open),
        field("calibration", &P::calibration,
              "samples collected before learning starts, to set the input and output scales (0: none; then every "
              "length scale must be given and outputs are used as they are)",
              "samples", io::Bounds{0.0, 1000000.0}),
        field("median_factor", &P::median_factor, "calibrated length scales are this factor times the median heuristic",
              "", io::positive),
        field("seed", &P::seed, "seed of the random frequencies", "", seed_range),
        field("solver", &P::solver, "cholesky (rank-1 Cholesky updates) or covariance (inversion lemma)"),
        field("length_scale_rule", &P::length_scale_rule,
              "median (the median heuristic) or marginal_likelihood (ARD Gaussian-process fit on the calibration "
              "samples; minutes of work at the end of calibration, not for control loops)"),
        field("likelihood_iterations", &P::likelihood_iterations,
              "iterations of the marginal-likelihood fit (length_scale_rule: marginal_likelihood)", "",
              io::Bounds{1.0, 100000.0}),
        field("calibration_predictor", &P::calibration_predictor,
              "what predicts during calibration: linear (the default: ridge regression on the inputs, unit ridge on "
              "the slopes in input units, intercept free) or mean (the running mean of the outputs); it does not "
              "change what is learned")
            .since(4),  // binary format version 3 lacks it: such files load as mean
        field("likelihood_samples", &P::likelihood_samples,
              "calibration samples the marginal-likelihood fit uses at most (length_scale_rule: marginal_likelihood): "
              "every ceil(B / M)-th of them, spread over the whole calibration window, at O(M^3) per iteration (0: "
              "all B)",
              "samples", io::Bounds{0.0, 1000000.0})
            .since(5),  // earlier formats lack it: such files load as 0 (all)
        io::sized_field("length_scale", &P::length_scale, &P::inputs,
                        "Gaussian-kernel length scale per input, in input units (a number: every input; 0: from the "
                        "calibration rule)",
                        "", io::non_negative));
  }

  /// Defaults for D = n_in inputs and N = n_out outputs: F = 500, noise 0.2, no forgetting, every length
  /// scale calibrated on 500 samples with median_factor 2, covariance solver (docs/benchmarks.md § Granular
  /// layers measures these choices).
  static RffRlsParameters defaults(int n_in, int n_out);

  /// Throws std::invalid_argument naming the member and the value when a setting is out of range: the
  /// bounds of the table, F even, length_scale with n_in entries, and calibration ≥ 2 unless every
  /// length scale is given.
  void validate() const;
};

}  // namespace mcnn::learning

template <>
struct mcnn::io::EnumNames<mcnn::learning::LengthScaleRule> {
  static constexpr std::array<std::pair<std::string_view, mcnn::learning::LengthScaleRule>, 2> values{
      {{"median", mcnn::learning::LengthScaleRule::median},
       {"marginal_likelihood", mcnn::learning::LengthScaleRule::marginal_likelihood}}};
};

template <>
struct mcnn::io::EnumNames<mcnn::learning::CalibrationPredictor> {
  static constexpr std::array<std::pair<std::string_view, mcnn::learning::CalibrationPredictor>, 2> values{
      {{"mean", mcnn::learning::CalibrationPredictor::mean}, {"linear", mcnn::learning::CalibrationPredictor::linear}}};
};

template <>
struct mcnn::io::EnumNames<mcnn::learning::RlsSolver> {
  static constexpr std::array<std::pair<std::string_view, mcnn::learning::RlsSolver>, 2> values{
      {{"cholesky", mcnn::learning::RlsSolver::cholesky}, {"covariance", mcnn::learning::RlsSolver::covariance}}};
};
