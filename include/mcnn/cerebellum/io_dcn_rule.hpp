#pragma once
/// @file
/// Inferior-olive → deep-cerebellar-nuclei plasticity (docs/model.md §3.2 step 6; thesis II.2.9).

#include "mcnn/io/field_table.hpp"

#include <cmath>
#include <string_view>
#include <tuple>

namespace mcnn::cerebellum {

/// Δw_iodcn = MTP · |io| − MTD / (1 + |io|)^α. With MTP = 1e−4, MTD = 1e−5, α = 100 the change is
/// positive for |io| > ≈ 0.0176: a persistent error grows the error-driven DCN input, no error shrinks it.
/// (The thesis prints MTP and MTD with a minus sign in one footnote; Table C.1 and the authors' code
/// use positive values, as here.)
struct IoDcnRule {
  static constexpr std::string_view name = "io_dcn";     ///< key in files: plasticity.io_dcn
  static constexpr std::string_view weight = "w_iodcn";  ///< name of its weight in the state and in CSV columns
  double mtp = 1e-4;                                     ///< potentiation modulating term (Appendix B)
  double mtd = 1e-5;                                     ///< depression modulating term (Appendix B)
  double alpha = 100;                                    ///< (Appendix B)

  /// Parameters, per joint and channel (docs/model.md §3).
  static constexpr auto fields() {
    using R = IoDcnRule;
    return std::make_tuple(io::field("mtp", &R::mtp, "potentiation modulating term", "", io::non_negative),
                           io::field("mtd", &R::mtd, "depression modulating term", "", io::non_negative),
                           io::field("alpha", &R::alpha, "decay exponent α of the depression", "", io::non_negative));
  }

  double delta(double io) const {
    const double a = std::abs(io);
    return mtp * a - mtd / std::pow(1.0 + a, alpha);
  }
};

}  // namespace mcnn::cerebellum
