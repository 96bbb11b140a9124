// LWPR's prediction: the activation-weighted mean of the trustworthy local models, with confidence
// bounds and the analytic Jacobian (docs/model.md §1).
#include "mcnn/learning/lwpr.hpp"

#include "lwpr_geometry.hpp"

#include <cmath>

namespace mcnn::learning {

namespace {

using namespace detail;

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
/// there is none, (untrusted_offsets) the w-weighted mean of the active fields' offsets β0, else
/// (nearest_offset) the offset β0 of the trustworthy field of least q, else 0.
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
    const double yk = local_prediction<N>(f, xn, n);
    sum_w += w;
    sum_wy += w * yk;
  }
  if (sum_w > 0.0) return sum_wy / sum_w;
  if (st.params.untrusted_offsets && sum_w_untrusted > 0.0) return sum_wb_untrusted / sum_w_untrusted;
  if (st.params.nearest_offset) {  // q_all holds every field's distance (fields_within)
    int nearest = -1;
    for (int k = 0; k < of.count; ++k) {
      if (st.field(of, k).trustworthy() && (nearest < 0 || q_all[k] < q_all[nearest])) nearest = k;
    }
    if (nearest >= 0) return st.field(of, nearest).beta0();
  }
  return 0.0;
}

}  // namespace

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
        const double s = dot<0>(u, xu, n);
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
      const double yk = local_prediction<0>(f, xn, n);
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

}  // namespace mcnn::learning
