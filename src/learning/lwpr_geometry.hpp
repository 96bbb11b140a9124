#pragma once
// LWPR's geometry, shared by the update and the prediction (private header): kernels, distances,
// traces, the local model's slope, the compile-time input dimensions and input checks.
// docs/model.md §1.

#include "lwpr_state.hpp"
#include "mcnn/learning/lwpr_status.hpp"

#include <Eigen/Core>

#include <cmath>
#include <type_traits>

namespace mcnn::learning::detail {

/// Start of row r of a packed upper-triangular n × n matrix (row r holds columns r..n−1).
inline int packed_row(int r, int n) { return r * n - r * (r - 1) / 2; }

struct KernelValue {
  double w = 0.0;        // activation
  double dwdq = 0.0;     // ∂w/∂q
  double ddwdqdq = 0.0;  // ∂²w/∂q²
};

inline KernelValue kernel_value(Kernel kernel, double q) {
  KernelValue v;
  if (kernel == Kernel::gaussian) {
    v.w = std::exp(-0.5 * q);
    v.dwdq = -0.5 * v.w;
    v.ddwdqdq = 0.25 * v.w;
  } else {
    const double a = 1.0 - 0.25 * q;
    if (a > 0.0) {
      v.w = a * a;
      v.dwdq = -0.5 * a;
      v.ddwdqdq = 0.125;
    }
  }
  return v;
}

/// Largest q for which w(q) can exceed `threshold` (with a hair of margin: the exact test on w follows).
inline double q_limit(Kernel kernel, double threshold) {
  if (!(threshold > 0.0)) return std::numeric_limits<double>::infinity();
  if (threshold >= 1.0) return -1.0;  // w ≤ 1 never exceeds it
  const double q = kernel == Kernel::gaussian ? -2.0 * std::log(threshold) : 4.0 * (1.0 - std::sqrt(threshold));
  return q * (1.0 + 1e-9) + 1e-12;
}

/// Input dimension as a compile-time constant when N > 0 (the hot loops then unroll), else at run time.
template <int N>
constexpr int dim(int runtime_n) {
  if constexpr (N > 0) {
    return N;
  } else {
    return runtime_n;
  }
}

/// Dimensions up to which sums over the inputs run in index order (see sum_terms).
constexpr int kSequentialSumDimensions = 8;

/// init + Σ_{j<n} term(j). For n ≤ kSequentialSumDimensions the terms are added in index order, bit
/// for bit the plain loop. Beyond, they are added in four interleaved partial sums, s_i = Σ term(4m+i),
/// returned as (init + s_0 + s_1) + (s_2 + s_3) — a different rounding, the same maths: a long sum in
/// one accumulator is a chain of dependent additions whose latency, not the arithmetic, bounds the
/// high-dimensional update (docs/benchmarks.md, "mcnn's LWPR against the reference library").
template <int N, class Term>
inline double sum_terms(int n_runtime, double init, Term&& term) {
  const int n = dim<N>(n_runtime);
  if (n <= kSequentialSumDimensions) {
    double s = init;
    for (int j = 0; j < n; ++j) s += term(j);
    return s;
  }
  double s0 = init, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  int j = 0;
  for (; j + 4 <= n; j += 4) {
    s0 += term(j);
    s1 += term(j + 1);
    s2 += term(j + 2);
    s3 += term(j + 3);
  }
  for (; j < n; ++j) s0 += term(j);
  return (s0 + s1) + (s2 + s3);
}

/// Σ_{j<n} a_j b_j, summed as sum_terms does.
template <int N>
inline double dot(const double* a, const double* b, int n_runtime) {
  return sum_terms<N>(n_runtime, 0.0, [a, b](int j) { return a[j] * b[j]; });
}

/// The fixed activation threshold of the reference algorithm for updating a field.
constexpr double kUpdateActivation = 0.001;

/// q = (x − c)ᵀ D (x − c) of field k.
template <int N>
inline double squared_distance(const LwprState& st, const OutputFields& of, int k, const double* xn) {
  const int n = dim<N>(st.params.n_in);
  double q = 0.0;
  if (st.params.diag_only) {
    for (int j = 0; j < n; ++j) {
      const double z = xn[j] - of.center_at(k, j);
      q += of.diag_at(k, j) * z * z;
    }
  } else {
    const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
    for (int r = 0; r < n; ++r) {
      const double* row = m + packed_row(r, n);
      double mz = 0.0;
      for (int l = r; l < n; ++l) mz += row[l - r] * (xn[l] - of.center_at(k, l));
      q += mz * mz;
    }
  }
  return q;
}

/// q_k for every field k of `of` into q[0..count). For a diagonal metric the loops run over the
/// fields for one dimension at a time (contiguous memory, vectorisable, no branches).
template <int N>
void all_squared_distances(const LwprState& st, const OutputFields& of, const double* xn, double* q) {
  const int count = of.count;
  if (!st.params.diag_only) {
    for (int k = 0; k < count; ++k) q[k] = squared_distance<N>(st, of, k, xn);
    return;
  }
  const int n = dim<N>(st.params.n_in);
  for (int k = 0; k < count; ++k) q[k] = 0.0;
  for (int j = 0; j < n; ++j) {
    const double* c = of.center.data() + static_cast<std::size_t>(j) * of.ld;
    const double* d = of.metric_diag.data() + static_cast<std::size_t>(j) * of.ld;
    const double x = xn[j];
    for (int k = 0; k < count; ++k) {
      const double z = x - c[k];
      q[k] += d[k] * z * z;
    }
  }
}

/// Trace of D of field k (= Σ M_ij², since D = MᵀM).
inline double metric_trace(const LwprState& st, const OutputFields& of, int k) {
  const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
  double t = 0.0;
  for (int i = 0; i < st.n_metric; ++i) t += m[i] * m[i];
  return t;
}

/// Number of projections used for prediction: the last one only once it has seen > 2 n_in samples.
inline int prediction_projections(const ConstField& f, int n_in) {
  const int R = f.n_reg();
  return (R == 1 || f.n_data()[R - 1] > 2.0 * n_in) ? R : R - 1;
}

/// slope = a with ŷ_k − β0 = aᵀ(x − x̄): backward recursion a ← a + (β_r − aᵀp_r) u_r over r = R'−1 … 0.
template <int N>
void refresh_slope(const Field& f, int n_runtime) {
  const int n = dim<N>(n_runtime);
  const int Rp = prediction_projections(ConstField{f.base, f.L}, n);
  double* a = f.slope();
  for (int j = 0; j < n; ++j) a[j] = 0.0;
  for (int r = Rp - 1; r >= 0; --r) {
    const double* u = f.U(r);
    const double* pr = f.P(r);
    const double ap = dot<N>(a, pr, n);
    const double coef = f.beta()[r] - ap;
    for (int j = 0; j < n; ++j) a[j] += coef * u[j];
  }
}

/// ŷ_k(x) = β0 + slopeᵀ(x − x̄) of field f at the normalised input xn (the local model's prediction).
template <int N>
inline double local_prediction(const ConstField& f, const double* xn, int n_runtime) {
  const double* slope = f.slope();
  const double* mean_x = f.mean_x();
  return sum_terms<N>(n_runtime, f.beta0(), [=](int j) { return slope[j] * (xn[j] - mean_x[j]); });
}

/// Calls f(std::integral_constant<int, N>) with N = n for the dimensions that get unrolled code, else N = 0.
template <class F>
decltype(auto) with_dimension(int n, F&& f) {
  switch (n) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 5:
      return f(std::integral_constant<int, 5>{});
    case 6:
      return f(std::integral_constant<int, 6>{});
    case 7:
      return f(std::integral_constant<int, 7>{});
    case 8:
      return f(std::integral_constant<int, 8>{});
    case 12:
      return f(std::integral_constant<int, 12>{});
    case 14:
      return f(std::integral_constant<int, 14>{});
    case 21:
      return f(std::integral_constant<int, 21>{});
    default:
      return f(std::integral_constant<int, 0>{});
  }
}

inline bool all_finite(const Eigen::Ref<const Eigen::VectorXd>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

inline LwprStatus normalise_input(const LwprState& st, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != st.params.n_in) return LwprStatus::wrong_input_size;
  if (!all_finite(x)) return LwprStatus::non_finite_input;
  st.ws.xn = x.cwiseQuotient(st.params.norm_in);
  return LwprStatus::ok;
}

}  // namespace mcnn::learning::detail
