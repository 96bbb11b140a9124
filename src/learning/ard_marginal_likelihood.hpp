#pragma once
// Type-II maximum likelihood of a Gaussian process with an ARD squared-exponential kernel, for
// rff_rls's `length_scale_rule: marginal_likelihood` (docs/model.md §2.3). Set-up code: it allocates
// B × B matrices and costs O(B³) per iteration, so it never runs inside a control tick.

#include <Eigen/Core>

namespace mcnn::learning::detail {

/// The GP's hyper-parameters in log form: θ = [log ℓ_1 … log ℓ_D, log σ_f, log σ_n].
/// −log p(Y | Z, θ) = ½ Σ_j y_jᵀ K⁻¹ y_j + (N/2) log |K| + (N B / 2) log 2π, with
/// K_ab = σ_f² exp(−½ Σ_d (z_ad − z_bd)² / ℓ_d²) + (σ_n² + 10⁻⁸) δ_ab, for the D × B inputs Z and
/// the N × B outputs Y (column b a sample; y_j the j-th output over the samples). Returns +∞ when
/// K is not positive definite in floating point. With `gradient` (D + 2 entries) also the gradient in θ:
/// ∂/∂θ_k = −½ tr((α αᵀ − N K⁻¹) ∂K/∂θ_k), α = K⁻¹ Yᵀ.
double ard_negative_log_likelihood(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& Y, const Eigen::VectorXd& theta,
                                   Eigen::VectorXd* gradient);

/// Minimises ard_negative_log_likelihood from θ₀ by iRprop− (sign-based steps per coordinate,
/// ×1.2 while the gradient's sign holds, ×0.5 and no step when it flips; steps in [10⁻⁶, 1], first
/// 0.1), for `iterations` gradient evaluations; coordinates with `free[k]` false stay at θ₀. A step
/// to a non-positive-definite K is undone and every step halved. Returns the best θ seen.
Eigen::VectorXd fit_ard(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& Y, Eigen::VectorXd theta,
                        const Eigen::Array<bool, Eigen::Dynamic, 1>& free, int iterations);

}  // namespace mcnn::learning::detail
