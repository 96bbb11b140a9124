// LWPR's update: the weighted means and incremental PLS of every activated field, its metric, new
// projections and forgetting; field creation and pruning per output (docs/model.md §1).
#include "mcnn/learning/lwpr.hpp"

#include "lwpr_geometry.hpp"
#include "lwpr_metric.hpp"
#include "lwpr_structure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mcnn::learning {

namespace {

using namespace detail;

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
  const double* slope = f.slope();
  const double acc0 = sum_terms<N>(n, (f.beta0() + f.SSp()) * 0.0, [slope](int j) { return slope[j] * 0.0; });
  const double acc1 = sum_terms<0>(n_metric, f.sum_e_cv2()[R - 1] * 0.0, [metric](int i) { return metric[i] * 0.0; });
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
    const double sr = dot<N>(u, xr, n);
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
    for (int j = 0; j < n; ++j) {
      sxy[j] = lambda_slow * sxy[j] + wy * xr[j];
      ssx[j] = lambda * ssx[j] + wsr * xr[j];
    }
    const double norm2 = dot<N>(sxy, sxy, n);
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
    const double sr = dot<N>(u, xu, n);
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

/// The normalised prediction of the updated output at xn when only the fields updated by this sample
/// can contribute to it: Σ w_k ŷ_k / Σ w_k over them (each field's new metric, β0, mean and slope), in
/// index order, with predict()'s default cutoff. It is what predict_output computes after the update,
/// bit for bit: a field the sample did not update has w ≤ kUpdateActivation before and after it.
struct UpdatedPrediction {
  double sum_w = 0.0, sum_wy = 0.0;
  bool valid = true;  ///< false: a field was created, pruned or repaired (the caller then runs predict())
};

/// Adds updated field k's post-update term to `acc` (see UpdatedPrediction); q_active = the q limit of
/// kUpdateActivation, which is also predict()'s default cutoff.
template <int N>
void add_updated_field(const LwprState& st, const OutputFields& of, int k, const double* xn, double q_active,
                       UpdatedPrediction& acc) {
  const double q = squared_distance<N>(st, of, k, xn);
  if (!(q < q_active)) return;
  const ConstField f = st.field(of, k);
  const double w = kernel_value(st.params.kernel, q).w;
  if (!(w > kUpdateActivation)) return;
  if (!f.trustworthy()) return;  // only the untrusted fallbacks read them, and those fall back to predict()
  acc.sum_w += w;
  acc.sum_wy += w * local_prediction<N>(f, xn, st.params.n_in);
}

/// One update of the fields of one output with the normalised sample (xn, yn). Returns true if the store
/// grew. With `after` non-null it also accumulates the updated fields' prediction (UpdatedPrediction).
template <int N>
bool update_output(LwprState& st, OutputFields& of, const double* xn, double yn, UpdatedPrediction* after) {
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
      if (after) add_updated_field<N>(st, of, k, xn, q_active, *after);
    }
  }
  if (!(nonfinite == 0.0)) {
    repair_fields<N>(st, of, active, n_active, yn);
    if (after) after->valid = false;
  }
  if (w_max < 0.0) w_max = kernel_value(p.kernel, q_max).w;
  if (w_sec < 0.0) w_sec = kernel_value(p.kernel, q_sec).w;

  // A new field copies the nearest field's metric when that field is trustworthy and near enough
  // (docs/model.md §1); else it starts from init_D.
  const auto creation_template = [&] {
    return (i_max >= 0 && w_max > 0.1 * p.w_gen && st.field(of, i_max).trustworthy()) ? i_max : -1;
  };
  if (w_max <= p.w_gen && (p.max_fields == 0 || of.count < p.max_fields)) {
    const bool grew = ensure_room(st, of);
    init_field(st, of, of.count, xn, yn, creation_template());
    ++of.count;
    if (after) after->valid = false;
    return grew;
  }
  if (w_max <= p.w_gen && p.recycle_fields) {
    // A full store: re-initialise its least-updated untrustworthy field at the sample (docs/model.md §9.2).
    // The template is trustworthy, so it is never the victim.
    int victim = -1;
    double victim_n_data = std::numeric_limits<double>::infinity();
    for (int k = 0; k < of.count; ++k) {
      const ConstField f = st.field(static_cast<const OutputFields&>(of), k);
      if (!f.trustworthy() && f.n_data()[0] < victim_n_data) {
        victim = k;
        victim_n_data = f.n_data()[0];
      }
    }
    if (victim >= 0) {
      init_field(st, of, victim, xn, yn, creation_template());
      if (after) after->valid = false;
      return false;
    }
  }
  if (w_sec > p.w_prune) {
    if (after) after->valid = false;
    // Prune the narrower field (larger trace of D), as the reference documentation specifies.
    const int victim = metric_trace(st, of, i_max) > metric_trace(st, of, i_sec) ? i_max : i_sec;
    remove_field(st, of, victim);
  }
  return false;
}

}  // namespace

LwprStatus Lwpr::update(const Eigen::Ref<const Eigen::VectorXd>& x,
                        const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  return update_impl(x, y, nullptr);
}

LwprStatus Lwpr::update(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
                        Eigen::Ref<Eigen::VectorXd> y_after) noexcept {
  if (y_after.size() != state_->params.n_out) return LwprStatus::wrong_output_size;
  return update_impl(x, y, &y_after);
}

LwprStatus Lwpr::update_impl(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
                             Eigen::Ref<Eigen::VectorXd>* y_after) noexcept {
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
  bool reuse = y_after != nullptr;  // every output's prediction from its updated fields (UpdatedPrediction)
  with_dimension(st.params.n_in, [&](auto N) {
    for (int i = 0; i < st.params.n_out; ++i) {
      UpdatedPrediction after;
      grew |= update_output<N.value>(st, st.outputs[static_cast<std::size_t>(i)], ws.xn.data(), ws.yn[i],
                                     y_after ? &after : nullptr);
      if (!reuse) continue;
      if (!after.valid || !(after.sum_w > 0.0)) {
        reuse = false;
      } else {
        (*y_after)[i] = after.sum_wy / after.sum_w * st.params.norm_out[i];
      }
    }
  });
  const LwprStatus status = grew ? LwprStatus::capacity_grown : LwprStatus::ok;
  if (y_after && !reuse) {
    // A field was created, pruned or repaired, or no trustworthy field is active: the full prediction.
    if (const LwprStatus s = predict(x, *y_after); s != LwprStatus::ok) return s;
  }
  return status;
}

}  // namespace mcnn::learning
