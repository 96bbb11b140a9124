#pragma once
/// @file
/// Parallel-fibre → Purkinje-cell plasticity (docs/model.md §3.2 step 2; thesis II.2.5–6, Eq. B.14–B.15).

#include "mcnn/cerebellum/rule_power.hpp"
#include "mcnn/io/field_table.hpp"

#include <cmath>
#include <string_view>
#include <tuple>

namespace mcnn::cerebellum {

/// Δw_pfpc = LTP / (1 + |io|)^α − LTD · |io|, io ∈ [−1, 1] the normalised inferior-olive signal.
/// With LTP = LTD and α = 170 the change is positive while |io| < ≈ 0.0226 and negative above:
/// small errors potentiate, larger ones depress.
struct PfPcRule {
  static constexpr std::string_view name = "pf_pc";     ///< key in files: plasticity.pf_pc
  static constexpr std::string_view weight = "w_pfpc";  ///< name of its weight in the state and in CSV columns
  double ltp = 1e-3;                                    ///< long-term potentiation maximum (Appendix B)
  double ltd = 1e-3;                                    ///< long-term depression maximum (Appendix B)
  double alpha = 170;                                   ///< decay exponent α ≥ 0 (Appendix B)

  /// Parameters, per joint and channel (docs/model.md §3).
  static constexpr auto fields() {
    using R = PfPcRule;
    return std::make_tuple(io::field("ltp", &R::ltp, "long-term potentiation maximum", "", io::non_negative),
                           io::field("ltd", &R::ltd, "long-term depression maximum", "", io::non_negative),
                           io::field("alpha", &R::alpha, "decay exponent α of the potentiation", "", io::non_negative));
  }

  double delta(double io) const {
    const double a = std::abs(io);
    return ltp / rule_power(1.0 + a, alpha) - ltd * a;
  }
};

}  // namespace mcnn::cerebellum
