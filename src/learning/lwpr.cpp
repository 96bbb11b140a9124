#include "mcnn/learning/lwpr.hpp"

#include "lwpr_state.hpp"

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace mcnn::learning {

const char* describe(LwprStatus s) noexcept {
  switch (s) {
    case LwprStatus::ok:
      return "ok";
    case LwprStatus::capacity_grown:
      return "ok (receptive-field store grew beyond its preallocated capacity)";
    case LwprStatus::wrong_input_size:
      return "input vector has the wrong number of entries";
    case LwprStatus::wrong_output_size:
      return "output vector has the wrong number of entries";
    case LwprStatus::non_finite_input:
      return "input vector contains NaN or Inf";
    case LwprStatus::non_finite_output:
      return "output vector contains NaN or Inf";
  }
  return "unknown status";
}

// ---------------------------------------------------------------------------------------------
// State construction

namespace {

/// Start of row r of a packed upper-triangular n × n matrix (row r holds columns r..n−1).
inline int packed_row(int r, int n) { return r * n - r * (r - 1) / 2; }

}  // namespace

LwprState::LwprState(LwprParameters p) : params(std::move(p)) {
  params.validate();
  const int n = params.n_in;
  n_metric = params.diag_only ? n : n * (n + 1) / 2;
  // Upper-triangular factor M with MᵀM = init_D.
  init_M = params.init_D.llt().matrixU();
  outputs.resize(static_cast<std::size_t>(params.n_out));
  layout = FieldLayout(n, n_metric);
  for (auto& of : outputs) allocate_slots(of, params.capacity);
  ws.xn = Eigen::VectorXd::Zero(n);
  ws.yn = Eigen::VectorXd::Zero(params.n_out);
  for (Eigen::VectorXd* v : {&ws.z, &ws.dx, &ws.xu, &ws.s, &ws.e_cv, &ws.ytarget, &ws.Ps, &ws.Pse, &ws.inv_SSs2, &ws.Dz,
                             &ws.Mz, &ws.sum_dwdx, &ws.sum_ydwdx}) {
    *v = Eigen::VectorXd::Zero(n);
  }
  ws.xres = Eigen::MatrixXd::Zero(n, n);
  ws.D = Eigen::MatrixXd::Zero(n, n);
  ws.dJdM = Eigen::VectorXd::Zero(n_metric);
  ws.ddJdMdM = Eigen::VectorXd::Zero(n_metric);
  ws.dwdM = Eigen::VectorXd::Zero(n_metric);
  ws.deriv_ok.assign(static_cast<std::size_t>(n), 0);
}

void LwprState::allocate_slots(OutputFields& of, int slots) const {
  if (slots <= of.slots) return;
  const auto sz = static_cast<std::size_t>(slots);
  of.blocks.resize(sz * static_cast<std::size_t>(layout.stride), 0.0);
  of.metric.resize(sz * static_cast<std::size_t>(n_metric), 0.0);
  // Dimension-major arrays: move each dimension's row to its new place.
  const auto relayout = [&](std::vector<double>& v) {
    std::vector<double> grown(sz * static_cast<std::size_t>(params.n_in), 0.0);
    for (int j = 0; j < params.n_in; ++j) {
      for (int k = 0; k < of.slots; ++k) {
        grown[static_cast<std::size_t>(j) * sz + k] = v[static_cast<std::size_t>(j) * of.slots + k];
      }
    }
    v.swap(grown);
  };
  relayout(of.center);
  relayout(of.metric_diag);
  of.slots = slots;
  if (ws.q.size() < sz) {
    ws.q.resize(sz);
    ws.active.resize(sz);
  }
}

// ---------------------------------------------------------------------------------------------
// Kernel and distance

namespace {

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
    const double* c = of.center.data() + static_cast<std::size_t>(j) * of.slots;
    const double* d = of.metric_diag.data() + static_cast<std::size_t>(j) * of.slots;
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
    double ap = 0.0;
    for (int j = 0; j < n; ++j) ap += a[j] * pr[j];
    const double coef = f.beta()[r] - ap;
    for (int j = 0; j < n; ++j) a[j] += coef * u[j];
  }
}

/// Puts projection r of field f in its initial state (unit direction e_r, empty statistics).
void init_projection(const Field& f, int r, const LwprParameters& p) {
  const int n = f.L->n;
  for (double* col : {f.U(r), f.P(r), f.SXresYres(r), f.SSXres(r)}) {
    for (int j = 0; j < n; ++j) col[j] = 0.0;
  }
  f.U(r)[r] = 1.0;
  f.P(r)[r] = 1.0;
  f.beta()[r] = 0.0;
  f.SSs2()[r] = p.init_S2;
  f.SSYres()[r] = 0.0;
  f.sum_w()[r] = 1e-10;
  f.sum_e_cv2()[r] = 0.0;
  f.n_data()[r] = 0.0;
  f.lambda()[r] = p.init_lambda;
  f.H()[r] = 0.0;
  f.r()[r] = 0.0;
}

/// Initialises slot k as a new field centred at xn, either fresh (template_k < 0: init_D,
/// init_alpha, β0 = y) or copying metric, rates, projection count and β0 of field template_k.
void init_field(LwprState& st, OutputFields& of, int k, const double* xn, double yn, int template_k) {
  const LwprParameters& p = st.params;
  const int n = p.n_in;
  const int nm = st.n_metric;
  const Field f = st.field(of, k);
  double* m = of.metric.data() + static_cast<std::size_t>(k) * nm;
  // Everything starts at zero; then the non-zero initial values.
  std::fill(f.base, f.base + st.layout.stride, 0.0);
  if (template_k >= 0) {
    const ConstField t = st.field(static_cast<const OutputFields&>(of), template_k);
    const double* mt = of.metric.data() + static_cast<std::size_t>(template_k) * nm;
    for (int i = 0; i < nm; ++i) {
      m[i] = mt[i];
      f.alpha()[i] = t.alpha()[i];
    }
    set_n_reg(f, t.n_reg());
    f.beta0() = t.beta0();
  } else {
    if (p.diag_only) {
      for (int j = 0; j < n; ++j) {
        m[j] = st.init_M(j, j);
        f.alpha()[j] = p.init_alpha(j, j);
      }
    } else {
      for (int r = 0; r < n; ++r) {
        for (int l = r; l < n; ++l) {
          m[packed_row(r, n) + l - r] = st.init_M(r, l);
          f.alpha()[packed_row(r, n) + l - r] = p.init_alpha(r, l);
        }
      }
    }
    set_n_reg(f, n > 1 ? 2 : 1);
    f.beta0() = yn;
  }
  if (p.diag_only) {
    for (int j = 0; j < n; ++j) of.diag_at(k, j) = m[j] * m[j];
  }
  for (int j = 0; j < n; ++j) of.center_at(k, j) = xn[j];
  for (int r = 0; r < n; ++r) init_projection(f, r, p);
  for (int r = 0; r < f.n_reg(); ++r) f.n_data()[r] = 1e-10;
  for (int i = 0; i < nm; ++i) f.b()[i] = std::log(f.alpha()[i] + 1e-10);
  set_trustworthy(f, false);
}

/// Gradient step (and optional IDBD step) on the metric of field k; see the file comment of lwpr.hpp.
/// `s` holds the projections of the current sample with the updated PLS model.
template <int N>
void update_metric(LwprState& st, OutputFields& of, int k, const double* xn, const KernelValue& kv, double e_cv,
                   double e, const double* s, const double* inv_SSs2) {
  const LwprParameters& p = st.params;
  LwprWorkspace& ws = st.ws;
  const Field f = st.field(of, k);
  const int n = dim<N>(p.n_in);
  const int R = f.n_reg();
  const double w = kv.w;
  const double* n_data = f.n_data();
  const double* lambda = f.lambda();
  const double* sum_e_cv2 = f.sum_e_cv2();
  double* H = f.H();
  double* rr = f.r();
  constexpr int kLocal = N > 0 ? N + 1 : 1;  // one spare entry: the compiler cannot see that R ≤ N
  std::array<double, kLocal> Ps_l, Pse_l, dx_l, dJdM_l;
  std::array<char, kLocal> ok_l{};
  double* Ps = N > 0 ? Ps_l.data() : ws.Ps.data();
  double* Pse = N > 0 ? Pse_l.data() : ws.Pse.data();
  char* ok = N > 0 ? ok_l.data() : ws.deriv_ok.data();

  for (int r = 0; r < R; ++r) ok[r] = n_data[r] * (1.0 - lambda[0]) > 0.1;
  if (!ok[0]) return;

  double h = 0.0;
  for (int r = 0; r < R; ++r) {
    if (ok[r]) {
      Ps[r] = s[r] * inv_SSs2[r];
      Pse[r] = e * Ps[r];
      h += s[r] * Ps[r];
    } else {
      Ps[r] = 0.0;
      Pse[r] = 0.0;
    }
  }
  h *= w;
  const double W = f.sum_w()[0];
  const double inv_W = 1.0 / W;
  double E;
  if (R == 1) {
    E = sum_e_cv2[0];
  } else {
    E = n_data[R - 1] > 2.0 * n ? sum_e_cv2[R - 1] : sum_e_cv2[R - 2];
  }
  // Transient multiplier: damps metric learning while the fitted error is still small relative to E.
  double tm = f.sum_e2() / (E + 1e-10);
  tm *= tm;
  tm *= tm;
  tm = std::min(tm, 1.0);

  const double e2 = e * e;
  const double e_cv2 = e_cv * e_cv;
  double dJ1dw = -E * inv_W + e_cv2;
  for (int r = 0; r < R; ++r) dJ1dw -= 2.0 * Pse[r] * H[r] + 2.0 * Ps[r] * Ps[r] * rr[r];
  dJ1dw *= inv_W;
  const double wW = w * inv_W;
  const double pen = 2.0 * p.penalty / n;

  double ddJ1dwdw = 0.0;
  if (p.meta) {
    double sPse = 0.0;
    for (int r = 0; r < R; ++r) sPse += s[r] * Pse[r];
    ddJ1dwdw = 2.0 * (e2 * h / w - e_cv2 * inv_W) + E * inv_W * inv_W;
    for (int r = 0; r < R; ++r) ddJ1dwdw += 4.0 * (Pse[r] * inv_W + Ps[r] * sPse) * H[r];
    ddJ1dwdw *= inv_W;
  }

  double* dx = N > 0 ? dx_l.data() : ws.dx.data();
  for (int j = 0; j < n; ++j) dx[j] = xn[j] - of.center_at(k, j);
  double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
  double* dJdM = (N > 0 && p.diag_only) ? dJdM_l.data() : ws.dJdM.data();
  double* ddJdMdM = ws.ddJdMdM.data();

  // dJ/dM (and ∂²J/∂M² for meta) for every metric parameter.
  if (p.diag_only) {
    for (int j = 0; j < n; ++j) {
      const double dj = of.diag_at(k, j);
      const double a = 2.0 * m[j];
      const double dx2 = dx[j] * dx[j];
      const double dqdM = dx2 * a;
      const double dwdM = dqdM * kv.dwdq;
      dJdM[j] = wW * pen * dj * a + dwdM * dJ1dw;
      if (p.meta) {
        const double ddwdMdM = kv.ddwdqdq * dqdM * dqdM + 2.0 * kv.dwdq * dx2;
        const double ddJ2 = pen * (2.0 * dj + a * a);
        ddJdMdM[j] = wW * ddJ2 + ddwdMdM * dJ1dw + dwdM * dwdM * ddJ1dwdw;
      }
    }
  } else {
    // D = MᵀM (before this step) and M·dx.
    for (int i = 0; i < n; ++i) {
      for (int l = i; l < n; ++l) {
        double sum = 0.0;
        for (int r = 0; r <= i; ++r) sum += m[packed_row(r, n) + i - r] * m[packed_row(r, n) + l - r];
        ws.D(i, l) = sum;
        ws.D(l, i) = sum;
      }
    }
    for (int r = 0; r < n; ++r) {
      double mz = 0.0;
      for (int l = r; l < n; ++l) mz += m[packed_row(r, n) + l - r] * dx[l];
      ws.Mz[r] = mz;
    }
    for (int r = 0; r < n; ++r) {
      const double* row = m + packed_row(r, n);
      double row_sq = 0.0;
      for (int i = r; i < n; ++i) row_sq += row[i - r] * row[i - r];
      for (int l = r; l < n; ++l) {
        const int idx = packed_row(r, n) + l - r;
        double MD = 0.0;
        for (int i = r; i < n; ++i) MD += row[i - r] * ws.D(i, l);
        const double dqdM = 2.0 * dx[l] * ws.Mz[r];
        const double dwdM = dqdM * kv.dwdq;
        dJdM[idx] = wW * 2.0 * pen * MD + dwdM * dJ1dw;
        if (p.meta) {
          const double ddwdMdM = kv.ddwdqdq * dqdM * dqdM + 2.0 * kv.dwdq * dx[l] * dx[l];
          const double ddJ2 = 2.0 * pen * (ws.D(l, l) + row_sq + row[l - r] * row[l - r]);
          ddJdMdM[idx] = wW * ddJ2 + ddwdMdM * dJ1dw + dwdM * dwdM * ddJ1dwdw;
        }
      }
    }
  }

  double maxM = 0.0;
  for (int i = 0; i < st.n_metric; ++i) maxM = std::max(maxM, std::abs(m[i]));

  double* alpha = f.alpha();
  double* b = f.b();
  double* hh = f.h();
  for (int i = 0; i < st.n_metric; ++i) {
    const double g = dJdM[i];
    if (p.meta) {
      // Incremental delta-bar-delta (Sutton 1992) on log α, with the reference's safety limits.
      const double aux = std::clamp(p.meta_rate * tm * g * hh[i], -0.1, 0.1);
      b[i] = std::clamp(b[i] - aux, -10.0, 10.0);
      alpha[i] = std::exp(b[i]);
      // The trace decays by 1 − α ∂²J/∂M²; where the cost is locally concave (∂²J/∂M² < 0) that factor
      // exceeds 1 and the trace would grow exponentially until it overflows. The reference library
      // clamps it below at 0 only; we clamp it to [0, 1].
      const double decay = std::clamp(1.0 - alpha[i] * ddJdMdM[i] * tm, 0.0, 1.0);
      hh[i] = hh[i] * decay - alpha[i] * tm * g;
    }
    const double step = alpha[i] * tm * g;
    if (std::abs(step) > 0.1 * maxM) {
      alpha[i] *= 0.5;  // too large a step: skip it and halve this rate
    } else {
      m[i] -= step;
    }
  }
  if (p.diag_only) {
    for (int j = 0; j < n; ++j) of.diag_at(k, j) = m[j] * m[j];
  }

  // Memory traces of the leave-one-out derivative.
  if (h < 1.0) {
    const double inv1h = 1.0 / (1.0 - h);
    for (int r = 0; r < R; ++r) {
      if (!ok[r]) continue;
      H[r] = lambda[r] * H[r] + w * inv1h * s[r] * e_cv * tm;
      rr[r] = lambda[r] * rr[r] + w * w * e_cv2 * inv1h * s[r] * s[r] * tm;
    }
  }
}

/// Adds projection R when the leave-one-out error with R projections is below add_threshold × that with R−1.
void maybe_add_projection(const LwprParameters& p, const Field& f) {
  const int R = f.n_reg();
  if (R >= p.n_in) return;
  const double mse_R = f.sum_e_cv2()[R - 1] / f.sum_w()[R - 1] + 1e-10;
  const double mse_R1 = f.sum_e_cv2()[R - 2] / f.sum_w()[R - 2] + 1e-10;
  const double nd = f.n_data()[R - 1];
  if (mse_R < p.add_threshold * mse_R1 && nd > 0.99 * f.n_data()[0] && nd * (1.0 - f.lambda()[R - 1]) > 0.5) {
    init_projection(f, R, p);
    set_n_reg(f, R + 1);
    f.SSp() = 0.0;
  }
}

/// 0 if what predictions, confidences and the scan read of field f (β0, slope, metric, leave-one-out
/// error, SSp) is finite, NaN otherwise (x·0 is NaN exactly when x is NaN or ±Inf). A non-finite
/// intermediate anywhere else in an update reaches these within that update or the next one.
template <int N>
double field_nonfinite_marker(const ConstField& f, const double* metric, int n_metric) {
  const int n = dim<N>(f.L->n);
  const int R = f.n_reg();
  double acc0 = (f.beta0() + f.SSp()) * 0.0, acc1 = f.sum_e_cv2()[R - 1] * 0.0;
  for (int j = 0; j < n; ++j) acc0 += f.slope()[j] * 0.0;
  for (int i = 0; i < n_metric; ++i) acc1 += metric[i] * 0.0;
  return acc0 + acc1;
}

/// One update of field k with activation kv: means, PLS regression, metric, projections, forgetting.
template <int N>
void update_field(LwprState& st, OutputFields& of, int k, const double* xn, double yn, const KernelValue& kv) {
  const LwprParameters& p = st.params;
  LwprWorkspace& ws = st.ws;
  const Field f = st.field(of, k);
  const int n = dim<N>(p.n_in);
  const double w = kv.w;
  // Per-sample scratch: local arrays when the dimension is known at compile time (the compiler can
  // keep them in registers), else the preallocated workspace.
  constexpr int kLocal = N > 0 ? N + 1 : 1;  // one spare entry: the compiler cannot see that R ≤ N
  std::array<double, kLocal> z_l, s_l, e_cv_l, ytarget_l, inv_ss_l, xu_l;
  std::array<double, kLocal * kLocal> xres_l;
  double* z = N > 0 ? z_l.data() : ws.z.data();
  double* mean_x = f.mean_x();
  double* var_x = f.var_x();
  double* lam = f.lambda();
  double* sum_w = f.sum_w();
  double* beta = f.beta();
  double* SSs2 = f.SSs2();
  double* SSYres = f.SSYres();
  double* s = N > 0 ? s_l.data() : ws.s.data();
  double* e_cv = N > 0 ? e_cv_l.data() : ws.e_cv.data();
  double* ytarget = N > 0 ? ytarget_l.data() : ws.ytarget.data();
  double* inv_SSs2 = N > 0 ? inv_ss_l.data() : ws.inv_SSs2.data();

  // Weighted means (with the forgetting of the first projection).
  const double swl = sum_w[0] * lam[0];
  const double inv = 1.0 / (swl + w);
  for (int j = 0; j < n; ++j) {
    const double mx = (swl * mean_x[j] + w * xn[j]) * inv;
    mean_x[j] = mx;
    const double d = xn[j] - mx;
    z[j] = d;
    var_x[j] = (swl * var_x[j] + w * d * d) * inv;
  }
  f.beta0() = (swl * f.beta0() + w * yn) * inv;
  const double ymz = yn - f.beta0();

  // Projections with the current directions, and the leave-one-out errors of 1..R projections.
  const int R = f.n_reg();
  double* xres = N > 0 ? xres_l.data() : ws.xres.data();
  for (int j = 0; j < n; ++j) xres[j] = z[j];
  for (int r = 0; r < R; ++r) {
    const double* u = f.U(r);
    const double* xr = xres + r * n;
    double sr = 0.0;
    for (int j = 0; j < n; ++j) sr += u[j] * xr[j];
    s[r] = sr;
    if (r + 1 < R) {
      const double* pr = f.P(r);
      double* xnext = xres + (r + 1) * n;
      for (int j = 0; j < n; ++j) xnext[j] = xr[j] - sr * pr[j];
    }
  }
  double yacc = 0.0;
  for (int r = 0; r < R; ++r) {
    yacc += beta[r] * s[r];
    e_cv[r] = ymz - yacc;
    sum_w[r] = sum_w[r] * lam[r] + w;
  }
  ytarget[0] = ymz;
  for (int r = 0; r + 1 < R; ++r) ytarget[r + 1] = e_cv[r];

  // Incremental PLS statistics.
  double ws2_SSs2 = 0.0;
  for (int r = 0; r < R; ++r) {
    const double lambda = lam[r];
    const double lambda_slow = 0.9 + 0.1 * lambda;  // directions forget ten times slower
    const double* xr = xres + r * n;
    double* sxy = f.SXresYres(r);
    double* ssx = f.SSXres(r);
    double* u = f.U(r);
    double* pr = f.P(r);
    const double wy = w * ytarget[r];
    const double wsr = w * s[r];
    double norm2 = 0.0;
    for (int j = 0; j < n; ++j) {
      const double v = lambda_slow * sxy[j] + wy * xr[j];
      sxy[j] = v;
      norm2 += v * v;
      ssx[j] = lambda * ssx[j] + wsr * xr[j];
    }
    if (norm2 > 1e-24) {
      const double inv_norm = 1.0 / std::sqrt(norm2);
      for (int j = 0; j < n; ++j) u[j] = sxy[j] * inv_norm;
    }
    SSs2[r] = std::max(lambda * SSs2[r] + s[r] * wsr, 1e-300);
    SSYres[r] = lambda * SSYres[r] + ytarget[r] * wsr;
    const double inv_ss = 1.0 / SSs2[r];
    inv_SSs2[r] = inv_ss;
    beta[r] = SSYres[r] * inv_ss;
    for (int j = 0; j < n; ++j) pr[j] = ssx[j] * inv_ss;
    ws2_SSs2 += wsr * wsr * inv_ss;
  }
  f.SSp() = lam[R - 1] * f.SSp() + ws2_SSs2;

  // Projections with the updated model, and the fitted error.
  double* xu = N > 0 ? xu_l.data() : ws.xu.data();
  for (int j = 0; j < n; ++j) xu[j] = z[j];
  for (int r = 0; r < R; ++r) {
    const double* u = f.U(r);
    double sr = 0.0;
    for (int j = 0; j < n; ++j) sr += u[j] * xu[j];
    s[r] = sr;
    if (r + 1 < R) {
      const double* pr = f.P(r);
      for (int j = 0; j < n; ++j) xu[j] -= sr * pr[j];
    }
  }
  double* n_data = f.n_data();
  const int Rp = (R == 1 || n_data[R - 1] > 2.0 * n) ? R : R - 1;
  double ypred = 0.0;
  for (int r = 0; r < Rp; ++r) ypred += beta[r] * s[r];
  const double e_cv_R = e_cv[Rp - 1];
  const double e = ymz - ypred;
  if (n_data[0] * (1.0 - lam[0]) > 0.1) {
    f.sum_e2() = f.sum_e2() * lam[R - 1] + w * e * e;
    double* sum_e_cv2 = f.sum_e_cv2();
    for (int r = 0; r < R; ++r) sum_e_cv2[r] = sum_e_cv2[r] * lam[r] + w * e_cv[r] * e_cv[r];
  }
  if (n_data[0] > 2.0 * n) set_trustworthy(f, true);

  if (p.update_D) update_metric<N>(st, of, k, xn, kv, e_cv_R, e, s, inv_SSs2);
  maybe_add_projection(p, f);

  for (int r = 0; r < f.n_reg(); ++r) {
    n_data[r] = n_data[r] * lam[r] + 1.0;
    lam[r] = p.tau_lambda * lam[r] + p.final_lambda * (1.0 - p.tau_lambda);
  }
  refresh_slope<N>(f, n);
}

/// Re-initialises every field among `fields` whose statistics became non-finite (only reachable with
/// inputs near the limits of double): the field starts afresh at its centre.
template <int N>
void repair_fields(LwprState& st, OutputFields& of, const int* fields, int count, double yn) {
  const int n = st.params.n_in;
  for (int a = 0; a < count; ++a) {
    const int k = fields[a];
    const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
    if (field_nonfinite_marker<N>(st.field(static_cast<const OutputFields&>(of), k), m, st.n_metric) == 0.0) continue;
    for (int j = 0; j < n; ++j) st.ws.dx[j] = of.center_at(k, j);
    init_field(st, of, k, st.ws.dx.data(), yn, -1);
    ++st.field_resets;
  }
}

/// Makes room for one more field in `of`; returns true if that needed an allocation.
bool ensure_room(LwprState& st, OutputFields& of) {
  if (of.count < of.slots) return false;
  st.allocate_slots(of, std::max(1, 2 * of.slots));
  ++st.capacity_growths;
  return true;
}

void remove_field(LwprState& st, OutputFields& of, int k) {
  const int last = of.count - 1;
  const auto copy_row = [&](std::vector<double>& v, int width) {
    std::copy_n(v.begin() + static_cast<std::ptrdiff_t>(last) * width, width,
                v.begin() + static_cast<std::ptrdiff_t>(k) * width);
  };
  if (k != last) {
    copy_row(of.blocks, st.layout.stride);
    copy_row(of.metric, st.n_metric);
    for (int j = 0; j < st.params.n_in; ++j) {
      of.center_at(k, j) = of.center_at(last, j);
      of.diag_at(k, j) = of.diag_at(last, j);
    }
  }
  --of.count;
  ++of.n_pruned;
}

/// One update of the fields of one output with the normalised sample (xn, yn). Returns true if the store grew.
template <int N>
bool update_output(LwprState& st, OutputFields& of, const double* xn, double yn) {
  const LwprParameters& p = st.params;
  const double q_active = q_limit(p.kernel, kUpdateActivation);
  // Pass 1 (no unpredictable branches): all distances, the two nearest fields (w decreases with q;
  // a new running minimum is rare, so those branches predict well), and the indices of the fields
  // the sample activates, compacted branch-free.
  double* q_all = st.ws.q.data();
  int* active = st.ws.active.data();
  int n_active = 0;
  double q_max = std::numeric_limits<double>::infinity(), q_sec = q_max;
  int i_max = -1, i_sec = -1;
  all_squared_distances<N>(st, of, xn, q_all);
  for (int k = 0; k < of.count; ++k) {
    const double q = q_all[k];
    active[n_active] = k;
    n_active += q < q_active ? 1 : 0;
    if (q < q_sec) {
      if (q < q_max) {
        q_sec = q_max;
        i_sec = i_max;
        q_max = q;
        i_max = k;
      } else {
        q_sec = q;
        i_sec = k;
      }
    }
  }
  // Pass 2: update the activated fields in index order (each update touches only its own field).
  double w_max = i_max >= 0 ? -1.0 : 0.0, w_sec = i_sec >= 0 ? -1.0 : 0.0;  // < 0: not computed yet
  double nonfinite = 0.0;  // becomes NaN if any updated field went non-finite
  for (int a = 0; a < n_active; ++a) {
    const int k = active[a];
    const KernelValue kv = kernel_value(p.kernel, q_all[k]);
    if (k == i_max) w_max = kv.w;
    if (k == i_sec) w_sec = kv.w;
    if (kv.w > kUpdateActivation) {
      update_field<N>(st, of, k, xn, yn, kv);
      nonfinite += field_nonfinite_marker<N>(st.field(static_cast<const OutputFields&>(of), k),
                                             of.metric.data() + static_cast<std::size_t>(k) * st.n_metric, st.n_metric);
    }
  }
  if (!(nonfinite == 0.0)) repair_fields<N>(st, of, active, n_active, yn);
  if (w_max < 0.0) w_max = kernel_value(p.kernel, q_max).w;
  if (w_sec < 0.0) w_sec = kernel_value(p.kernel, q_sec).w;

  if (w_max <= p.w_gen) {
    const bool grew = ensure_room(st, of);
    const int template_k = (i_max >= 0 && w_max > 0.1 * p.w_gen && st.field(of, i_max).trustworthy()) ? i_max : -1;
    init_field(st, of, of.count, xn, yn, template_k);
    ++of.count;
    return grew;
  }
  if (w_sec > p.w_prune) {
    // Prune the narrower field (larger trace of D), as the reference documentation specifies.
    const int victim = metric_trace(st, of, i_max) > metric_trace(st, of, i_sec) ? i_max : i_sec;
    remove_field(st, of, victim);
  }
  return false;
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
    default:
      return f(std::integral_constant<int, 0>{});
  }
}

/// Computes q_k for all fields into ws.q and writes the indices of those with q_k < q_lim, in
/// increasing order, to ws.active (branch-free compaction); returns their number.
template <int N>
int fields_within(const LwprState& st, const OutputFields& of, const double* xn, double q_lim) {
  double* q_all = st.ws.q.data();
  int* near = st.ws.active.data();
  all_squared_distances<N>(st, of, xn, q_all);
  int n_near = 0;
  for (int k = 0; k < of.count; ++k) {
    near[n_near] = k;
    n_near += q_all[k] < q_lim ? 1 : 0;
  }
  return n_near;
}

/// Calls f(k, field, kernel value) for every trustworthy field k of `of` with w > cutoff, in index order.
template <class F>
void for_each_trusted_field(const LwprState& st, const OutputFields& of, const double* xn, double cutoff, double q_lim,
                            F&& f) {
  const int n_near = fields_within<0>(st, of, xn, q_lim);
  for (int a = 0; a < n_near; ++a) {
    const int k = st.ws.active[static_cast<std::size_t>(a)];
    const ConstField field = st.field(of, k);
    if (!field.trustworthy()) continue;
    const KernelValue kv = kernel_value(st.params.kernel, st.ws.q[static_cast<std::size_t>(k)]);
    if (kv.w > cutoff) f(k, field, kv);
  }
}

/// ŷ of one output (normalised units): Σ w ŷ_k / Σ w over trustworthy fields with w > cutoff; where
/// there is none, 0 or (untrusted_offsets) the w-weighted mean of the active fields' offsets β0.
template <int N>
double predict_output(const LwprState& st, const OutputFields& of, const double* xn, double cutoff, double q_lim) {
  const int n = dim<N>(st.params.n_in);
  const double* q_all = st.ws.q.data();
  const int* near = st.ws.active.data();
  const int n_near = fields_within<N>(st, of, xn, q_lim);
  double sum_w = 0.0, sum_wy = 0.0, sum_w_untrusted = 0.0, sum_wb_untrusted = 0.0;
  for (int a = 0; a < n_near; ++a) {
    const int k = near[a];
    const double q = q_all[k];
    const ConstField f = st.field(of, k);
    const double w = kernel_value(st.params.kernel, q).w;
    if (!(w > cutoff)) continue;
    if (!f.trustworthy()) {
      sum_w_untrusted += w;
      sum_wb_untrusted += w * f.beta0();
      continue;
    }
    double yk = f.beta0();
    const double* slope = f.slope();
    const double* mean_x = f.mean_x();
    for (int j = 0; j < n; ++j) yk += slope[j] * (xn[j] - mean_x[j]);
    sum_w += w;
    sum_wy += w * yk;
  }
  if (sum_w > 0.0) return sum_wy / sum_w;
  if (st.params.untrusted_offsets && sum_w_untrusted > 0.0) return sum_wb_untrusted / sum_w_untrusted;
  return 0.0;
}

bool all_finite(const Eigen::Ref<const Eigen::VectorXd>& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

LwprStatus normalise_input(const LwprState& st, const Eigen::Ref<const Eigen::VectorXd>& x) {
  if (x.size() != st.params.n_in) return LwprStatus::wrong_input_size;
  if (!all_finite(x)) return LwprStatus::non_finite_input;
  st.ws.xn = x.cwiseQuotient(st.params.norm_in);
  return LwprStatus::ok;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Lwpr

Lwpr::Lwpr(LwprParameters params) : state_(std::make_unique<LwprState>(std::move(params))) {}
Lwpr::Lwpr(std::unique_ptr<LwprState> state) : state_(std::move(state)) {}
Lwpr::~Lwpr() = default;
Lwpr::Lwpr(const Lwpr& other) : state_(std::make_unique<LwprState>(*other.state_)) {}
Lwpr& Lwpr::operator=(const Lwpr& other) {
  if (this != &other) state_ = std::make_unique<LwprState>(*other.state_);
  return *this;
}
Lwpr::Lwpr(Lwpr&& other) noexcept = default;
Lwpr& Lwpr::operator=(Lwpr&& other) noexcept = default;

Lwpr lwpr_from_state(std::unique_ptr<LwprState> state) { return Lwpr(std::move(state)); }

const LwprParameters& Lwpr::parameters() const noexcept { return state_->params; }
int Lwpr::n_in() const noexcept { return state_->params.n_in; }
int Lwpr::n_out() const noexcept { return state_->params.n_out; }
std::int64_t Lwpr::n_data() const noexcept { return state_->n_data; }
std::int64_t Lwpr::capacity_growths() const noexcept { return state_->capacity_growths; }
std::int64_t Lwpr::field_resets() const noexcept { return state_->field_resets; }

int Lwpr::num_receptive_fields(int out) const {
  if (out < 0 || out >= n_out())
    throw std::out_of_range(fmt::format("output index {} out of range [0, {})", out, n_out()));
  return state_->outputs[static_cast<std::size_t>(out)].count;
}

std::int64_t Lwpr::num_pruned(int out) const {
  if (out < 0 || out >= n_out())
    throw std::out_of_range(fmt::format("output index {} out of range [0, {})", out, n_out()));
  return state_->outputs[static_cast<std::size_t>(out)].n_pruned;
}

LwprStatus Lwpr::update(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  LwprState& st = *state_;
  if (x.size() != st.params.n_in) return LwprStatus::wrong_input_size;
  if (y.size() != st.params.n_out) return LwprStatus::wrong_output_size;
  if (!all_finite(x)) return LwprStatus::non_finite_input;
  if (!all_finite(y)) return LwprStatus::non_finite_output;
  LwprWorkspace& ws = st.ws;
  ws.xn = x.cwiseQuotient(st.params.norm_in);
  ws.yn = y.cwiseQuotient(st.params.norm_out);

  ++st.n_data;

  bool grew = false;
  with_dimension(st.params.n_in, [&](auto N) {
    for (int i = 0; i < st.params.n_out; ++i) {
      grew |= update_output<N.value>(st, st.outputs[static_cast<std::size_t>(i)], ws.xn.data(), ws.yn[i]);
    }
  });
  return grew ? LwprStatus::capacity_grown : LwprStatus::ok;
}

LwprStatus Lwpr::predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                         double cutoff) const noexcept {
  const LwprState& st = *state_;
  if (y.size() != st.params.n_out) return LwprStatus::wrong_output_size;
  if (const LwprStatus s = normalise_input(st, x); s != LwprStatus::ok) return s;
  const double* xn = st.ws.xn.data();
  const double q_lim = q_limit(st.params.kernel, cutoff);
  with_dimension(st.params.n_in, [&](auto N) {
    for (int i = 0; i < st.params.n_out; ++i) {
      y[i] = predict_output<N.value>(st, st.outputs[static_cast<std::size_t>(i)], xn, cutoff, q_lim) *
             st.params.norm_out[i];
    }
  });
  return LwprStatus::ok;
}

LwprStatus Lwpr::predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                         Eigen::Ref<Eigen::VectorXd> max_w, double cutoff) const noexcept {
  const LwprState& st = *state_;
  if (max_w.size() != st.params.n_out) return LwprStatus::wrong_output_size;
  if (const LwprStatus s = predict(x, y, cutoff); s != LwprStatus::ok) return s;
  const double* xn = st.ws.xn.data();
  for (int i = 0; i < st.params.n_out; ++i) {
    const OutputFields& of = st.outputs[static_cast<std::size_t>(i)];
    double q_min = std::numeric_limits<double>::infinity();
    all_squared_distances<0>(st, of, xn, st.ws.q.data());
    for (int k = 0; k < of.count; ++k) q_min = std::min(q_min, st.ws.q[static_cast<std::size_t>(k)]);
    max_w[i] = of.count > 0 ? kernel_value(st.params.kernel, q_min).w : 0.0;
  }
  return LwprStatus::ok;
}

LwprStatus Lwpr::predict_with_confidence(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                                         Eigen::Ref<Eigen::VectorXd> sigma, double cutoff) const noexcept {
  const LwprState& st = *state_;
  if (y.size() != st.params.n_out || sigma.size() != st.params.n_out) return LwprStatus::wrong_output_size;
  if (const LwprStatus s = normalise_input(st, x); s != LwprStatus::ok) return s;
  LwprWorkspace& ws = st.ws;
  const double* xn = ws.xn.data();
  const int n = st.params.n_in;
  const double q_lim = q_limit(st.params.kernel, cutoff);
  for (int i = 0; i < st.params.n_out; ++i) {
    const OutputFields& of = st.outputs[static_cast<std::size_t>(i)];
    double sum_w = 0.0, sum_wy = 0.0, sum_wyy = 0.0, sum_conf = 0.0;
    for_each_trusted_field(st, of, xn, cutoff, q_lim, [&](int, const ConstField& f, const KernelValue& kv) {
      const double w = kv.w;
      const int Rp = prediction_projections(f, n);
      double* xu = ws.xu.data();
      for (int j = 0; j < n; ++j) xu[j] = xn[j] - f.mean_x()[j];
      double yk = f.beta0(), s_ss = 0.0;
      for (int r = 0; r < Rp; ++r) {
        const double* u = f.U(r);
        double s = 0.0;
        for (int j = 0; j < n; ++j) s += u[j] * xu[j];
        if (r + 1 < Rp) {
          const double* pr = f.P(r);
          for (int j = 0; j < n; ++j) xu[j] -= s * pr[j];
        }
        yk += f.beta()[r] * s;
        s_ss += s * s / f.SSs2()[r];
      }
      const double dof = std::max(f.sum_w()[Rp - 1] - f.SSp(), 1e-10);
      const double sigma2 = f.sum_e_cv2()[Rp - 1] / dof * (1.0 + w * s_ss);
      sum_w += w;
      sum_wy += w * yk;
      sum_wyy += w * yk * yk;
      sum_conf += w * sigma2;
    });
    const double scale = st.params.norm_out[i];
    if (sum_w > 0.0) {
      const double yhat = sum_wy / sum_w;
      y[i] = yhat * scale;
      sigma[i] = std::sqrt(std::abs(sum_conf + sum_wyy - sum_wy * yhat)) / sum_w * scale;
    } else {
      y[i] = predict_output<0>(st, of, xn, cutoff, q_lim) * scale;  // 0, or the untrusted-offset fallback
      sigma[i] = std::numeric_limits<double>::infinity();
    }
  }
  return LwprStatus::ok;
}

LwprStatus Lwpr::predict_with_jacobian(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                                       Eigen::Ref<Eigen::MatrixXd> jacobian, double cutoff) const noexcept {
  const LwprState& st = *state_;
  const int n = st.params.n_in;
  if (y.size() != st.params.n_out || jacobian.rows() != st.params.n_out || jacobian.cols() != n) {
    return LwprStatus::wrong_output_size;
  }
  if (const LwprStatus s = normalise_input(st, x); s != LwprStatus::ok) return s;
  LwprWorkspace& ws = st.ws;
  const double* xn = ws.xn.data();
  const double q_lim = q_limit(st.params.kernel, cutoff);
  for (int i = 0; i < st.params.n_out; ++i) {
    const OutputFields& of = st.outputs[static_cast<std::size_t>(i)];
    double sum_w = 0.0, sum_wy = 0.0;
    ws.sum_dwdx.setZero();
    ws.sum_ydwdx.setZero();
    for_each_trusted_field(st, of, xn, cutoff, q_lim, [&](int k, const ConstField& f, const KernelValue& kv) {
      // D (x − c): ∂q/∂x = 2 D (x − c).
      if (st.params.diag_only) {
        for (int j = 0; j < n; ++j) ws.Dz[j] = of.diag_at(k, j) * (xn[j] - of.center_at(k, j));
      } else {
        const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
        for (int r = 0; r < n; ++r) {
          double mz = 0.0;
          for (int l = r; l < n; ++l) mz += m[packed_row(r, n) + l - r] * (xn[l] - of.center_at(k, l));
          ws.Mz[r] = mz;
        }
        for (int l = 0; l < n; ++l) {
          double dz = 0.0;
          for (int r = 0; r <= l; ++r) dz += m[packed_row(r, n) + l - r] * ws.Mz[r];
          ws.Dz[l] = dz;
        }
      }
      double yk = f.beta0();
      for (int j = 0; j < n; ++j) yk += f.slope()[j] * (xn[j] - f.mean_x()[j]);
      const double g = 2.0 * kv.dwdq;
      sum_w += kv.w;
      sum_wy += kv.w * yk;
      ws.sum_dwdx += g * ws.Dz;
      ws.sum_ydwdx += (yk * g) * ws.Dz + kv.w * Eigen::Map<const Eigen::VectorXd>(f.slope(), n);
    });
    const double scale = st.params.norm_out[i];
    if (sum_w > 0.0) {
      const double yhat = sum_wy / sum_w;
      y[i] = yhat * scale;
      for (int j = 0; j < n; ++j) {
        jacobian(i, j) = (ws.sum_ydwdx[j] - yhat * ws.sum_dwdx[j]) / sum_w * scale / st.params.norm_in[j];
      }
    } else {
      y[i] = predict_output<0>(st, of, xn, cutoff, q_lim) * scale;  // 0, or the untrusted-offset fallback
      jacobian.row(i).setZero();
    }
  }
  return LwprStatus::ok;
}

ReceptiveFieldSummary Lwpr::receptive_field(int out, int k) const {
  const LwprState& st = *state_;
  const int count = num_receptive_fields(out);
  if (k < 0 || k >= count) throw std::out_of_range(fmt::format("receptive field {} out of range [0, {})", k, count));
  const OutputFields& of = st.outputs[static_cast<std::size_t>(out)];
  const ConstField f = st.field(of, k);
  const int n = st.params.n_in;
  const Eigen::VectorXd& ni = st.params.norm_in;
  const double no = st.params.norm_out[out];
  ReceptiveFieldSummary s;
  s.center.resize(n);
  for (int j = 0; j < n; ++j) s.center[j] = of.center_at(k, j) * ni[j];
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
  for (int r = 0; r < n; ++r) {
    if (st.params.diag_only) {
      M(r, r) = m[r];
    } else {
      for (int l = r; l < n; ++l) M(r, l) = m[packed_row(r, n) + l - r];
    }
  }
  const Eigen::VectorXd inv_ni = ni.cwiseInverse();
  s.metric = inv_ni.asDiagonal() * (M.transpose() * M) * inv_ni.asDiagonal();
  s.slope = Eigen::Map<const Eigen::VectorXd>(f.slope(), n).cwiseProduct(inv_ni) * no;
  s.offset = f.beta0() * no;
  s.mean_x = Eigen::Map<const Eigen::VectorXd>(f.mean_x(), n).cwiseProduct(ni);
  s.projections = f.n_reg();
  s.n_data = f.n_data()[0];
  s.trustworthy = f.trustworthy();
  return s;
}

}  // namespace mcnn::learning
