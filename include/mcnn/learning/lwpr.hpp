#pragma once
/// @file
/// Locally Weighted Projection Regression (Vijayakumar, D'Souza & Schaal 2005), the granular layer of
/// the cerebellar circuit (docs/model.md §2), written for mcnn.
///
/// Each output i has its own set of receptive fields k, each a local linear model
///   ŷ_k(x) = β0_k + Σ_r β_r,k s_r,k,   s_r,k = u_r,kᵀ z_r,k,   z_1 = x − x̄_k,  z_{r+1} = z_r − s_r p_r
/// fitted by incremental weighted partial least squares, and weighted by the kernel
/// w_k(x) = K((x − c_k)ᵀ D_k (x − c_k)). The prediction is ŷ(x) = Σ_k w_k ŷ_k / Σ_k w_k over the
/// trustworthy fields with w_k > cutoff. All of it runs on normalised data x / norm_in, y / norm_out.
///
/// What the reference library (Klanke & Vijayakumar's LWPR, JMLR 2008) does per update, mcnn does too:
/// weighted means; incremental PLS with the leave-one-out errors of 1…R projections and a new
/// projection when e²_cv(R) < add_threshold · e²_cv(R−1); forgetting λ ← τλ + (1 − τ) λ_final;
/// creation of a field at x when max_k w_k ≤ w_gen (copying metric and offset of the nearest field
/// when it is trustworthy and w > w_gen/10); pruning when the two most active fields both exceed
/// w_prune; gradient descent on the leave-one-out cost with penalty for the metric D = MᵀM, with
/// optional IDBD meta-learning of the rates and the same safety limits (|ΔM| ≤ 0.1 max|M|, else the
/// rate is halved; log-rates in [−10, 10]).
///
/// Deliberate differences from the reference library:
///  - Pruning removes the *narrower* field of the pair (larger trace of D), as the library's
///    documentation and Matlab code say; its C code removes the wider one.
///  - The metric-step limit is applied to |ΔM| (the C code checks only positive steps).
///  - The decay factor of the IDBD trace, 1 − α ∂²J/∂M², is clamped to [0, 1] (the C code clamps it at
///    0 only; above 1, where the cost is locally concave, the trace grows until it overflows).
///  - Far fields cost no exp(): the kernel is evaluated only where it can exceed the cutoff.
///  - Each field caches its effective slope, so prediction is one dot product per active field.
///  - A field whose statistics became non-finite (only possible with inputs near the limits of
///    double) is re-initialised at its centre instead of poisoning predictions; see `field_resets()`.
///
/// Real-time contract: `update` and the `predict*` calls allocate nothing, take no lock, do no I/O
/// and do not throw, as long as no output exceeds `LwprParameters::capacity` fields; the work per call
/// is O(K·n) for the scan plus O(K_active·R·n) (diagonal metric) for the K_active fields the input
/// activates. Invalid input is rejected with a status and leaves the model untouched.
/// A model is not safe to use from two threads at once (predict uses a scratch workspace).

#include "mcnn/learning/lwpr_parameters.hpp"
#include "mcnn/learning/lwpr_status.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>

namespace mcnn::learning {

struct LwprState;  // all mutable state (receptive fields, statistics, workspace); see src/learning/lwpr_state.hpp

/// Read-only summary of one receptive field, in the caller's (unnormalised) input units.
struct ReceptiveFieldSummary {
  Eigen::VectorXd center;    ///< c ⊙ norm_in
  Eigen::MatrixXd metric;    ///< distance metric D in input units: D_ij / (norm_in_i · norm_in_j)
  Eigen::VectorXd slope;     ///< ∂ŷ_k/∂x of the local model, in output units per input unit
  double offset = 0.0;       ///< β0 · norm_out, the local model's value at its input mean
  Eigen::VectorXd mean_x;    ///< weighted input mean x̄ ⊙ norm_in
  int projections = 0;       ///< number of PLS projections R
  double n_data = 0.0;       ///< forgetting-weighted number of updates of the first projection
  bool trustworthy = false;  ///< used in predictions (more than 2·n_in updates)
};

/// An LWPR model: immutable `LwprParameters` plus preallocated mutable state.
class Lwpr {
 public:
  /// Builds an empty model. Throws std::invalid_argument when `params.validate()` fails.
  explicit Lwpr(LwprParameters params);
  ~Lwpr();
  Lwpr(const Lwpr& other);
  Lwpr& operator=(const Lwpr& other);
  Lwpr(Lwpr&& other) noexcept;
  Lwpr& operator=(Lwpr&& other) noexcept;

  /// The configuration in use.
  const LwprParameters& parameters() const noexcept;
  /// Replaces the settings while keeping what was learned, as the reference library's setters do: they
  /// take effect from the next update (init_D, init_alpha and init_lambda for fields created from
  /// then on). n_in and n_out must stay, and so must diag_only once the model has data (the metric
  /// storage depends on it); norm_in / norm_out changed after training rescale what the fields mean,
  /// as in the reference. Validates first: on std::invalid_argument the model is unchanged. Not real-time.
  void set_parameters(LwprParameters params);
  int n_in() const noexcept;
  int n_out() const noexcept;

  /// One online learning step on the sample (x, y), x ∈ R^n_in, y ∈ R^n_out (see the file comment).
  /// Real-time safe (see above). Returns `ok`, `capacity_grown`, or a rejection code.
  [[nodiscard]] LwprStatus update(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& y) noexcept;

  /// update(x, y), then ŷ(x) of the updated model into `y_after` (n_out entries): bit for bit what
  /// predict(x, y_after) with the default cutoff returns after the update, at less cost (the update's
  /// field scan is reused; a tick that creates, prunes or repairs a field runs the full predict()).
  /// Real-time safe.
  [[nodiscard]] LwprStatus update(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& y,
                                  Eigen::Ref<Eigen::VectorXd> y_after) noexcept;

  /// ŷ(x) into `y` (n_out entries). Fields with w ≤ cutoff are ignored; an output with no active
  /// trustworthy field predicts 0. Real-time safe.
  [[nodiscard]] LwprStatus predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                                   double cutoff = 0.001) const noexcept;

  /// ŷ(x) and the largest activation max_k w_k(x) per output (`max_w`, n_out entries).
  [[nodiscard]] LwprStatus predict(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y,
                                   Eigen::Ref<Eigen::VectorXd> max_w, double cutoff) const noexcept;

  /// ŷ(x) and its confidence bound σ (predictive standard deviation, output units) per output,
  /// defined as in the reference library:
  ///   σ² = (Σ_k w_k σ_k² + Σ_k w_k (ŷ_k − ŷ)²) / (Σ_k w_k)²,
  ///   σ_k² = e²_cv,k / (W_k − Σ w² s²/SS) · (1 + w_k Σ_r s_r² / SS_r).
  /// σ = +∞ where no field is active.
  [[nodiscard]] LwprStatus predict_with_confidence(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                   Eigen::Ref<Eigen::VectorXd> y, Eigen::Ref<Eigen::VectorXd> sigma,
                                                   double cutoff = 0.001) const noexcept;

  /// ŷ(x) and the analytic Jacobian J = ∂ŷ/∂x (n_out × n_in, output units per input unit):
  ///   ∂ŷ/∂x = (Σ_k (ŷ_k ∂w_k/∂x + w_k ∂ŷ_k/∂x) − ŷ Σ_k ∂w_k/∂x) / Σ_k w_k.
  [[nodiscard]] LwprStatus predict_with_jacobian(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                 Eigen::Ref<Eigen::VectorXd> y, Eigen::Ref<Eigen::MatrixXd> jacobian,
                                                 double cutoff = 0.001) const noexcept;

  /// Number of receptive fields of output `out` (0-based).
  int num_receptive_fields(int out) const;
  /// Receptive fields removed by pruning so far, for output `out`.
  std::int64_t num_pruned(int out) const;
  /// Total number of update() calls that were accepted.
  std::int64_t n_data() const noexcept;
  /// How many times a field store had to grow beyond the preallocated capacity.
  std::int64_t capacity_growths() const noexcept;
  /// How many fields were re-initialised because their statistics became non-finite.
  std::int64_t field_resets() const noexcept;
  /// Summary of field k of output out (allocates; not for the control loop).
  ReceptiveFieldSummary receptive_field(int out, int k) const;

  /// Writes the whole model to `path` atomically (temporary file, then rename). The format is JSON
  /// when the path ends in ".json", else the versioned binary format. Throws std::runtime_error
  /// naming the path on failure; an existing file is then left as it was.
  void save(const std::string& path) const;
  /// Writes the versioned binary format (little-endian, checksummed) atomically.
  void save_binary(const std::string& path) const;
  /// Writes the readable JSON format atomically; doubles round-trip exactly.
  void save_json(const std::string& path) const;
  /// The binary format as bytes (what save_binary writes), e.g. to embed a model in another file.
  std::string to_binary() const;
  /// Parses bytes from `to_binary` (or a JSON document); `where` names the source in error messages.
  static Lwpr from_binary(const std::string& bytes, const std::string& where);
  /// Reads a model written by `save*` (format detected from the content). Throws std::runtime_error
  /// naming the file and the problem for a missing, truncated or corrupt file or a wrong version.
  static Lwpr load(const std::string& path);
  /// Replaces this model by the one in `path`, which must have the same n_in and n_out. On any
  /// error this model is left untouched and std::runtime_error names the problem.
  void load_into(const std::string& path);

  /// The memory a model with parameters `p` preallocates [bytes], before it exists: n_out × capacity
  /// receptive fields of (5 + 14 n + 4 n² + 4 n_M) doubles (n = n_in; n_M = n, or n(n+1)/2 for a full
  /// metric), n × n workspaces (with the set-up's transient factorisation of init_D) and 8 KiB of fixed
  /// parts. In double, so that any size can be asked about.
  static double preallocated_bytes(const LwprParameters& p) noexcept;

  /// Access to the internal state, for the serialisation code and white-box tests.
  const LwprState& state() const noexcept { return *state_; }
  LwprState& state() noexcept { return *state_; }

 private:
  explicit Lwpr(std::unique_ptr<LwprState> state);
  /// The two update()s: y_after null, or the prediction after the update (see update(x, y, y_after)).
  LwprStatus update_impl(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& y,
                         Eigen::Ref<Eigen::VectorXd>* y_after) noexcept;
  friend Lwpr lwpr_from_state(std::unique_ptr<LwprState> state);
  std::unique_ptr<LwprState> state_;
};

}  // namespace mcnn::learning
