#pragma once
/// @file
/// Mossy-fibre → deep-cerebellar-nuclei plasticity (SPEC §5.3 step 5; thesis II.2.8).

#include <cmath>

namespace mcnn::cerebellum {

/// Δw_mfdcn = LTP / (1 + |p|)^α − LTD · |p|, p = Nsym(x_pc). With LTP = LTD and α = 2 the change
/// is positive while |p| < ≈ 0.466: the mossy-fibre path strengthens while the Purkinje cell is quiet.
struct MfDcnRule {
  double ltp = 1e-4;  ///< (Appendix B)
  double ltd = 1e-4;  ///< (Appendix B)
  double alpha = 2;   ///< (Appendix B)

  double delta(double p) const {
    const double a = std::abs(p);
    return ltp / std::pow(1.0 + a, alpha) - ltd * a;
  }
};

}  // namespace mcnn::cerebellum
