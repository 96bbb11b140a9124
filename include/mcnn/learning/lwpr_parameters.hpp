#pragma once
/// @file
/// Configuration of a Locally Weighted Projection Regression model (the granular layer, SPEC §5.1).
///
/// Names and defaults are those of the reference LWPR library (Klanke, Vijayakumar & Schaal,
/// "A Library for Locally Weighted Projection Regression", JMLR 9:623–626, 2008), so that settings
/// written for it carry over unchanged. The maths they control is in Vijayakumar, D'Souza & Schaal,
/// "Incremental online learning in high dimensions", Neural Computation 17:2602–2634, 2005.

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace mcnn::learning {

/// Weighting kernel of a receptive field, a function of the squared Mahalanobis distance
/// q = (x − c)ᵀ D (x − c) of the (normalised) input x from the field's centre c.
enum class Kernel {
  gaussian,  ///< w = exp(−q / 2)
  bisquare,  ///< w = (1 − q / 4)² for q < 4, else 0
};

/// Immutable configuration of an LWPR model with `n_in` inputs and `n_out` outputs.
///
/// Every member has the reference library's default. Matrices given per input dimension
/// (init_D, init_alpha) are n_in × n_in; vectors (norm_in, norm_out) have one entry per input or
/// output. `validate()` checks all of it and names the offending member.
struct LwprParameters {
  /// Number of input dimensions (≥ 1).
  int n_in = 1;
  /// Number of output dimensions (≥ 1); each output has its own independent set of receptive fields.
  int n_out = 1;

  /// Input scaling: the model works on x_j / norm_in[j] (default 1). Set it to the input's spread.
  Eigen::VectorXd norm_in;
  /// Output scaling: the model learns y_i / norm_out[i] (default 1).
  Eigen::VectorXd norm_out;

  /// Weighting kernel (default Gaussian).
  Kernel kernel = Kernel::gaussian;

  /// Learn only the diagonal of the distance metric D (default true). Off: a full metric
  /// D = MᵀM with M upper triangular (Cholesky factor) is learned.
  bool diag_only = true;
  /// Learn the distance metric by gradient descent on the leave-one-out cost (default true).
  bool update_D = true;
  /// Second-order (incremental delta-bar-delta, IDBD) adaptation of the metric learning rates
  /// (default false).
  bool meta = false;
  /// Learning rate θ of the meta (IDBD) update of log α (default 250).
  double meta_rate = 250.0;
  /// Weight γ of the penalty term (γ / n_in) Σ D_ij² that keeps metrics from shrinking to
  /// single points (default 1e−6).
  double penalty = 1e-6;

  /// Initial distance metric of a new receptive field, symmetric positive definite n_in × n_in
  /// (default 25·I). Use `set_init_D_spherical`, `set_init_D_diagonal` or assign a matrix.
  Eigen::MatrixXd init_D;
  /// Initial learning rates α of the metric parameters, n_in × n_in with positive entries
  /// (default 50 everywhere). Only entries that are parameters of M (diagonal, or upper triangle) are used.
  Eigen::MatrixXd init_alpha;

  /// Activation threshold for creating a receptive field: a sample whose largest activation is
  /// ≤ w_gen becomes the centre of a new field (default 0.1).
  double w_gen = 0.1;
  /// Pruning threshold: when two fields are both activated above w_prune, one of them is removed
  /// (default 1.0, i.e. never).
  double w_prune = 1.0;

  /// Initial forgetting factor λ of a new field or projection (default 0.999).
  double init_lambda = 0.999;
  /// Asymptotic forgetting factor (default 0.99999).
  double final_lambda = 0.99999;
  /// Annealing rate: after every update of a field λ ← τ λ + (1 − τ) final_lambda (default 0.9999).
  double tau_lambda = 0.9999;

  /// Initial value of the sufficient statistic Σ w s² of a new projection, which regularises the
  /// first regression steps (default 1e−10).
  double init_S2 = 1e-10;
  /// A projection direction is added when the leave-one-out error with r projections falls below
  /// add_threshold × the error with r − 1 (default 0.5).
  double add_threshold = 0.5;

  /// What an output predicts where no *trustworthy* field (more than 2·n_in updates) is active.
  /// false (the reference library): 0. true (an mcnn extension): the activation-weighted mean of the
  /// offsets β0 (local output means) of the active untrustworthy fields, so a young model predicts
  /// the local mean instead of 0; 0 only where no field is active at all. Default false.
  bool untrusted_offsets = false;

  /// Receptive fields preallocated per output. Updates allocate nothing while every output has at
  /// most this many fields; beyond it the store grows (a heap allocation, reported by the model).
  int capacity = 64;

  /// Defaults for a model with n_in inputs and n_out outputs.
  static LwprParameters defaults(int n_in, int n_out);

  /// init_D = d·I (d > 0).
  void set_init_D_spherical(double d);
  /// init_D = diag(d) (every d_j > 0, n_in entries).
  void set_init_D_diagonal(const Eigen::VectorXd& d);
  /// init_alpha = a everywhere (a > 0).
  void set_init_alpha(double a);

  /// Throws std::invalid_argument naming the member and the value when any setting is out of
  /// range: dimensions, sizes of the vectors and matrices, init_D symmetric positive definite
  /// (and diagonal when diag_only), positive init_alpha, norm_in and norm_out, 0 < λ's ≤ 1,
  /// 0 ≤ τ ≤ 1, w_gen in (0, 1), w_prune > 0, penalty ≥ 0, init_S2 > 0, add_threshold > 0, capacity ≥ 1,
  /// all finite.
  void validate() const;
};

/// "gaussian" or "bisquare".
std::string to_string(Kernel k);
/// Parses "gaussian" / "bisquare"; throws std::invalid_argument on anything else.
Kernel kernel_from_string(const std::string& name);

}  // namespace mcnn::learning
