#pragma once
/// @file
/// Purkinje-cell → deep-cerebellar-nuclei plasticity (SPEC §5.3 step 4; thesis II.2.7).

#include <cmath>

namespace mcnn::cerebellum {

/// Δw_pcdcn = LTP · |p|^α · (1 − 1/(1 + |d|)^α) − LTD · (1 − |p|), with p = Nsym(x_pc) the
/// normalised Purkinje output and d = Nsym(x_dcn(k−1)) the normalised previous DCN output.
/// Potentiation needs both an active Purkinje cell and an active nucleus; an idle Purkinje cell depresses.
struct PcDcnRule {
  double ltp = 1e-4;  ///< (Appendix B)
  double ltd = 1e-4;  ///< (Appendix B)
  double alpha = 2;   ///< (Appendix B)

  double delta(double p, double d) const {
    const double ap = std::abs(p);
    return ltp * std::pow(ap, alpha) * (1.0 - 1.0 / std::pow(1.0 + std::abs(d), alpha)) - ltd * (1.0 - ap);
  }
};

}  // namespace mcnn::cerebellum
