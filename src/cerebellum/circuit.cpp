#include "mcnn/cerebellum/circuit.hpp"

#include "mcnn/cerebellum/deep_cerebellar_nuclei.hpp"
#include "mcnn/cerebellum/granular_layer_registry.hpp"
#include "mcnn/cerebellum/lwpr_granular_layer.hpp"
#include "mcnn/cerebellum/microcircuit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace mcnn::cerebellum {

const char* describe(CircuitStatus s) noexcept {
  switch (s) {
    case CircuitStatus::ok:
      return "ok";
    case CircuitStatus::granular_capacity_grown:
      return "ok (the granular layer's receptive-field store grew)";
    case CircuitStatus::wrong_mossy_size:
      return "mossy-fibre vector has the wrong number of entries (expected D)";
    case CircuitStatus::wrong_teach_size:
      return "teaching vector has the wrong number of entries (expected N)";
    case CircuitStatus::wrong_error_size:
      return "error matrix has the wrong shape (expected N x C)";
    case CircuitStatus::wrong_output_size:
      return "output vector has the wrong number of entries (expected N)";
    case CircuitStatus::missing_granular_signal:
      return "an external granular layer needs the parallel-fibre signal (N entries)";
    case CircuitStatus::non_finite_input:
      return "an input contains NaN or Inf";
    case CircuitStatus::granular_rejected:
      return "the granular layer rejected the tick";
  }
  return "unknown status";
}

Circuit::Circuit(CircuitParameters params) : params_(std::move(params)) {
  params_.validate();
  state_.resize(params_.joints, params_.channels, params_.io_history_ticks(), params_.io_turnover_used());
  layer_ = make_granular_layer(params_);
  x_pf_external_ = Eigen::VectorXd::Zero(params_.joints);
}

Circuit::Circuit(CircuitParameters params, std::unique_ptr<GranularLayer> layer) : params_(std::move(params)) {
  if (!layer) throw std::invalid_argument("circuit: the granular layer must not be null");
  params_.granular = std::string(layer->type());  // the configuration names the layer that runs
  if (params_.granular == kLwprGranular) {
    const auto* lwpr = dynamic_cast<const LwprGranularLayer*>(layer.get());
    if (!lwpr) throw std::invalid_argument("circuit: a layer of type 'lwpr' must be an LwprGranularLayer");
    params_.lwpr = lwpr->model().parameters();
  }
  params_.validate();
  state_.resize(params_.joints, params_.channels, params_.io_history_ticks(), params_.io_turnover_used());
  layer_ = std::move(layer);
  x_pf_external_ = Eigen::VectorXd::Zero(params_.joints);
}

void Circuit::reset() {
  state_.resize(params_.joints, params_.channels, params_.io_history_ticks(), params_.io_turnover_used());
  if (layer_) layer_->reset();
  x_pf_external_.setZero();
  learning_enabled_ = true;
}

Circuit::Circuit(const Circuit& other)
    : params_(other.params_),
      state_(other.state_),
      layer_(other.layer_ ? other.layer_->clone() : nullptr),
      x_pf_external_(other.x_pf_external_),
      learning_enabled_(other.learning_enabled_) {}

Circuit& Circuit::operator=(const Circuit& other) {
  if (this != &other) *this = Circuit(other);
  return *this;
}

namespace {
bool finite(const Eigen::Ref<const Eigen::MatrixXd>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) return false;
    }
  }
  return true;
}
}  // namespace

CircuitStatus Circuit::tick(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                            const Eigen::Ref<const Eigen::MatrixXd>& errors,
                            Eigen::Ref<Eigen::VectorXd> output) noexcept {
  if (!layer_) return CircuitStatus::missing_granular_signal;
  return run(mf, teach, errors, nullptr, output);
}

CircuitStatus Circuit::tick(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                            const Eigen::Ref<const Eigen::MatrixXd>& errors,
                            const Eigen::Ref<const Eigen::VectorXd>& x_pf,
                            Eigen::Ref<Eigen::VectorXd> output) noexcept {
  if (x_pf.size() != params_.joints) return CircuitStatus::missing_granular_signal;
  if (!finite(x_pf)) return CircuitStatus::non_finite_input;
  x_pf_external_ = x_pf;
  return run(mf, teach, errors, &x_pf_external_, output);
}

void Circuit::bound_nuclear_weights(const JointParameters& jp, int n) noexcept {
  // docs/model.md §9.3: a projection onto |Σ_c w_mfdcn| ≤ β_mf and Σ_c |w_pcdcn| ≤ β_pc, by scaling,
  // and onto w_iodcn ≥ 0.
  if (jp.mf_dcn_loop_gain_max > 0.0) {
    auto w = state_.weight<MfDcnRule>().row(n);
    const double gain = std::abs(w.sum());
    if (gain > jp.mf_dcn_loop_gain_max) w *= jp.mf_dcn_loop_gain_max / gain;
  }
  if (jp.io_dcn_nonnegative) {
    auto w = state_.weight<IoDcnRule>().row(n);
    w = w.cwiseMax(0.0);
  }
  if (jp.pc_dcn_gain_max > 0.0) {
    auto w = state_.weight<PcDcnRule>().row(n);
    const double size = w.cwiseAbs().sum();
    if (size > jp.pc_dcn_gain_max) w *= jp.pc_dcn_gain_max / size;
  }
}

CircuitStatus Circuit::run(const Eigen::Ref<const Eigen::VectorXd>& mf, const Eigen::Ref<const Eigen::VectorXd>& teach,
                           const Eigen::Ref<const Eigen::MatrixXd>& errors, const Eigen::VectorXd* x_pf_external,
                           Eigen::Ref<Eigen::VectorXd> output) noexcept {
  const CircuitParameters& P = params_;
  CircuitState& S = state_;
  const int N = P.joints, C = P.channels;
  if (mf.size() != P.inputs) return CircuitStatus::wrong_mossy_size;
  if (teach.size() != N) return CircuitStatus::wrong_teach_size;
  if (errors.rows() != N || errors.cols() != C) return CircuitStatus::wrong_error_size;
  if (output.size() != N) return CircuitStatus::wrong_output_size;
  if (!finite(mf) || !finite(teach) || !finite(errors)) return CircuitStatus::non_finite_input;

  // (1) Granular layer: learn, then predict.
  CircuitStatus status = CircuitStatus::ok;
  if (x_pf_external) {
    S.x_pf = *x_pf_external;
  } else {
    const GranularStatus g = layer_->step(mf, teach, P.learn_granular && learning_enabled_, S.x_pf);
    if (!succeeded(g)) return CircuitStatus::granular_rejected;
    if (g == GranularStatus::grew) status = CircuitStatus::granular_capacity_grown;
  }

  const bool learn = P.learn_synapses && learning_enabled_;
  const WeightBounds bound{P.clip_weights, P.weight_min, P.weight_max, P.leak, P.leak_rate};
  const auto H = static_cast<std::int64_t>(S.io_history.cols() / std::max(C, 1));
  const auto history_slot = [H](std::int64_t t) { return static_cast<int>(((t % H) + H) % H); };

  // (2) Unit learning machines: the C microcircuits of each joint in order, then its DCN (docs/model.md §3).
  for (int n = 0; n < N; ++n) {
    const JointParameters& jp = P.joint[static_cast<std::size_t>(n)];
    const double x_dcn_previous = S.x_dcn[n];  // x_dcn[n](k−1), before the gain
    const SignalRange range_dcn{jp.dcn_range_factor * jp.range_signal.lo, jp.dcn_range_factor * jp.range_signal.hi};
    // The homeostatic Purkinje range (docs/model.md §3.2), from the last tick's x_pc.
    double lambda = 1.0;
    if (jp.purkinje_range_gain > 0.0) {
      if (learn) {
        const double power = S.x_pc.row(n).squaredNorm() / C;
        S.x_pc_power[n] += (power - S.x_pc_power[n]) / jp.purkinje_range_ticks;
      }
      const double half_width = 0.5 * (jp.range_signal.hi - jp.range_signal.lo);
      lambda =
          std::clamp(jp.purkinje_range_gain * std::sqrt(S.x_pc_power[n]) / half_width, jp.purkinje_range_floor, 1.0);
    }
    S.p_scale[n] = lambda;
    const SignalRange range_p{lambda * jp.range_signal.lo, lambda * jp.range_signal.hi};
    double sum_pc = 0.0, sum_mf = 0.0, sum_io = 0.0;
    // No granular prediction (exactly 0): p = 0, and PC–DCN has nothing to act on (docs/model.md §9.3).
    const bool learn_pc_dcn = !(jp.pc_dcn_needs_pf && S.x_pf[n] == 0.0);
    for (int c = 0; c < C; ++c) {
      // io(k − m), m ≥ 2, from the history's ring (block t mod H, valid for m ≤ H + 1); io(k − 1) is S.io.
      const auto io_back = [&](int m) {
        return m == 1 ? S.io(n, c) : S.io_history(n, history_slot(S.ticks - m) * C + c);
      };
      const ChannelParameters& ch = P.at(n, c);
      const IoDcnRule& rule = ch.rule<IoDcnRule>();
      IoPast past{io_back(rule.agreement_lag), S.io(n, c)};
      // docs/model.md §9.3: r(k) from Δ(k) and Δ(k−2); only a learning tick reads it or moves its means.
      if (learn && rule.oscillation_penalty > 0.0) {
        IoTurnover t{S.io_turnover(n, 2 * c), S.io_turnover(n, 2 * c + 1)};
        past.turnover = rule.turnover(t, nsym(errors(n, c), ch.range_io) - S.io(n, c), io_back(2) - io_back(3));
        S.io_turnover(n, 2 * c) = t.product;
        S.io_turnover(n, 2 * c + 1) = t.power;
      }
      if (H > 0) S.io_history(n, history_slot(S.ticks - 1) * C + c) = S.io(n, c);  // io(k−1) joins the history
      MicrocircuitWeights w;
      for (std::size_t r = 0; r < w.size(); ++r) w[r] = S.weights[r](n, c);
      const MicrocircuitSignals m = microcircuit_step(ch, range_p, range_dcn, bound, learn, errors(n, c), S.x_pf[n],
                                                      teach[n], x_dcn_previous, past, w, learn_pc_dcn);
      for (std::size_t r = 0; r < w.size(); ++r) S.weights[r](n, c) = w[r];
      S.io(n, c) = m.io;
      S.x_pc(n, c) = m.x_pc;
      S.p(n, c) = m.p;
      S.d(n, c) = m.d;
      S.x_pcdcn(n, c) = m.x_pcdcn;
      S.x_mfdcn(n, c) = m.x_mfdcn;
      S.x_iodcn(n, c) = m.x_iodcn;
      sum_pc += m.x_pcdcn;
      sum_mf += m.x_mfdcn;
      sum_io += m.x_iodcn;
    }
    if (learn) bound_nuclear_weights(jp, n);
    // (3) Deep cerebellar nuclei.
    S.dcn_pc[n] = P.pc_on ? sum_pc : 0.0;
    S.dcn_mf[n] = P.mf_on ? sum_mf : 0.0;
    S.dcn_io[n] = P.io_on ? sum_io : 0.0;
    S.x_dcn[n] = dcn_output(P.dcn, S.dcn_pc[n], S.dcn_mf[n], S.dcn_io[n]);
    S.output[n] = jp.output_gain * S.x_dcn[n];
    S.units[n] = layer_ ? layer_->units(n) : 0;
  }
  output = S.output;
  ++S.ticks;
  return status;
}

}  // namespace mcnn::cerebellum
