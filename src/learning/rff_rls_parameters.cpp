#include "mcnn/learning/rff_rls_parameters.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace mcnn::learning {

RffRlsParameters RffRlsParameters::defaults(int n_in, int n_out) {
  RffRlsParameters p;
  p.n_in = n_in;
  p.n_out = n_out;
  p.length_scale = Eigen::VectorXd::Zero(n_in > 0 ? n_in : 0);
  return p;
}

void RffRlsParameters::validate() const {
  io::check_bounds(*this, "rff_rls ");
  if (features % 2 != 0)
    throw std::invalid_argument(
        fmt::format("rff_rls features must be even: F/2 frequencies, a cos and a sin each (got {})", features));
  if (calibration == 1) throw std::invalid_argument("rff_rls calibration must be 0 (none) or >= 2 samples (got 1)");
  if (length_scale_rule == LengthScaleRule::marginal_likelihood && calibration == 0)
    throw std::invalid_argument(
        "rff_rls length_scale_rule marginal_likelihood fits the calibration samples: calibration must be >= 2 "
        "(got 0)");
  if (calibration == 0) {
    for (Eigen::Index d = 0; d < length_scale.size(); ++d) {
      if (!(length_scale[d] > 0.0))
        throw std::invalid_argument(
            fmt::format("rff_rls length_scale[{}] must be > 0 when calibration is 0: nothing would set it (got {})",
                        d + 1, length_scale[d]));
    }
  }
}

}  // namespace mcnn::learning
