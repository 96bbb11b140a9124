#pragma once
/// @file
/// Purkinje-cell → deep-cerebellar-nuclei plasticity (docs/model.md §3.2 step 4; thesis II.2.7).

#include "mcnn/cerebellum/rule_power.hpp"
#include "mcnn/io/field_table.hpp"

#include <cmath>
#include <string_view>
#include <tuple>

namespace mcnn::cerebellum {

/// Δw_pcdcn = LTP · |p|^α · (1 − 1/(1 + |d|)^α) − LTD · (1 − |p|), with p = Nsym(x_pc) the
/// normalised Purkinje output and d = Nsym(x_dcn(k−1)) the normalised previous DCN output.
/// Potentiation needs both an active Purkinje cell and an active nucleus; an idle Purkinje cell depresses.
struct PcDcnRule {
  static constexpr std::string_view name = "pc_dcn";     ///< key in files: plasticity.pc_dcn
  static constexpr std::string_view weight = "w_pcdcn";  ///< name of its weight in the state and in CSV columns
  double ltp = 1e-4;                                     ///< (Appendix B)
  double ltd = 1e-4;                                     ///< (Appendix B)
  double alpha = 2;                                      ///< (Appendix B)

  /// Parameters, per joint and channel (docs/model.md §3).
  static constexpr auto fields() {
    using R = PcDcnRule;
    return std::make_tuple(io::field("ltp", &R::ltp, "long-term potentiation maximum", "", io::non_negative),
                           io::field("ltd", &R::ltd, "long-term depression maximum", "", io::non_negative),
                           io::field("alpha", &R::alpha, "exponent α", "", io::non_negative));
  }

  double delta(double p, double d) const {
    const double ap = std::abs(p);
    return ltp * rule_power(ap, alpha) * (1.0 - 1.0 / rule_power(1.0 + std::abs(d), alpha)) - ltd * (1.0 - ap);
  }
};

}  // namespace mcnn::cerebellum
