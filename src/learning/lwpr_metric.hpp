#pragma once
// LWPR's distance-metric learning (private header, a template over the compile-time input dimension so
// that it inlines into the field update): the gradient of the leave-one-out cost with the penalty, and
// the optional IDBD meta-learning of the rates. docs/model.md §1; the departures: learning/lwpr.hpp.

#include "lwpr_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace mcnn::learning::detail {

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
      const double dj = m[j] * m[j];  // D_jj, equal to of.diag_at(k, j) (kept as M_jj² everywhere)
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

  // n_metric as a compile-time constant where it is one (the diagonal metric has n entries).
  const int n_metric = p.diag_only ? n : st.n_metric;
  // max |M_i| in two interleaved running maxima (max is exact in any order).
  double maxM0 = 0.0, maxM1 = 0.0;
  int i_max = 0;
  for (; i_max + 2 <= n_metric; i_max += 2) {
    maxM0 = std::max(maxM0, std::abs(m[i_max]));
    maxM1 = std::max(maxM1, std::abs(m[i_max + 1]));
  }
  if (i_max < n_metric) maxM0 = std::max(maxM0, std::abs(m[i_max]));
  const double step_limit = 0.1 * std::max(maxM0, maxM1);

  double* alpha = f.alpha();
  double* b = f.b();
  double* hh = f.h();
  for (int i = 0; i < n_metric; ++i) {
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
    // Too large a step is skipped and its rate halved (selects instead of a data-dependent branch).
    const double step = alpha[i] * tm * g;
    const bool too_large = std::abs(step) > step_limit;
    alpha[i] = too_large ? 0.5 * alpha[i] : alpha[i];
    m[i] = too_large ? m[i] : m[i] - step;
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

}  // namespace mcnn::learning::detail
