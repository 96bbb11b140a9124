#pragma once
/// @file
/// Mossy-fibre → deep-cerebellar-nuclei plasticity (docs/model.md §3.2 step 5; thesis II.2.8).

#include "mcnn/cerebellum/rule_power.hpp"
#include "mcnn/io/field_table.hpp"

#include <cmath>
#include <string_view>
#include <tuple>

namespace mcnn::cerebellum {

/// Δw_mfdcn = LTP / (1 + |p|)^α − LTD · |p|, p = Nsym(x_pc). With LTP = LTD and α = 2 the change
/// is positive while |p| < ≈ 0.466: the mossy-fibre path strengthens while the Purkinje cell is quiet.
struct MfDcnRule {
  static constexpr std::string_view name = "mf_dcn";     ///< key in files: plasticity.mf_dcn
  static constexpr std::string_view weight = "w_mfdcn";  ///< name of its weight in the state and in CSV columns
  double ltp = 1e-4;                                     ///< (Appendix B)
  double ltd = 1e-4;                                     ///< (Appendix B)
  double alpha = 2;                                      ///< (Appendix B)

  /// Parameters, per joint and channel (docs/model.md §3).
  static constexpr auto fields() {
    using R = MfDcnRule;
    return std::make_tuple(io::field("ltp", &R::ltp, "long-term potentiation maximum", "", io::non_negative),
                           io::field("ltd", &R::ltd, "long-term depression maximum", "", io::non_negative),
                           io::field("alpha", &R::alpha, "decay exponent α of the potentiation", "", io::non_negative));
  }

  double delta(double p) const {
    const double a = std::abs(p);
    return ltp / rule_power(1.0 + a, alpha) - ltd * a;
  }
};

}  // namespace mcnn::cerebellum
