#include "mcnn/learning/lwpr.hpp"

#include "lwpr_geometry.hpp"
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

using detail::packed_row;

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
void Lwpr::set_parameters(LwprParameters params) {
  params.validate();
  if (params.n_in != n_in() || params.n_out != n_out())
    throw std::invalid_argument(fmt::format("LWPR settings for {} -> {} dimensions given to a {} -> {} model",
                                            params.n_in, params.n_out, n_in(), n_out()));
  if (state_->n_data == 0) {
    state_ = std::make_unique<LwprState>(std::move(params));
    return;
  }
  if (params.diag_only != state_->params.diag_only)
    throw std::invalid_argument("diag_only cannot change once the model has data (the metric storage depends on it)");
  Eigen::MatrixXd init_M = params.init_D.llt().matrixU();
  for (auto& of : state_->outputs) state_->allocate_slots(of, params.capacity);
  state_->init_M = std::move(init_M);
  state_->params = std::move(params);
}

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
