// Type-II maximum likelihood of an ARD Gaussian process (docs/model.md §2.3).
#include "ard_marginal_likelihood.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mcnn::learning::detail {

double ard_negative_log_likelihood(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& Y, const Eigen::VectorXd& theta,
                                   Eigen::VectorXd* gradient) {
  const Eigen::Index D = Z.rows(), B = Z.cols(), N = Y.rows();
  const Eigen::ArrayXd inv_ell2 = (-2.0 * theta.head(D).array()).exp();
  const double sf2 = std::exp(2.0 * theta[D]), sn2 = std::exp(2.0 * theta[D + 1]);
  Eigen::MatrixXd K0(B, B);
  for (Eigen::Index b = 0; b < B; ++b) {
    K0(b, b) = sf2;
    for (Eigen::Index a = b + 1; a < B; ++a) {
      const double q = ((Z.col(a) - Z.col(b)).array().square() * inv_ell2).sum();
      K0(a, b) = K0(b, a) = sf2 * std::exp(-0.5 * q);
    }
  }
  Eigen::MatrixXd K = K0;
  K.diagonal().array() += sn2 + 1e-8;
  const Eigen::LLT<Eigen::MatrixXd> llt(K);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::MatrixXd alpha = llt.solve(Y.transpose());  // B × N
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  const double value = 0.5 * (Y.transpose().array() * alpha.array()).sum() + 0.5 * static_cast<double>(N) * log_det +
                       0.5 * static_cast<double>(N * B) * std::log(2.0 * std::numbers::pi);
  if (!std::isfinite(value)) return std::numeric_limits<double>::infinity();
  if (gradient) {
    Eigen::MatrixXd G = alpha * alpha.transpose();  // α αᵀ − N K⁻¹
    G.noalias() -= static_cast<double>(N) * llt.solve(Eigen::MatrixXd::Identity(B, B));
    gradient->setZero(D + 2);
    Eigen::ArrayXd dq = Eigen::ArrayXd::Zero(D);
    double g_signal = 0.0;
    for (Eigen::Index b = 0; b < B; ++b) {
      g_signal += G(b, b) * K0(b, b);
      for (Eigen::Index a = b + 1; a < B; ++a) {
        const double w = 2.0 * G(a, b) * K0(a, b);  // both triangles
        g_signal += w;
        dq += w * (Z.col(a) - Z.col(b)).array().square();
      }
    }
    // ∂K_ab/∂log ℓ_d = K0_ab (z_ad − z_bd)² / ℓ_d², ∂K/∂log σ_f = 2 K0, ∂K/∂log σ_n = 2 σ_n² I.
    gradient->head(D) = -0.5 * (dq * inv_ell2).matrix();
    (*gradient)[D] = -g_signal;
    (*gradient)[D + 1] = -sn2 * G.trace();
  }
  return value;
}

Eigen::VectorXd fit_ard(const Eigen::MatrixXd& Z, const Eigen::MatrixXd& Y, Eigen::VectorXd theta,
                        const Eigen::Array<bool, Eigen::Dynamic, 1>& free, int iterations) {
  const Eigen::Index P = theta.size();
  Eigen::VectorXd gradient(P), previous_gradient = Eigen::VectorXd::Zero(P), step = Eigen::VectorXd::Constant(P, 0.1);
  Eigen::VectorXd best = theta, previous = theta;
  double best_value = std::numeric_limits<double>::infinity();
  for (int it = 0; it < iterations; ++it) {
    const double value = ard_negative_log_likelihood(Z, Y, theta, &gradient);
    if (!std::isfinite(value)) {  // undo the last step, halve every step
      theta = previous;
      step = (0.5 * step).cwiseMax(1e-6);
      previous_gradient.setZero();
      continue;
    }
    if (value < best_value) {
      best_value = value;
      best = theta;
    }
    previous = theta;
    for (Eigen::Index k = 0; k < P; ++k) {
      if (!free[k]) continue;
      const double agreement = gradient[k] * previous_gradient[k];
      if (agreement > 0.0) {
        step[k] = std::min(1.2 * step[k], 1.0);
      } else if (agreement < 0.0) {
        step[k] = std::max(0.5 * step[k], 1e-6);
        gradient[k] = 0.0;  // iRprop−: no step after a sign change
      }
      if (gradient[k] > 0.0) theta[k] -= step[k];
      if (gradient[k] < 0.0) theta[k] += step[k];
    }
    previous_gradient = gradient;
  }
  return best;
}

}  // namespace mcnn::learning::detail
