#pragma once
/// @file
/// Configuration of a Locally Weighted Projection Regression model (the granular layer, docs/model.md §2).
///
/// Names and defaults are those of the reference LWPR library (Klanke, Vijayakumar & Schaal,
/// "A Library for Locally Weighted Projection Regression", JMLR 9:623–626, 2008), so that settings
/// written for it carry over unchanged. The maths they control is in Vijayakumar, D'Souza & Schaal,
/// "Incremental online learning in high dimensions", Neural Computation 17:2602–2634, 2005.

#include "mcnn/io/field_table.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace mcnn::learning {

/// Weighting kernel of a receptive field, a function of the squared Mahalanobis distance
/// q = (x − c)ᵀ D (x − c) of the (normalised) input x from the field's centre c.
enum class Kernel {
  gaussian,  ///< w = exp(−q / 2)
  bisquare,  ///< w = (1 − q / 4)² for q < 4, else 0
};

/// Immutable configuration of an LWPR model with `n_in` inputs and `n_out` outputs.
///
/// Every member has the reference library's default; its meaning, unit and bounds are declared once,
/// in `fields()`, which also drives the YAML reading, `validate()` and the file formats. Matrices given
/// per input dimension (init_D, init_alpha) are n_in × n_in; vectors (norm_in, norm_out) have one
/// entry per input or output.
struct LwprParameters {
  int n_in = 1;
  int n_out = 1;
  Eigen::VectorXd norm_in;
  Eigen::VectorXd norm_out;
  Kernel kernel = Kernel::gaussian;
  bool diag_only = true;
  bool update_D = true;
  bool meta = false;
  double meta_rate = 250.0;
  double penalty = 1e-6;
  Eigen::MatrixXd init_D;
  Eigen::MatrixXd init_alpha;
  double w_gen = 0.1;
  double w_prune = 1.0;
  double init_lambda = 0.999;
  double final_lambda = 0.99999;
  double tau_lambda = 0.9999;
  double init_S2 = 1e-10;
  double add_threshold = 0.5;
  bool untrusted_offsets = false;
  int capacity = 64;
  int max_fields = 0;
  bool nearest_offset = false;
  bool recycle_fields = false;

  static int inputs(const LwprParameters& p) { return p.n_in; }
  static int outputs(const LwprParameters& p) { return p.n_out; }

  /// The field table (docs/model.md §1 for the maths). Its order is the order of the binary format.
  static constexpr auto fields() {
    using P = LwprParameters;
    using io::field;
    using io::sized_field;
    constexpr io::Bounds dims{1.0, 100000.0};
    constexpr io::Bounds unit_open{0.0, 1.0, true, true};
    constexpr io::Bounds unit_lo_open{0.0, 1.0, true, false};
    constexpr io::Bounds unit_closed{0.0, 1.0};
    return std::make_tuple(
        field("n_in", &P::n_in, "number of input dimensions", "", dims),
        field("n_out", &P::n_out, "number of output dimensions; each output has its own set of receptive fields", "",
              dims),
        field("kernel", &P::kernel, "weighting kernel of a receptive field"),
        field("diag_only", &P::diag_only,
              "learn only the diagonal of the distance metric D; off: a full metric D = MᵀM, M upper triangular"),
        field("update_D", &P::update_D, "learn the distance metric by gradient descent on the leave-one-out cost"),
        field("meta", &P::meta, "second-order (IDBD) adaptation of the metric learning rates"),
        field("meta_rate", &P::meta_rate, "learning rate θ of the meta (IDBD) update of log α", "", io::non_negative),
        field("penalty", &P::penalty, "weight γ of the penalty (γ / n_in) Σ D_ij² that keeps metrics from shrinking",
              "", io::non_negative),
        field("w_gen", &P::w_gen, "a sample whose largest activation is <= w_gen becomes the centre of a new field", "",
              unit_open),
        field("w_prune", &P::w_prune, "when two fields are both activated above w_prune, one is removed (1: never)", "",
              io::positive),
        field("init_lambda", &P::init_lambda, "initial forgetting factor λ of a new field or projection", "",
              unit_lo_open),
        field("final_lambda", &P::final_lambda, "asymptotic forgetting factor", "", unit_lo_open),
        field("tau_lambda", &P::tau_lambda, "annealing rate: λ ← τ λ + (1 − τ) final_lambda after every update", "",
              unit_closed),
        field("init_S2", &P::init_S2, "initial Σ w s² of a new projection (regularises the first regression steps)", "",
              io::positive),
        field("add_threshold", &P::add_threshold,
              "a projection is added when the leave-one-out error with r projections falls below add_threshold × "
              "the error with r − 1",
              "", io::positive),
        field("untrusted_offsets", &P::untrusted_offsets,
              "mcnn extension: where no trustworthy field is active, predict the activation-weighted mean of the "
              "offsets β0 of the active untrustworthy fields instead of 0 (false: the reference library)"),
        field("capacity", &P::capacity,
              "receptive fields preallocated per output: updates allocate nothing within it, beyond it the store "
              "grows (reported)",
              "fields", io::at_least_one),
        field("max_fields", &P::max_fields,
              "mcnn extension: at most this many receptive fields per output; a sample that would create one more "
              "creates none, so the work and memory per update stay bounded (0: no limit, the reference library)",
              "fields", io::non_negative)
            .since(2),  // format version 1 lacks it: such files load with 0, as that code behaved
        field("nearest_offset", &P::nearest_offset,
              "mcnn extension: where no field is active enough to predict (and untrusted_offsets finds none), predict "
              "the offset β0 of the nearest trustworthy field instead of 0, as a bounded store needs where it has no "
              "field (false: the reference library)")
            .since(3),  // versions 1 and 2 lack it: such files load with false, as that code behaved
        field("recycle_fields", &P::recycle_fields,
              "mcnn extension, with max_fields: a sample that would create a field in a full store re-initialises "
              "there the untrustworthy field with the fewest updates (none untrustworthy: no field is made), so "
              "that a store filled early can still follow the data (false: no field is made)")
            .since(4),  // versions 1 to 3 lack it: such files load with false, as that code behaved
        sized_field("norm_in", &P::norm_in, &P::inputs,
                    "input scaling: the model works on x_j / norm_in[j]; set it to the input's spread", "",
                    io::positive),
        sized_field("norm_out", &P::norm_out, &P::outputs, "output scaling: the model learns y_i / norm_out[i]", "",
                    io::positive),
        sized_field("init_D", &P::init_D, &P::inputs,
                    "initial distance metric of a new field, symmetric positive definite n_in × n_in (a number d "
                    "means d·I, a list the diagonal)",
                    "", io::any_finite, io::ScalarMeans::identity),
        sized_field("init_alpha", &P::init_alpha, &P::inputs,
                    "initial learning rates α of the metric parameters, n_in × n_in (a number means every entry)", "",
                    io::positive));
  }

  /// Defaults for a model with n_in inputs and n_out outputs.
  static LwprParameters defaults(int n_in, int n_out);

  /// init_D = d·I (d > 0).
  void set_init_D_spherical(double d);
  /// init_D = diag(d) (every d_j > 0, n_in entries).
  void set_init_D_diagonal(const Eigen::VectorXd& d);
  /// init_alpha = a everywhere (a > 0).
  void set_init_alpha(double a);

  /// Throws std::invalid_argument naming the member and the value when any setting is out of
  /// range: dimensions, sizes of the vectors and matrices, init_D symmetric positive definite
  /// (and diagonal when diag_only), positive init_alpha, norm_in and norm_out, 0 < λ's ≤ 1,
  /// 0 ≤ τ ≤ 1, w_gen in (0, 1), w_prune > 0, penalty ≥ 0, init_S2 > 0, add_threshold > 0, capacity ≥ 1,
  /// all finite.
  void validate() const;
};

/// "gaussian" or "bisquare".
std::string to_string(Kernel k);
/// Parses "gaussian" / "bisquare"; throws std::invalid_argument on anything else.
Kernel kernel_from_string(const std::string& name);

}  // namespace mcnn::learning

template <>
struct mcnn::io::EnumNames<mcnn::learning::Kernel> {
  static constexpr std::array<std::pair<std::string_view, learning::Kernel>, 2> values{
      {{"gaussian", learning::Kernel::gaussian}, {"bisquare", learning::Kernel::bisquare}}};
};
