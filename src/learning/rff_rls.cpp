#include "mcnn/learning/rff_rls.hpp"

#include "ard_marginal_likelihood.hpp"
#include "io/binary_archive.hpp"
#include "mcnn/io/atomic_file.hpp"
#include "mcnn/io/field_archive.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <new>
#include <random>
#include <stdexcept>

namespace mcnn::learning {

namespace {

constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'R', 'F', 'F', '\0'};
constexpr std::int32_t kBinaryVersion = 5;  // 2: length_scale_rule, likelihood_iterations; 3: the rule applied;
                                            // 4: calibration_predictor and its state; 5: likelihood_samples
/// The oldest version read: version 3 files are version 4 without `calibration_predictor` (mean).
constexpr std::int32_t kOldestBinaryVersion = 3;

/// Pairs of calibration samples used by the median heuristic at most (a fixed bound on its work).
constexpr Eigen::Index kMaxPairs = 50000;

/// A standard normal draw from 64-bit words of mt19937_64 (Box–Muller), the same on every platform.
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : rng_(seed) {}
  double next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    constexpr double kTwoPi = 6.283185307179586476925286766559;
    const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
    const double u2 = static_cast<double>(rng_() >> 11) * 0x1.0p-53;          // [0, 1)
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(kTwoPi * u2);
    has_spare_ = true;
    return r * std::cos(kTwoPi * u2);
  }

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Spread of a sample: its standard deviation, or 1 where it is 0 (a constant signal).
template <class Row>
double spread(const Row& v) {
  const double mean = v.mean();
  const double sd = std::sqrt((v.array() - mean).square().mean());
  return sd > 1e-9 * std::max(1.0, std::abs(mean)) ? sd : 1.0;
}

bool finite(const Eigen::Ref<const Eigen::VectorXd>& v) noexcept { return v.allFinite(); }

/// Inputs D of the linear calibration predictor, or 0 when it is not used.
int linear_size(const RffRlsParameters& p) {
  return p.calibration > 0 && p.calibration_predictor == CalibrationPredictor::linear ? p.n_in : 0;
}

}  // namespace

RffRls::RffRls(RffRlsParameters params) : params_(std::move(params)) {
  params_.validate();
  const int D = params_.n_in, N = params_.n_out, F = params_.features, H = F / 2, B = params_.calibration;
  omega_.resize(H, D);
  NormalSource normal(static_cast<std::uint64_t>(params_.seed));
  for (int j = 0; j < H; ++j)  // row by row: the first frequencies do not depend on F
    for (int d = 0; d < D; ++d) omega_(j, d) = normal.next();
  omega_l_ = Eigen::MatrixXd::Zero(H, D);
  const double ridge = params_.noise * params_.noise;
  factor_ = params_.solver == RlsSolver::cholesky ? Eigen::MatrixXd(std::sqrt(ridge) * Eigen::MatrixXd::Identity(F, F))
                                                  : Eigen::MatrixXd((1.0 / ridge) * Eigen::MatrixXd::Identity(F, F));
  W_ = Eigen::MatrixXd::Zero(F, N);
  length_scale_ = params_.length_scale;
  y_mean_ = Eigen::VectorXd::Zero(N);
  y_scale_ = Eigen::VectorXd::Ones(N);
  cal_x_ = Eigen::MatrixXd::Zero(D, B);
  cal_y_ = Eigen::MatrixXd::Zero(N, B);
  const Eigen::Index all_pairs = static_cast<Eigen::Index>(B) * (B - 1) / 2;
  pair_distances_ = Eigen::VectorXd::Zero(std::min(all_pairs, kMaxPairs));
  phi_ = Eigen::VectorXd::Zero(F);
  angle_ = Eigen::VectorXd::Zero(H);
  gain_ = Eigen::VectorXd::Zero(F);
  v_ = Eigen::VectorXd::Zero(F);
  ytil_ = Eigen::VectorXd::Zero(N);
  spread_ = Eigen::VectorXd::Ones(D);
  const int L = linear_size(params_);
  linear_P_ = Eigen::MatrixXd::Identity(L, L);
  linear_V_ = Eigen::MatrixXd::Zero(L, N);
  linear_x_mean_ = Eigen::VectorXd::Zero(L);
  linear_delta_ = Eigen::VectorXd::Zero(L);
  linear_gain_ = Eigen::VectorXd::Zero(L);
  if (B == 0) {
    omega_l_ = omega_ * length_scale_.cwiseInverse().asDiagonal();
    calibrated_ = true;
  }
}

void RffRls::compute_features(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& phi) const noexcept {
  const Eigen::Index H = angle_.size();
  const double c = std::sqrt(2.0 / static_cast<double>(params_.features));
  angle_.noalias() = omega_l_ * x;
  phi.head(H) = c * angle_.array().cos();
  phi.tail(H) = c * angle_.array().sin();
}

void RffRls::finish_calibration() noexcept {
  const int B = params_.calibration, D = params_.n_in;
  for (int i = 0; i < params_.n_out; ++i) {
    y_mean_[i] = cal_y_.row(i).mean();
    y_scale_[i] = spread(cal_y_.row(i));
  }
  for (int d = 0; d < D; ++d) spread_[d] = spread(cal_x_.row(d));
  const auto distance = [&](int i, int j) {  // between standardised samples
    return (cal_x_.col(i) - cal_x_.col(j)).cwiseQuotient(spread_).norm();
  };
  // Median of the distances: all pairs, or pairs (i, i + k mod B) for k = 1, 2, ... up to kMaxPairs.
  const Eigen::Index all_pairs = static_cast<Eigen::Index>(B) * (B - 1) / 2;
  Eigen::Index count = 0;
  if (all_pairs <= kMaxPairs) {
    for (int i = 0; i < B; ++i)
      for (int j = i + 1; j < B; ++j) pair_distances_[count++] = distance(i, j);
  } else {
    for (int k = 1; count < pair_distances_.size(); ++k)
      for (int i = 0; i < B && count < pair_distances_.size(); ++i) pair_distances_[count++] = distance(i, (i + k) % B);
  }
  double median = 1.0;
  if (count > 0) {
    double* begin = pair_distances_.data();
    std::nth_element(begin, begin + count / 2, begin + count);
    if (begin[count / 2] > 0.0) median = begin[count / 2];
  }
  // The scales the user left at 0 are set by the rule (no mask: the given ones are params_.length_scale's).
  const auto is_free = [&](int d) { return !(params_.length_scale[d] > 0.0); };
  for (int d = 0; d < D; ++d)
    if (is_free(d)) length_scale_[d] = params_.median_factor * median * spread_[d];
  if (params_.length_scale_rule == LengthScaleRule::marginal_likelihood) {
    // docs/model.md §2.3: from the median rule's values, on the standardised samples. Set-up work
    // (B × B matrices); should memory run out, the median rule's values stay, and
    // length_scale_rule_applied() says so.
    try {
      // Every s-th stored sample, s = ⌈B / M⌉, so that at most M samples spread over the whole window.
      const int M = params_.likelihood_samples;
      const int stride = M > 0 && M < B ? (B + M - 1) / M : 1;
      const int used = (B + stride - 1) / stride;
      const auto columns = Eigen::seqN(0, used, stride);
      const Eigen::MatrixXd Z = spread_.cwiseInverse().asDiagonal() * cal_x_(Eigen::all, columns);
      const Eigen::MatrixXd Y =
          y_scale_.cwiseInverse().asDiagonal() * (cal_y_(Eigen::all, columns).colwise() - y_mean_);
      Eigen::VectorXd theta(D + 2);
      theta.head(D) = length_scale_.cwiseQuotient(spread_).array().log().matrix();
      theta[D] = 0.0;
      theta[D + 1] = std::log(params_.noise);
      Eigen::Array<bool, Eigen::Dynamic, 1> free = Eigen::Array<bool, Eigen::Dynamic, 1>::Constant(D + 2, true);
      for (int d = 0; d < D; ++d) free[d] = is_free(d);
      theta = detail::fit_ard(Z, Y, theta, free, params_.likelihood_iterations);
      for (int d = 0; d < D; ++d)
        if (free[d]) length_scale_[d] = std::exp(theta[d]) * spread_[d];
    } catch (const std::bad_alloc&) {
      likelihood_fit_failed_ = true;
    }
  }
  omega_l_ = omega_ * length_scale_.cwiseInverse().asDiagonal();
  calibrated_ = true;
}

void RffRls::learn_linear(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  // Sample t (1-based) of the centred ridge regression, before x̄, ȳ take it in: with δ = x − x̄ and
  // c = (t−1)/t, the scatter S grows by c δδᵀ and S_xy by c δ (y − ȳ)ᵀ; P = (S + I)⁻¹ follows by
  // the inversion lemma and V = P S_xy by k = c Pδ / (1 + c δᵀPδ): P ← P − k (Pδ)ᵀ,
  // V ← V + k (y − ȳ − Vᵀδ)ᵀ. The running means are updated by the caller (ȳ) and here (x̄).
  const double t = static_cast<double>(cal_count_);
  const double c = (t - 1.0) / t;
  linear_delta_ = x - linear_x_mean_;
  linear_x_mean_ += linear_delta_ / t;
  if (c == 0.0) return;  // the first sample: no scatter yet
  linear_gain_.noalias() = linear_P_.selfadjointView<Eigen::Lower>() * linear_delta_;  // Pδ
  const double denom = 1.0 + c * linear_delta_.dot(linear_gain_);
  linear_P_.selfadjointView<Eigen::Lower>().rankUpdate(linear_gain_, -c / denom);
  linear_gain_ *= c / denom;  // k
  ytil_ = y - y_mean_;
  ytil_.noalias() -= linear_V_.transpose() * linear_delta_;
  linear_V_.noalias() += linear_gain_ * ytil_.transpose();
}

void RffRls::learn(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  compute_features(x, phi_);
  ytil_ = (y - y_mean_).cwiseQuotient(y_scale_);
  ytil_.noalias() -= W_.transpose() * phi_;  // the a-priori error e = ỹ − Wᵀφ
  const double beta = params_.forgetting;
  const Eigen::Index F = phi_.size();
  if (params_.solver == RlsSolver::cholesky) {
    // A' = β A + φφᵀ: rank-1 update of √β L, column by column (L lower, column-major).
    const double sb = std::sqrt(beta);
    v_ = phi_;
    for (Eigen::Index k = 0; k < F; ++k) {
      const double lkk = sb * factor_(k, k);
      const double r = std::hypot(lkk, v_[k]);
      const double c = r / lkk, s = v_[k] / lkk;
      factor_(k, k) = r;
      const Eigen::Index m = F - k - 1;
      if (m == 0) break;
      auto col = factor_.col(k).tail(m);
      auto rest = v_.tail(m);
      col = (sb * col + s * rest) / c;
      rest = c * rest - s * col;
    }
    gain_ = phi_;  // A'⁻¹ φ = L⁻ᵀ L⁻¹ φ
    factor_.triangularView<Eigen::Lower>().solveInPlace(gain_);
    factor_.triangularView<Eigen::Lower>().transpose().solveInPlace(gain_);
  } else {
    // P' = (P − Pφ (Pφ)ᵀ / (β + φᵀPφ)) / β, on the lower triangle; gain = Pφ / (β + φᵀPφ).
    gain_.noalias() = factor_.selfadjointView<Eigen::Lower>() * phi_;
    const double denom = beta + phi_.dot(gain_);
    factor_.selfadjointView<Eigen::Lower>().rankUpdate(gain_, -1.0 / denom);
    if (beta != 1.0) factor_.triangularView<Eigen::Lower>() *= 1.0 / beta;
    gain_ /= denom;
  }
  W_.noalias() += gain_ * ytil_.transpose();
  ++learned_;
}

LwprStatus RffRls::update(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& y) noexcept {
  if (x.size() != params_.n_in) return LwprStatus::wrong_input_size;
  if (y.size() != params_.n_out) return LwprStatus::wrong_output_size;
  if (!finite(x)) return LwprStatus::non_finite_input;
  if (!finite(y)) return LwprStatus::non_finite_output;
  ++updates_;
  if (!calibrated_) {
    cal_x_.col(cal_count_) = x;
    cal_y_.col(cal_count_) = y;
    ++cal_count_;
    if (linear_V_.size() > 0) learn_linear(x, y);
    y_mean_ += (y - y_mean_) / static_cast<double>(cal_count_);  // the running mean
    if (cal_count_ == params_.calibration) finish_calibration();
    return LwprStatus::ok;
  }
  learn(x, y);
  if (replayed_ < cal_count_) {
    learn(cal_x_.col(replayed_), cal_y_.col(replayed_));
    ++replayed_;
  }
  return LwprStatus::ok;
}

LwprStatus RffRls::predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const noexcept {
  if (x.size() != params_.n_in) return LwprStatus::wrong_input_size;
  if (y.size() != params_.n_out) return LwprStatus::wrong_output_size;
  if (!finite(x)) return LwprStatus::non_finite_input;
  if (!calibrated_) {
    y = y_mean_;
    if (linear_V_.size() > 0) {
      linear_delta_ = x - linear_x_mean_;
      y.noalias() += linear_V_.transpose() * linear_delta_;
    }
    return LwprStatus::ok;
  }
  compute_features(x, phi_);
  y.noalias() = W_.transpose() * phi_;
  y = y_mean_ + y.cwiseProduct(y_scale_);
  return LwprStatus::ok;
}

Eigen::VectorXd RffRls::features(const Eigen::VectorXd& x) const {
  if (!calibrated_) throw std::logic_error("rff_rls: features are defined once the calibration is complete");
  if (x.size() != params_.n_in) throw std::invalid_argument("rff_rls: features of an input of the wrong size");
  Eigen::VectorXd phi(params_.features);
  compute_features(x, phi);
  return phi;
}

Eigen::MatrixXd RffRls::gram() const {
  if (params_.solver == RlsSolver::cholesky) {
    const Eigen::MatrixXd L = factor_.triangularView<Eigen::Lower>();
    return L * L.transpose();
  }
  const Eigen::MatrixXd P = factor_.selfadjointView<Eigen::Lower>();
  return P.inverse();
}

std::size_t RffRls::allocated_bytes() const noexcept {
  const auto n = [](const auto& m) { return static_cast<std::size_t>(m.size()); };
  return sizeof(double) *
         (n(omega_) + n(omega_l_) + n(factor_) + n(W_) + n(length_scale_) + n(y_mean_) + n(y_scale_) + n(cal_x_) +
          n(cal_y_) + n(pair_distances_) + n(linear_P_) + n(linear_V_) + n(linear_x_mean_) + n(linear_delta_) +
          n(linear_gain_) + n(phi_) + n(angle_) + n(gain_) + n(v_) + n(ytil_) + n(spread_));
}

/// The learned state, in the order of the binary format (after the parameters).
template <class A, class M>
void describe_rff_state(A& a, M& m) {
  const RffRlsParameters& p = m.params_;
  const int D = p.n_in, N = p.n_out, F = p.features, B = p.calibration;
  a.scalar("calibrated", m.calibrated_);
  a.scalar("likelihood_fit_failed", m.likelihood_fit_failed_);
  a.scalar("calibration_count", m.cal_count_);
  a.scalar("replayed", m.replayed_);
  a.scalar("learned", m.learned_);
  a.scalar("updates", m.updates_);
  a.vector("length_scale_in_use", m.length_scale_, D);
  a.vector("output_mean", m.y_mean_, N);
  a.vector("output_scale", m.y_scale_, N);
  a.matrix("omega_scaled", m.omega_l_, F / 2, D);
  a.matrix("factor", m.factor_, F, F);
  a.matrix("weights", m.W_, F, N);
  a.matrix("calibration_inputs", m.cal_x_, D, B);
  a.matrix("calibration_outputs", m.cal_y_, N, B);
  const int L = linear_size(p);
  a.vector("linear_predictor_input_mean", m.linear_x_mean_, L);
  a.matrix("linear_predictor_inverse", m.linear_P_, L, L);
  a.matrix("linear_predictor_weights", m.linear_V_, L, N);
}

std::string RffRls::to_binary() const {
  io::detail::BinaryWriter w;
  RffRlsParameters p = params_;
  io::describe_fields<io::detail::FormatError>(w, p);
  RffRls& self = const_cast<RffRls&>(*this);  // the writer only reads
  describe_rff_state(w, self);
  return io::detail::seal(kMagic, kBinaryVersion, w.out);
}

RffRls RffRls::from_binary(const std::string& bytes, const std::string& where) {
  try {
    std::int32_t version = 0;
    const std::string payload =
        io::detail::unseal(bytes, kMagic, kOldestBinaryVersion, kBinaryVersion, "random-feature RLS model", version);
    io::detail::BinaryReader r(payload.data(), payload.size());
    // Version 3 lacks calibration_predictor (Field::since): such a file was written with mean, the
    // default then, whose state is empty; later versions store it. Likewise likelihood_samples
    // (version 5).
    RffRlsParameters p;
    p.calibration_predictor = CalibrationPredictor::mean;
    p.likelihood_samples = 0;  // versions before 5 lack it: their fit used all B samples
    io::describe_fields<io::detail::FormatError>(r, p, version);
    try {
      p.validate();
    } catch (const std::invalid_argument& e) {
      throw io::detail::FormatError(e.what());
    }
    RffRls m(p);
    describe_rff_state(r, m);
    if (r.position() != payload.size()) throw io::detail::FormatError("trailing bytes after the model");
    const int B = p.calibration;
    if (m.cal_count_ < 0 || m.cal_count_ > B || m.replayed_ < 0 || m.replayed_ > m.cal_count_ ||
        m.calibrated_ != (m.cal_count_ == B) || m.learned_ < 0 || m.updates_ < m.learned_ - m.replayed_)
      throw io::detail::FormatError("inconsistent sample counters");
    if (m.calibrated_ && !(m.length_scale_.minCoeff() > 0.0))
      throw io::detail::FormatError("a calibrated model has a length scale <= 0");
    if (!(m.y_scale_.minCoeff() > 0.0)) throw io::detail::FormatError("an output scale is <= 0");
    if (p.solver == RlsSolver::cholesky && !(m.factor_.diagonal().minCoeff() > 0.0))
      throw io::detail::FormatError("the Cholesky factor has a diagonal entry <= 0");
    if (!m.calibrated_) m.omega_l_.setZero();
    return m;
  } catch (const io::detail::FormatError& e) {
    throw std::runtime_error(fmt::format("{}: {}", where, e.what()));
  }
}

void RffRls::save(const std::string& path) const { io::write_file_atomically(path, to_binary()); }

RffRls RffRls::load(const std::string& path) { return from_binary(io::read_file(path), path); }

}  // namespace mcnn::learning
