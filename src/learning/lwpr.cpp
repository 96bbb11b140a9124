#include "mcnn/learning/lwpr.hpp"

#include "lwpr_state.hpp"

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace mcnn::learning {

const char* describe(LwprStatus s) noexcept {
  switch (s) {
    case LwprStatus::ok: return "ok";
    case LwprStatus::capacity_grown: return "ok (receptive-field store grew beyond its preallocated capacity)";
    case LwprStatus::wrong_input_size: return "input vector has the wrong number of entries";
    case LwprStatus::wrong_output_size: return "output vector has the wrong number of entries";
    case LwprStatus::non_finite_input: return "input vector contains NaN or Inf";
    case LwprStatus::non_finite_output: return "output vector contains NaN or Inf";
  }
  return "unknown status";
}

// ---------------------------------------------------------------------------------------------
// State construction

void ReceptiveField::allocate(int n_in, int n_metric) {
  mean_x = Eigen::VectorXd::Zero(n_in);
  var_x = Eigen::VectorXd::Zero(n_in);
  slope = Eigen::VectorXd::Zero(n_in);
  U = Eigen::MatrixXd::Zero(n_in, n_in);
  P = Eigen::MatrixXd::Zero(n_in, n_in);
  SXresYres = Eigen::MatrixXd::Zero(n_in, n_in);
  SSXres = Eigen::MatrixXd::Zero(n_in, n_in);
  for (Eigen::VectorXd* v : {&beta, &SSs2, &SSYres, &sum_w, &sum_e_cv2, &n_data, &lambda, &H, &r}) {
    *v = Eigen::VectorXd::Zero(n_in);
  }
  alpha = Eigen::VectorXd::Zero(n_metric);
  b = Eigen::VectorXd::Zero(n_metric);
  h = Eigen::VectorXd::Zero(n_metric);
}

namespace {

/// Start of row r of a packed upper-triangular n × n matrix (row r holds columns r..n−1).
inline int packed_row(int r, int n) { return r * n - r * (r - 1) / 2; }

void allocate_slots(OutputFields& of, int slots, int n_in, int n_metric) {
  const int old = of.slots();
  of.fields.resize(static_cast<std::size_t>(slots));
  for (int k = old; k < slots; ++k) of.fields[static_cast<std::size_t>(k)].allocate(n_in, n_metric);
  of.center.resize(static_cast<std::size_t>(slots) * n_in, 0.0);
  of.metric.resize(static_cast<std::size_t>(slots) * n_metric, 0.0);
  of.metric_diag.resize(static_cast<std::size_t>(slots) * n_in, 0.0);
}

}  // namespace

LwprState::LwprState(LwprParameters p) : params(std::move(p)) {
  params.validate();
  const int n = params.n_in;
  n_metric = params.diag_only ? n : n * (n + 1) / 2;
  // Upper-triangular factor M with MᵀM = init_D.
  init_M = params.init_D.llt().matrixU();
  outputs.resize(static_cast<std::size_t>(params.n_out));
  for (auto& of : outputs) allocate_slots(of, params.capacity, n, n_metric);
  mean_x = Eigen::VectorXd::Zero(n);
  var_x = Eigen::VectorXd::Zero(n);
  ws.xn = Eigen::VectorXd::Zero(n);
  ws.yn = Eigen::VectorXd::Zero(params.n_out);
  for (Eigen::VectorXd* v : {&ws.z, &ws.dx, &ws.xu, &ws.s, &ws.e_cv, &ws.ytarget, &ws.Ps, &ws.Pse, &ws.Dz, &ws.Mz,
                             &ws.sum_dwdx, &ws.sum_ydwdx}) {
    *v = Eigen::VectorXd::Zero(n);
  }
  ws.xres = Eigen::MatrixXd::Zero(n, n);
  ws.D = Eigen::MatrixXd::Zero(n, n);
  ws.dJdM = Eigen::VectorXd::Zero(n_metric);
  ws.ddJdMdM = Eigen::VectorXd::Zero(n_metric);
  ws.dwdM = Eigen::VectorXd::Zero(n_metric);
  ws.deriv_ok.assign(static_cast<std::size_t>(n), 0);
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

/// The fixed activation threshold of the reference algorithm for updating a field.
constexpr double kUpdateActivation = 0.001;

/// q = (x − c)ᵀ D (x − c) of field k.
inline double squared_distance(const LwprState& st, const OutputFields& of, int k, const double* xn) {
  const int n = st.params.n_in;
  const double* c = of.center.data() + static_cast<std::size_t>(k) * n;
  double q = 0.0;
  if (st.params.diag_only) {
    const double* d = of.metric_diag.data() + static_cast<std::size_t>(k) * n;
    for (int j = 0; j < n; ++j) {
      const double z = xn[j] - c[j];
      q += d[j] * z * z;
    }
  } else {
    const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
    for (int r = 0; r < n; ++r) {
      const double* row = m + packed_row(r, n);
      double mz = 0.0;
      for (int l = r; l < n; ++l) mz += row[l - r] * (xn[l] - c[l]);
      q += mz * mz;
    }
  }
  return q;
}

/// Trace of D of field k (= Σ M_ij², since D = MᵀM).
inline double metric_trace(const LwprState& st, const OutputFields& of, int k) {
  const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
  double t = 0.0;
  for (int i = 0; i < st.n_metric; ++i) t += m[i] * m[i];
  return t;
}

/// Number of projections used for prediction: the last one only once it has seen > 2 n_in samples.
inline int prediction_projections(const ReceptiveField& f, int n_in) {
  const int R = f.n_reg;
  return (R == 1 || f.n_data[R - 1] > 2.0 * n_in) ? R : R - 1;
}

/// slope = a with ŷ_k − β0 = aᵀ(x − x̄): backward recursion a ← a + (β_r − aᵀp_r) u_r over r = R'−1 … 0.
void refresh_slope(ReceptiveField& f, int n_in) {
  const int Rp = prediction_projections(f, n_in);
  f.slope.setZero();
  for (int r = Rp - 1; r >= 0; --r) {
    const double coef = f.beta[r] - f.slope.dot(f.P.col(r));
    f.slope += coef * f.U.col(r);
  }
}

/// Puts projection r of field f in its initial state (unit direction e_r, empty statistics).
void init_projection(ReceptiveField& f, int r, const LwprParameters& p) {
  f.U.col(r).setZero();
  f.P.col(r).setZero();
  f.U(r, r) = 1.0;
  f.P(r, r) = 1.0;
  f.SXresYres.col(r).setZero();
  f.SSXres.col(r).setZero();
  f.beta[r] = 0.0;
  f.SSs2[r] = p.init_S2;
  f.SSYres[r] = 0.0;
  f.sum_w[r] = 1e-10;
  f.sum_e_cv2[r] = 0.0;
  f.n_data[r] = 0.0;
  f.lambda[r] = p.init_lambda;
  f.H[r] = 0.0;
  f.r[r] = 0.0;
}

/// Initialises slot k as a new field centred at xn, either fresh (template_k < 0: init_D,
/// init_alpha, β0 = y) or copying metric, rates, projection count and β0 of field template_k.
void init_field(LwprState& st, OutputFields& of, int k, const double* xn, double yn, int template_k) {
  const LwprParameters& p = st.params;
  const int n = p.n_in;
  const int nm = st.n_metric;
  ReceptiveField& f = of.fields[static_cast<std::size_t>(k)];
  double* m = of.metric.data() + static_cast<std::size_t>(k) * nm;
  if (template_k >= 0) {
    const ReceptiveField& t = of.fields[static_cast<std::size_t>(template_k)];
    const double* mt = of.metric.data() + static_cast<std::size_t>(template_k) * nm;
    std::copy(mt, mt + nm, m);
    f.alpha = t.alpha;
    f.n_reg = t.n_reg;
    f.beta0 = t.beta0;
  } else {
    if (p.diag_only) {
      for (int j = 0; j < n; ++j) {
        m[j] = st.init_M(j, j);
        f.alpha[j] = p.init_alpha(j, j);
      }
    } else {
      for (int r = 0; r < n; ++r) {
        for (int l = r; l < n; ++l) {
          m[packed_row(r, n) + l - r] = st.init_M(r, l);
          f.alpha[packed_row(r, n) + l - r] = p.init_alpha(r, l);
        }
      }
    }
    f.n_reg = n > 1 ? 2 : 1;
    f.beta0 = yn;
  }
  if (p.diag_only) {
    double* d = of.metric_diag.data() + static_cast<std::size_t>(k) * n;
    for (int j = 0; j < n; ++j) d[j] = m[j] * m[j];
  }
  double* c = of.center.data() + static_cast<std::size_t>(k) * n;
  for (int j = 0; j < n; ++j) c[j] = xn[j];
  for (int r = 0; r < n; ++r) init_projection(f, r, p);
  for (int r = 0; r < f.n_reg; ++r) f.n_data[r] = 1e-10;
  f.b = (f.alpha.array() + 1e-10).log().matrix();
  f.h.setZero();
  f.trustworthy = false;
  f.sum_e2 = 0.0;
  f.SSp = 0.0;
  f.mean_x.setZero();
  f.var_x.setZero();
  f.slope.setZero();
}

/// Gradient step (and optional IDBD step) on the metric of field k; see the file comment of lwpr.hpp.
void update_metric(LwprState& st, OutputFields& of, int k, const double* xn, const KernelValue& kv, double e_cv,
                   double e) {
  const LwprParameters& p = st.params;
  LwprWorkspace& ws = st.ws;
  ReceptiveField& f = of.fields[static_cast<std::size_t>(k)];
  const int n = p.n_in;
  const int R = f.n_reg;
  const double w = kv.w;

  for (int r = 0; r < R; ++r) ws.deriv_ok[static_cast<std::size_t>(r)] = f.n_data[r] * (1.0 - f.lambda[0]) > 0.1;
  if (!ws.deriv_ok[0]) return;

  double h = 0.0;
  for (int r = 0; r < R; ++r) {
    if (ws.deriv_ok[static_cast<std::size_t>(r)]) h += ws.s[r] * ws.s[r] / f.SSs2[r];
  }
  h *= w;
  const double W = f.sum_w[0];
  double E;
  if (R == 1) {
    E = f.sum_e_cv2[0];
  } else {
    E = f.n_data[R - 1] > 2.0 * n ? f.sum_e_cv2[R - 1] : f.sum_e_cv2[R - 2];
  }
  // Transient multiplier: damps metric learning while the fitted error is still small relative to E.
  double tm = f.sum_e2 / (E + 1e-10);
  tm *= tm;
  tm *= tm;
  tm = std::min(tm, 1.0);

  const double e2 = e * e;
  const double e_cv2 = e_cv * e_cv;
  double dJ1dw = -E / W + e_cv2;
  for (int r = 0; r < R; ++r) {
    if (ws.deriv_ok[static_cast<std::size_t>(r)]) {
      ws.Ps[r] = ws.s[r] / f.SSs2[r];
      ws.Pse[r] = e * ws.Ps[r];
      dJ1dw -= 2.0 * ws.Pse[r] * f.H[r] + 2.0 * ws.Ps[r] * ws.Ps[r] * f.r[r];
    } else {
      ws.Ps[r] = 0.0;
      ws.Pse[r] = 0.0;
    }
  }
  dJ1dw /= W;
  const double wW = w / W;
  const double pen = 2.0 * p.penalty / n;

  double ddJ1dwdw = 0.0;
  if (p.meta) {
    double sPse = 0.0;
    for (int r = 0; r < R; ++r) sPse += ws.s[r] * ws.Pse[r];
    ddJ1dwdw = 2.0 * (e2 * h / w - e_cv2 / W) + E / (W * W);
    for (int r = 0; r < R; ++r) ddJ1dwdw += 4.0 * (ws.Pse[r] / W + ws.Ps[r] * sPse) * f.H[r];
    ddJ1dwdw /= W;
  }

  const double* c = of.center.data() + static_cast<std::size_t>(k) * n;
  for (int j = 0; j < n; ++j) ws.dx[j] = xn[j] - c[j];
  double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;

  // dJ/dM (and ∂²J/∂M² for meta) for every metric parameter.
  if (p.diag_only) {
    const double* d = of.metric_diag.data() + static_cast<std::size_t>(k) * n;
    for (int j = 0; j < n; ++j) {
      const double a = 2.0 * m[j];
      const double dx2 = ws.dx[j] * ws.dx[j];
      const double dqdM = dx2 * a;
      const double dwdM = dqdM * kv.dwdq;
      ws.dwdM[j] = dwdM;
      ws.dJdM[j] = wW * pen * d[j] * a + dwdM * dJ1dw;
      if (p.meta) {
        const double ddwdMdM = kv.ddwdqdq * dqdM * dqdM + 2.0 * kv.dwdq * dx2;
        const double ddJ2 = pen * (2.0 * d[j] + a * a);
        ws.ddJdMdM[j] = wW * ddJ2 + ddwdMdM * dJ1dw + dwdM * dwdM * ddJ1dwdw;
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
      for (int l = r; l < n; ++l) mz += m[packed_row(r, n) + l - r] * ws.dx[l];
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
        const double dqdM = 2.0 * ws.dx[l] * ws.Mz[r];
        const double dwdM = dqdM * kv.dwdq;
        ws.dwdM[idx] = dwdM;
        ws.dJdM[idx] = wW * 2.0 * pen * MD + dwdM * dJ1dw;
        if (p.meta) {
          const double ddwdMdM = kv.ddwdqdq * dqdM * dqdM + 2.0 * kv.dwdq * ws.dx[l] * ws.dx[l];
          const double ddJ2 = 2.0 * pen * (ws.D(l, l) + row_sq + row[l - r] * row[l - r]);
          ws.ddJdMdM[idx] = wW * ddJ2 + ddwdMdM * dJ1dw + dwdM * dwdM * ddJ1dwdw;
        }
      }
    }
  }

  double maxM = 0.0;
  for (int i = 0; i < st.n_metric; ++i) maxM = std::max(maxM, std::abs(m[i]));

  for (int i = 0; i < st.n_metric; ++i) {
    const double g = ws.dJdM[i];
    if (p.meta) {
      // Incremental delta-bar-delta (Sutton 1992) on log α, with the reference's safety limits.
      const double aux = std::clamp(p.meta_rate * tm * g * f.h[i], -0.1, 0.1);
      f.b[i] = std::clamp(f.b[i] - aux, -10.0, 10.0);
      f.alpha[i] = std::exp(f.b[i]);
      const double decay = std::max(0.0, 1.0 - f.alpha[i] * ws.ddJdMdM[i] * tm);
      f.h[i] = f.h[i] * decay - f.alpha[i] * tm * g;
    }
    const double step = f.alpha[i] * tm * g;
    if (std::abs(step) > 0.1 * maxM) {
      f.alpha[i] *= 0.5;  // too large a step: skip it and halve this rate
    } else {
      m[i] -= step;
    }
  }
  if (p.diag_only) {
    double* d = of.metric_diag.data() + static_cast<std::size_t>(k) * n;
    for (int j = 0; j < n; ++j) d[j] = m[j] * m[j];
  }

  // Memory traces of the leave-one-out derivative.
  if (h < 1.0) {
    const double inv1h = 1.0 / (1.0 - h);
    for (int r = 0; r < R; ++r) {
      if (!ws.deriv_ok[static_cast<std::size_t>(r)]) continue;
      f.H[r] = f.lambda[r] * f.H[r] + w * inv1h * ws.s[r] * e_cv * tm;
      f.r[r] = f.lambda[r] * f.r[r] + w * w * e_cv2 * inv1h * ws.s[r] * ws.s[r] * tm;
    }
  }
}

/// Adds projection R when the leave-one-out error with R projections is below add_threshold × that with R−1.
void maybe_add_projection(const LwprParameters& p, ReceptiveField& f) {
  const int R = f.n_reg;
  if (R >= p.n_in) return;
  const double mse_R = f.sum_e_cv2[R - 1] / f.sum_w[R - 1] + 1e-10;
  const double mse_R1 = f.sum_e_cv2[R - 2] / f.sum_w[R - 2] + 1e-10;
  if (mse_R < p.add_threshold * mse_R1 && f.n_data[R - 1] > 0.99 * f.n_data[0] &&
      f.n_data[R - 1] * (1.0 - f.lambda[R - 1]) > 0.5) {
    init_projection(f, R, p);
    f.n_reg = R + 1;
    f.SSp = 0.0;
  }
}

bool field_is_finite(const ReceptiveField& f, const double* metric, int n_metric) {
  double sum = f.beta0 + f.sum_e2 + f.SSp + f.slope.sum() + f.mean_x.sum() + f.beta.sum() + f.SSs2.sum() +
               f.sum_e_cv2.sum() + f.H.sum() + f.r.sum() + f.alpha.sum();
  for (int i = 0; i < n_metric; ++i) sum += metric[i];
  return std::isfinite(sum);
}

/// One update of field k with activation kv: means, PLS regression, metric, projections, forgetting.
void update_field(LwprState& st, OutputFields& of, int k, const double* xn, double yn, const KernelValue& kv) {
  const LwprParameters& p = st.params;
  LwprWorkspace& ws = st.ws;
  ReceptiveField& f = of.fields[static_cast<std::size_t>(k)];
  const int n = p.n_in;
  const double w = kv.w;

  // Weighted means (with the forgetting of the first projection).
  const double swl = f.sum_w[0] * f.lambda[0];
  const double inv = 1.0 / (swl + w);
  for (int j = 0; j < n; ++j) {
    const double mx = (swl * f.mean_x[j] + w * xn[j]) * inv;
    f.mean_x[j] = mx;
    const double z = xn[j] - mx;
    ws.z[j] = z;
    f.var_x[j] = (swl * f.var_x[j] + w * z * z) * inv;
  }
  f.beta0 = (swl * f.beta0 + w * yn) * inv;
  const double ymz = yn - f.beta0;

  // Projections with the current directions, and the leave-one-out errors of 1..R projections.
  const int R = f.n_reg;
  ws.xres.col(0) = ws.z;
  for (int r = 0; r < R; ++r) {
    ws.s[r] = f.U.col(r).dot(ws.xres.col(r));
    if (r + 1 < R) ws.xres.col(r + 1) = ws.xres.col(r) - ws.s[r] * f.P.col(r);
  }
  double yacc = 0.0;
  for (int r = 0; r < R; ++r) {
    yacc += f.beta[r] * ws.s[r];
    ws.e_cv[r] = ymz - yacc;
    f.sum_w[r] = f.sum_w[r] * f.lambda[r] + w;
  }
  ws.ytarget[0] = ymz;
  for (int r = 0; r + 1 < R; ++r) ws.ytarget[r + 1] = ws.e_cv[r];

  // Incremental PLS statistics.
  double ws2_SSs2 = 0.0;
  for (int r = 0; r < R; ++r) {
    const double lambda = f.lambda[r];
    const double lambda_slow = 0.9 + 0.1 * lambda;  // directions forget ten times slower
    f.SXresYres.col(r) = lambda_slow * f.SXresYres.col(r) + (w * ws.ytarget[r]) * ws.xres.col(r);
    const double norm2 = f.SXresYres.col(r).squaredNorm();
    if (norm2 > 1e-24) f.U.col(r) = f.SXresYres.col(r) / std::sqrt(norm2);
    const double wsr = w * ws.s[r];
    f.SSs2[r] = std::max(lambda * f.SSs2[r] + ws.s[r] * wsr, 1e-300);
    f.SSYres[r] = lambda * f.SSYres[r] + ws.ytarget[r] * wsr;
    f.SSXres.col(r) = lambda * f.SSXres.col(r) + wsr * ws.xres.col(r);
    const double inv_ss = 1.0 / f.SSs2[r];
    f.beta[r] = f.SSYres[r] * inv_ss;
    f.P.col(r) = f.SSXres.col(r) * inv_ss;
    ws2_SSs2 += wsr * wsr * inv_ss;
  }
  f.SSp = f.lambda[R - 1] * f.SSp + ws2_SSs2;

  // Projections with the updated model, and the fitted error.
  ws.xu = ws.z;
  for (int r = 0; r < R; ++r) {
    ws.s[r] = f.U.col(r).dot(ws.xu);
    if (r + 1 < R) ws.xu -= ws.s[r] * f.P.col(r);
  }
  const int Rp = prediction_projections(f, n);
  double ypred = 0.0;
  for (int r = 0; r < Rp; ++r) ypred += f.beta[r] * ws.s[r];
  const double e_cv = ws.e_cv[Rp - 1];
  const double e = ymz - ypred;
  if (f.n_data[0] * (1.0 - f.lambda[0]) > 0.1) {
    f.sum_e2 = f.sum_e2 * f.lambda[R - 1] + w * e * e;
    for (int r = 0; r < R; ++r) f.sum_e_cv2[r] = f.sum_e_cv2[r] * f.lambda[r] + w * ws.e_cv[r] * ws.e_cv[r];
  }
  if (f.n_data[0] > 2.0 * n) f.trustworthy = true;

  if (p.update_D) update_metric(st, of, k, xn, kv, e_cv, e);
  maybe_add_projection(p, f);

  for (int r = 0; r < f.n_reg; ++r) {
    f.n_data[r] = f.n_data[r] * f.lambda[r] + 1.0;
    f.lambda[r] = p.tau_lambda * f.lambda[r] + p.final_lambda * (1.0 - p.tau_lambda);
  }
  refresh_slope(f, n);

  const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
  if (!field_is_finite(f, m, st.n_metric)) {
    // Only reachable with inputs near the limits of double: start this field afresh at its centre.
    ws.dx = Eigen::Map<const Eigen::VectorXd>(of.center.data() + static_cast<std::size_t>(k) * n, n);
    init_field(st, of, k, ws.dx.data(), std::isfinite(yn) ? yn : 0.0, -1);
    ++st.field_resets;
  }
}

/// Makes room for one more field in `of`; returns true if that needed an allocation.
bool ensure_room(LwprState& st, OutputFields& of) {
  if (of.count < of.slots()) return false;
  allocate_slots(of, std::max(1, 2 * of.slots()), st.params.n_in, st.n_metric);
  ++st.capacity_growths;
  return true;
}

void remove_field(LwprState& st, OutputFields& of, int k) {
  const int last = of.count - 1;
  const int n = st.params.n_in;
  const int nm = st.n_metric;
  if (k != last) {
    std::swap(of.fields[static_cast<std::size_t>(k)], of.fields[static_cast<std::size_t>(last)]);
    std::copy_n(of.center.begin() + static_cast<std::ptrdiff_t>(last) * n, n,
                of.center.begin() + static_cast<std::ptrdiff_t>(k) * n);
    std::copy_n(of.metric.begin() + static_cast<std::ptrdiff_t>(last) * nm, nm,
                of.metric.begin() + static_cast<std::ptrdiff_t>(k) * nm);
    std::copy_n(of.metric_diag.begin() + static_cast<std::ptrdiff_t>(last) * n, n,
                of.metric_diag.begin() + static_cast<std::ptrdiff_t>(k) * n);
  }
  --of.count;
  ++of.n_pruned;
}

/// One update of the fields of one output with the normalised sample (xn, yn). Returns true if the store grew.
bool update_output(LwprState& st, OutputFields& of, const double* xn, double yn) {
  const LwprParameters& p = st.params;
  const double q_active = q_limit(p.kernel, kUpdateActivation);
  double q_max = std::numeric_limits<double>::infinity(), q_sec = q_max;  // two smallest distances
  int i_max = -1, i_sec = -1;
  for (int k = 0; k < of.count; ++k) {
    const double q = squared_distance(st, of, k, xn);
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
    if (q < q_active) {
      const KernelValue kv = kernel_value(p.kernel, q);
      if (kv.w > kUpdateActivation) update_field(st, of, k, xn, yn, kv);
    }
  }
  const double w_max = i_max >= 0 ? kernel_value(p.kernel, q_max).w : 0.0;
  const double w_sec = i_sec >= 0 ? kernel_value(p.kernel, q_sec).w : 0.0;

  if (w_max <= p.w_gen) {
    const bool grew = ensure_room(st, of);
    const int template_k =
        (i_max >= 0 && w_max > 0.1 * p.w_gen && of.fields[static_cast<std::size_t>(i_max)].trustworthy) ? i_max : -1;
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
  if (out < 0 || out >= n_out()) throw std::out_of_range(fmt::format("output index {} out of range [0, {})", out, n_out()));
  return state_->outputs[static_cast<std::size_t>(out)].count;
}

std::int64_t Lwpr::num_pruned(int out) const {
  if (out < 0 || out >= n_out()) throw std::out_of_range(fmt::format("output index {} out of range [0, {})", out, n_out()));
  return state_->outputs[static_cast<std::size_t>(out)].n_pruned;
}

LwprStatus Lwpr::update(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  LwprState& st = *state_;
  if (x.size() != st.params.n_in) return LwprStatus::wrong_input_size;
  if (y.size() != st.params.n_out) return LwprStatus::wrong_output_size;
  if (!all_finite(x)) return LwprStatus::non_finite_input;
  if (!all_finite(y)) return LwprStatus::non_finite_output;
  LwprWorkspace& ws = st.ws;
  ws.xn = x.cwiseQuotient(st.params.norm_in);
  ws.yn = y.cwiseQuotient(st.params.norm_out);

  // Running input statistics of the model.
  const double nd = static_cast<double>(st.n_data);
  const double inv_n1 = 1.0 / (nd + 1.0);
  for (int j = 0; j < st.params.n_in; ++j) {
    st.mean_x[j] = (st.mean_x[j] * nd + ws.xn[j]) * inv_n1;
    const double d = ws.xn[j] - st.mean_x[j];
    st.var_x[j] = (st.var_x[j] * nd + d * d) * inv_n1;
  }
  ++st.n_data;

  bool grew = false;
  for (int i = 0; i < st.params.n_out; ++i) {
    grew |= update_output(st, st.outputs[static_cast<std::size_t>(i)], ws.xn.data(), ws.yn[i]);
  }
  return grew ? LwprStatus::capacity_grown : LwprStatus::ok;
}

LwprStatus Lwpr::predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                         double cutoff) const noexcept {
  const LwprState& st = *state_;
  if (y.size() != st.params.n_out) return LwprStatus::wrong_output_size;
  if (const LwprStatus s = normalise_input(st, x); s != LwprStatus::ok) return s;
  const double* xn = st.ws.xn.data();
  const int n = st.params.n_in;
  const double q_lim = q_limit(st.params.kernel, cutoff);
  for (int i = 0; i < st.params.n_out; ++i) {
    const OutputFields& of = st.outputs[static_cast<std::size_t>(i)];
    double sum_w = 0.0, sum_wy = 0.0;
    for (int k = 0; k < of.count; ++k) {
      const double q = squared_distance(st, of, k, xn);
      if (!(q < q_lim)) continue;
      const ReceptiveField& f = of.fields[static_cast<std::size_t>(k)];
      if (!f.trustworthy) continue;
      const double w = kernel_value(st.params.kernel, q).w;
      if (!(w > cutoff)) continue;
      double yk = f.beta0;
      for (int j = 0; j < n; ++j) yk += f.slope[j] * (xn[j] - f.mean_x[j]);
      sum_w += w;
      sum_wy += w * yk;
    }
    y[i] = (sum_w > 0.0 ? sum_wy / sum_w : 0.0) * st.params.norm_out[i];
  }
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
    for (int k = 0; k < of.count; ++k) q_min = std::min(q_min, squared_distance(st, of, k, xn));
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
    for (int k = 0; k < of.count; ++k) {
      const double q = squared_distance(st, of, k, xn);
      if (!(q < q_lim)) continue;
      const ReceptiveField& f = of.fields[static_cast<std::size_t>(k)];
      if (!f.trustworthy) continue;
      const double w = kernel_value(st.params.kernel, q).w;
      if (!(w > cutoff)) continue;
      const int Rp = prediction_projections(f, n);
      for (int j = 0; j < n; ++j) ws.xu[j] = xn[j] - f.mean_x[j];
      double yk = f.beta0, s_ss = 0.0;
      for (int r = 0; r < Rp; ++r) {
        const double s = f.U.col(r).dot(ws.xu);
        if (r + 1 < Rp) ws.xu -= s * f.P.col(r);
        yk += f.beta[r] * s;
        s_ss += s * s / f.SSs2[r];
      }
      const double dof = std::max(f.sum_w[Rp - 1] - f.SSp, 1e-10);
      const double sigma2 = f.sum_e_cv2[Rp - 1] / dof * (1.0 + w * s_ss);
      sum_w += w;
      sum_wy += w * yk;
      sum_wyy += w * yk * yk;
      sum_conf += w * sigma2;
    }
    const double scale = st.params.norm_out[i];
    if (sum_w > 0.0) {
      const double yhat = sum_wy / sum_w;
      y[i] = yhat * scale;
      sigma[i] = std::sqrt(std::abs(sum_conf + sum_wyy - sum_wy * yhat)) / sum_w * scale;
    } else {
      y[i] = 0.0;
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
    for (int k = 0; k < of.count; ++k) {
      const double q = squared_distance(st, of, k, xn);
      if (!(q < q_lim)) continue;
      const ReceptiveField& f = of.fields[static_cast<std::size_t>(k)];
      if (!f.trustworthy) continue;
      const KernelValue kv = kernel_value(st.params.kernel, q);
      if (!(kv.w > cutoff)) continue;
      // D (x − c): ∂q/∂x = 2 D (x − c).
      const double* c = of.center.data() + static_cast<std::size_t>(k) * n;
      if (st.params.diag_only) {
        const double* d = of.metric_diag.data() + static_cast<std::size_t>(k) * n;
        for (int j = 0; j < n; ++j) ws.Dz[j] = d[j] * (xn[j] - c[j]);
      } else {
        const double* m = of.metric.data() + static_cast<std::size_t>(k) * st.n_metric;
        for (int r = 0; r < n; ++r) {
          double mz = 0.0;
          for (int l = r; l < n; ++l) mz += m[packed_row(r, n) + l - r] * (xn[l] - c[l]);
          ws.Mz[r] = mz;
        }
        for (int l = 0; l < n; ++l) {
          double dz = 0.0;
          for (int r = 0; r <= l; ++r) dz += m[packed_row(r, n) + l - r] * ws.Mz[r];
          ws.Dz[l] = dz;
        }
      }
      double yk = f.beta0;
      for (int j = 0; j < n; ++j) yk += f.slope[j] * (xn[j] - f.mean_x[j]);
      const double g = 2.0 * kv.dwdq;
      sum_w += kv.w;
      sum_wy += kv.w * yk;
      ws.sum_dwdx += g * ws.Dz;
      ws.sum_ydwdx += (yk * g) * ws.Dz + kv.w * f.slope;
    }
    const double scale = st.params.norm_out[i];
    if (sum_w > 0.0) {
      const double yhat = sum_wy / sum_w;
      y[i] = yhat * scale;
      for (int j = 0; j < n; ++j) {
        jacobian(i, j) = (ws.sum_ydwdx[j] - yhat * ws.sum_dwdx[j]) / sum_w * scale / st.params.norm_in[j];
      }
    } else {
      y[i] = 0.0;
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
  const ReceptiveField& f = of.fields[static_cast<std::size_t>(k)];
  const int n = st.params.n_in;
  const Eigen::VectorXd& ni = st.params.norm_in;
  const double no = st.params.norm_out[out];
  ReceptiveFieldSummary s;
  s.center = Eigen::Map<const Eigen::VectorXd>(of.center.data() + static_cast<std::size_t>(k) * n, n).cwiseProduct(ni);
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
  s.slope = f.slope.cwiseProduct(inv_ni) * no;
  s.offset = f.beta0 * no;
  s.mean_x = f.mean_x.cwiseProduct(ni);
  s.projections = f.n_reg;
  s.n_data = f.n_data[0];
  s.trustworthy = f.trustworthy;
  return s;
}

}  // namespace mcnn::learning
