// LWPR's state and structure: construction of the packed store, field creation and removal
// (docs/model.md §1).
#include "lwpr_structure.hpp"

#include "mcnn/learning/lwpr.hpp"

#include "lwpr_geometry.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <utility>

namespace mcnn::learning {

using detail::packed_row;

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

double Lwpr::preallocated_bytes(const LwprParameters& p) noexcept {
  // The same sizes as LwprState's constructor and allocate_slots, from FieldLayout's formula.
  const double n = p.n_in, nm = p.diag_only ? n : n * (n + 1.0) / 2.0;
  const double stride = 5.0 + 12.0 * n + 4.0 * n * n + 3.0 * nm;
  const double per_field = stride + nm + 2.0 * n + 2.0;                // block, M, centre, diagonal, q and active
  const double padding = 2.0 * n * OutputFields::kColumnPad;           // per output: centre and diagonal rows
  const double workspace = 2.0 * n * n + 13.0 * n + 3.0 * nm + n * n;  // xres, D, vectors, init_M
  const double factorisation = 3.0 * n * n;  // transient: init_D's Cholesky factorisation and its factor
  constexpr double kFixed = 8192.0;          // the parameters' own vectors, the per-output headers
  return (static_cast<double>(p.n_out) * (p.capacity * per_field + padding) + workspace + factorisation +
          p.n_in * p.n_in * 2.0) *
             static_cast<double>(sizeof(double)) +
         kFixed;
}

void LwprState::allocate_slots(OutputFields& of, int slots) const {
  if (slots <= of.slots) return;
  const auto sz = static_cast<std::size_t>(slots);
  of.blocks.resize(sz * static_cast<std::size_t>(layout.stride), 0.0);
  of.metric.resize(sz * static_cast<std::size_t>(n_metric), 0.0);
  // Dimension-major arrays: move each dimension's row to its new place.
  const int ld = slots + OutputFields::kColumnPad;
  const auto relayout = [&](std::vector<double>& v) {
    std::vector<double> grown(static_cast<std::size_t>(ld) * static_cast<std::size_t>(params.n_in), 0.0);
    for (int j = 0; j < params.n_in; ++j) {
      for (int k = 0; k < of.slots; ++k) {
        grown[static_cast<std::size_t>(j) * ld + k] = v[static_cast<std::size_t>(j) * of.ld + k];
      }
    }
    v.swap(grown);
  };
  relayout(of.center);
  relayout(of.metric_diag);
  of.slots = slots;
  of.ld = ld;
  if (ws.q.size() < sz) {
    ws.q.resize(sz);
    ws.active.resize(sz);
  }
}

namespace detail {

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

/// Makes room for one more field in `of`; returns true if that needed an allocation.
bool ensure_room(LwprState& st, OutputFields& of) {
  if (of.count < of.slots) return false;
  st.allocate_slots(of, std::max(1, 2 * of.slots));
  ++st.capacity_growths;
  return true;
}

/// Removes field k (the last field takes its slot).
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

}  // namespace detail

}  // namespace mcnn::learning
