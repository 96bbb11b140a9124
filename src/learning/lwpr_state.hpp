#pragma once
// Internal state of an LWPR model (private header: used by lwpr.cpp, the serialisation and tests).

#include "mcnn/learning/lwpr_parameters.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mcnn::learning {

/// Statistics of one receptive field (one local PLS model), sized for the maximum of n_in projections.
/// Column r of U, P, SXresYres, SSXres belongs to projection r. Centre and metric live in
/// `OutputFields` (structure of arrays, scanned on every call).
struct ReceptiveField {
  int n_reg = 0;                 ///< projections in use R (1 ≤ R ≤ n_in)
  bool trustworthy = false;      ///< n_data[0] > 2 n_in
  double beta0 = 0.0;            ///< weighted mean of y
  double sum_e2 = 0.0;           ///< Σ λ w e² (fitted error)
  double SSp = 0.0;              ///< Σ λ w² s²/SS (degrees-of-freedom correction of the confidence)
  Eigen::VectorXd mean_x, var_x; ///< weighted input mean and variance
  Eigen::VectorXd slope;         ///< effective linear slope of the prediction (R' projections)
  Eigen::MatrixXd U, P, SXresYres, SSXres;                          // n × n
  Eigen::VectorXd beta, SSs2, SSYres, sum_w, sum_e_cv2, n_data, lambda, H, r;  // n
  Eigen::VectorXd alpha, b, h;   ///< metric learning rates, their logs, IDBD traces (one per metric parameter)

  void allocate(int n_in, int n_metric);
};

/// The receptive fields of one output dimension.
struct OutputFields {
  int count = 0;                     ///< fields in use
  std::int64_t n_pruned = 0;
  std::vector<ReceptiveField> fields;  ///< allocated slots (size = capacity)
  std::vector<double> center;          ///< slots × n_in
  std::vector<double> metric;          ///< slots × n_metric: M (diag: M_jj; full: rows of the upper triangle)
  std::vector<double> metric_diag;     ///< slots × n_in: D_jj = M_jj² (diagonal metric only)

  int slots() const { return static_cast<int>(fields.size()); }
};

/// Scratch buffers, allocated once.
struct LwprWorkspace {
  Eigen::VectorXd xn, yn;        // normalised sample
  Eigen::VectorXd z, dx, xu;     // n
  Eigen::MatrixXd xres;          // n × n, column r = residual input before projection r
  Eigen::VectorXd s, e_cv, ytarget, Ps, Pse;  // n
  Eigen::VectorXd dJdM, ddJdMdM, dwdM; // n_metric
  Eigen::MatrixXd D;             // n × n (full metric)
  Eigen::VectorXd Dz, Mz, sum_dwdx, sum_ydwdx;  // n
  std::vector<char> deriv_ok;    // n
};

/// Everything a model holds.
struct LwprState {
  LwprParameters params;
  int n_metric = 0;                  ///< n_in (diagonal) or n_in (n_in + 1) / 2 (full)
  Eigen::MatrixXd init_M;            ///< Cholesky factor of init_D (upper triangular)
  std::vector<OutputFields> outputs;
  std::int64_t n_data = 0;
  Eigen::VectorXd mean_x, var_x;     ///< running statistics of the normalised inputs
  std::int64_t capacity_growths = 0;
  std::int64_t field_resets = 0;
  mutable LwprWorkspace ws;

  explicit LwprState(LwprParameters p);
};

}  // namespace mcnn::learning
