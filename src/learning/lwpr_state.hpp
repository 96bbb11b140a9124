#pragma once
// Internal state of an LWPR model (private header: used by lwpr.cpp, the serialisation and tests).
//
// Memory layout: all statistics of one receptive field are one contiguous block of doubles
// (`FieldLayout` gives the offsets), and the blocks of an output's fields are consecutive in one
// buffer. An update touches a handful of neighbouring cache lines per field instead of ~25
// separately allocated arrays; pruning copies the last block over the removed one.

#include "mcnn/learning/lwpr_parameters.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace mcnn::learning {

/// Offsets (in doubles) of the statistics inside a field's block, for n inputs and nm metric parameters.
/// Vectors have n entries (one per projection or per input), matrices n × n column-major with column r
/// belonging to projection r, metric vectors nm entries.
struct FieldLayout {
  int n = 0, nm = 0;
  int n_reg = 0, trustworthy = 1, beta0 = 2, sum_e2 = 3, SSp = 4;  // scalars (n_reg, trustworthy stored as doubles)
  int mean_x, slope, var_x, lambda, sum_w, beta, n_data, SSs2, SSYres, sum_e_cv2, H, r;  // n each
  int U, P, SXresYres, SSXres;                                                           // n × n each
  int alpha, b, h;                                                                       // nm each
  int stride;                                                                            // block size

  FieldLayout() = default;
  FieldLayout(int n_in, int n_metric) : n(n_in), nm(n_metric) {
    int o = 5;
    for (int* v : {&mean_x, &slope, &var_x, &lambda, &sum_w, &beta, &n_data, &SSs2, &SSYres, &sum_e_cv2, &H, &r}) {
      *v = o;
      o += n;
    }
    for (int* m : {&U, &P, &SXresYres, &SSXres}) {
      *m = o;
      o += n * n;
    }
    for (int* v : {&alpha, &b, &h}) {
      *v = o;
      o += nm;
    }
    stride = o;
  }
};

/// Typed access to one field's block (T = double or const double).
template <class T>
struct FieldView {
  T* base;
  const FieldLayout* L;

  int n_reg() const { return static_cast<int>(base[L->n_reg]); }
  bool trustworthy() const { return base[L->trustworthy] != 0.0; }
  T& beta0() const { return base[L->beta0]; }
  T& sum_e2() const { return base[L->sum_e2]; }
  T& SSp() const { return base[L->SSp]; }
  T* mean_x() const { return base + L->mean_x; }
  T* slope() const { return base + L->slope; }
  T* var_x() const { return base + L->var_x; }
  T* lambda() const { return base + L->lambda; }
  T* sum_w() const { return base + L->sum_w; }
  T* beta() const { return base + L->beta; }
  T* n_data() const { return base + L->n_data; }
  T* SSs2() const { return base + L->SSs2; }
  T* SSYres() const { return base + L->SSYres; }
  T* sum_e_cv2() const { return base + L->sum_e_cv2; }
  T* H() const { return base + L->H; }
  T* r() const { return base + L->r; }
  T* U(int col = 0) const { return base + L->U + col * L->n; }
  T* P(int col = 0) const { return base + L->P + col * L->n; }
  T* SXresYres(int col = 0) const { return base + L->SXresYres + col * L->n; }
  T* SSXres(int col = 0) const { return base + L->SSXres + col * L->n; }
  T* alpha() const { return base + L->alpha; }
  T* b() const { return base + L->b; }
  T* h() const { return base + L->h; }
};
using Field = FieldView<double>;
using ConstField = FieldView<const double>;

inline void set_n_reg(const Field& f, int R) { f.base[f.L->n_reg] = R; }
inline void set_trustworthy(const Field& f, bool t) { f.base[f.L->trustworthy] = t ? 1.0 : 0.0; }

/// The receptive fields of one output dimension.
struct OutputFields {
  int count = 0;  ///< fields in use
  std::int64_t n_pruned = 0;
  int slots = 0;                    ///< allocated fields
  int ld = 0;                       ///< distance between dimensions in center / metric_diag: slots + kColumnPad
  std::vector<double> blocks;       ///< slots × stride: per-field statistics
  std::vector<double> center;       ///< n_in × ld, dimension-major (see center_at)
  std::vector<double> metric;       ///< slots × n_metric: M (diag: M_jj; full: rows of the upper triangle)
  std::vector<double> metric_diag;  ///< n_in × ld, dimension-major: D_jj = M_jj² (diagonal metric only)

  /// Padding of each dimension's row in center / metric_diag, in doubles (one cache line). Without it,
  /// a capacity that is a multiple of 512 (4 KiB of doubles; bench/granular_layers.py uses 512) puts one field's n
  /// entries 4 KiB apart, all in the same L1 cache set, where they evict one another in every update.
  static constexpr int kColumnPad = 8;

  // Centres and diagonal metrics are stored dimension by dimension, so that the distance scan over
  // all fields runs over contiguous memory (and vectorises) for each input dimension.
  double& center_at(int k, int j) { return center[static_cast<std::size_t>(j) * ld + k]; }
  double center_at(int k, int j) const { return center[static_cast<std::size_t>(j) * ld + k]; }
  double& diag_at(int k, int j) { return metric_diag[static_cast<std::size_t>(j) * ld + k]; }
  double diag_at(int k, int j) const { return metric_diag[static_cast<std::size_t>(j) * ld + k]; }
};

/// Scratch buffers, allocated once.
struct LwprWorkspace {
  Eigen::VectorXd xn, yn;                               // normalised sample
  Eigen::VectorXd z, dx, xu;                            // n
  Eigen::MatrixXd xres;                                 // n × n, column r = residual input before projection r
  Eigen::VectorXd s, e_cv, ytarget, Ps, Pse, inv_SSs2;  // n
  Eigen::VectorXd dJdM, ddJdMdM, dwdM;                  // n_metric
  Eigen::MatrixXd D;                                    // n × n (full metric)
  Eigen::VectorXd Dz, Mz, sum_dwdx, sum_ydwdx;          // n
  std::vector<char> deriv_ok;                           // n
  std::vector<double> q;                                // one per field slot: squared distances of the current sample
  std::vector<int> active;                              // one per field slot: indices of the activated fields
};

/// Everything a model holds.
struct LwprState {
  LwprParameters params;
  int n_metric = 0;  ///< n_in (diagonal) or n_in (n_in + 1) / 2 (full)
  FieldLayout layout;
  Eigen::MatrixXd init_M;  ///< Cholesky factor of init_D (upper triangular)
  std::vector<OutputFields> outputs;
  std::int64_t n_data = 0;
  std::int64_t capacity_growths = 0;
  std::int64_t field_resets = 0;
  mutable LwprWorkspace ws;

  explicit LwprState(LwprParameters p);

  Field field(OutputFields& of, int k) const {
    return {of.blocks.data() + static_cast<std::size_t>(k) * layout.stride, &layout};
  }
  ConstField field(const OutputFields& of, int k) const {
    return {of.blocks.data() + static_cast<std::size_t>(k) * layout.stride, &layout};
  }
  /// Grows the storage of `of` to `slots` fields (never shrinks).
  void allocate_slots(OutputFields& of, int slots) const;
};

}  // namespace mcnn::learning
