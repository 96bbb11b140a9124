#include "mcnn/learning/lwpr_parameters.hpp"

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace mcnn::learning {

LwprParameters LwprParameters::defaults(int n_in, int n_out) {
  if (n_in < 1 || n_out < 1) {
    throw std::invalid_argument(
        fmt::format("LwprParameters: n_in and n_out must be >= 1 (got n_in={}, n_out={})", n_in, n_out));
  }
  LwprParameters p;
  p.n_in = n_in;
  p.n_out = n_out;
  p.norm_in = Eigen::VectorXd::Ones(n_in);
  p.norm_out = Eigen::VectorXd::Ones(n_out);
  p.init_D = 25.0 * Eigen::MatrixXd::Identity(n_in, n_in);
  p.init_alpha = Eigen::MatrixXd::Constant(n_in, n_in, 50.0);
  return p;
}

void LwprParameters::set_init_D_spherical(double d) {
  if (!(d > 0.0) || !std::isfinite(d)) {
    throw std::invalid_argument(fmt::format("init_D: spherical value must be finite and > 0 (got {})", d));
  }
  init_D = d * Eigen::MatrixXd::Identity(n_in, n_in);
}

void LwprParameters::set_init_D_diagonal(const Eigen::VectorXd& d) {
  if (d.size() != n_in) {
    throw std::invalid_argument(fmt::format("init_D: expected {} diagonal entries, got {}", n_in, d.size()));
  }
  for (Eigen::Index j = 0; j < d.size(); ++j) {
    if (!(d[j] > 0.0) || !std::isfinite(d[j])) {
      throw std::invalid_argument(
          fmt::format("init_D: diagonal entry {} must be finite and > 0 (got {})", j + 1, d[j]));
    }
  }
  init_D = d.asDiagonal();
}

void LwprParameters::set_init_alpha(double a) {
  if (!(a > 0.0) || !std::isfinite(a)) {
    throw std::invalid_argument(fmt::format("init_alpha: must be finite and > 0 (got {})", a));
  }
  init_alpha = Eigen::MatrixXd::Constant(n_in, n_in, a);
}

namespace {
void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument("LWPR parameter " + message);
}
bool finite(double v) { return std::isfinite(v); }
}  // namespace

void LwprParameters::validate() const {
  require(n_in >= 1, fmt::format("n_in must be >= 1 (got {})", n_in));
  require(n_out >= 1, fmt::format("n_out must be >= 1 (got {})", n_out));
  require(norm_in.size() == n_in, fmt::format("norm_in: expected {} entries, got {}", n_in, norm_in.size()));
  require(norm_out.size() == n_out, fmt::format("norm_out: expected {} entries, got {}", n_out, norm_out.size()));
  for (Eigen::Index j = 0; j < norm_in.size(); ++j) {
    require(finite(norm_in[j]) && norm_in[j] > 0.0,
            fmt::format("norm_in[{}] must be finite and > 0 (got {})", j + 1, norm_in[j]));
  }
  for (Eigen::Index j = 0; j < norm_out.size(); ++j) {
    require(finite(norm_out[j]) && norm_out[j] > 0.0,
            fmt::format("norm_out[{}] must be finite and > 0 (got {})", j + 1, norm_out[j]));
  }
  require(init_D.rows() == n_in && init_D.cols() == n_in,
          fmt::format("init_D: expected a {}x{} matrix, got {}x{}", n_in, n_in, init_D.rows(), init_D.cols()));
  require(init_D.allFinite(), "init_D: entries must be finite");
  require((init_D - init_D.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + init_D.cwiseAbs().maxCoeff()),
          "init_D: must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(init_D);
  require(llt.info() == Eigen::Success, "init_D: must be positive definite");
  if (diag_only) {
    const Eigen::MatrixXd off = init_D - Eigen::MatrixXd(init_D.diagonal().asDiagonal());
    require(off.cwiseAbs().maxCoeff() == 0.0, "init_D: must be diagonal when diag_only is true");
  }
  require(
      init_alpha.rows() == n_in && init_alpha.cols() == n_in,
      fmt::format("init_alpha: expected a {}x{} matrix, got {}x{}", n_in, n_in, init_alpha.rows(), init_alpha.cols()));
  require(init_alpha.allFinite() && init_alpha.minCoeff() > 0.0, "init_alpha: entries must be finite and > 0");
  require(finite(meta_rate) && meta_rate >= 0.0, fmt::format("meta_rate must be finite and >= 0 (got {})", meta_rate));
  require(finite(penalty) && penalty >= 0.0, fmt::format("penalty must be finite and >= 0 (got {})", penalty));
  require(finite(w_gen) && w_gen > 0.0 && w_gen < 1.0, fmt::format("w_gen must be in (0, 1) (got {})", w_gen));
  require(finite(w_prune) && w_prune > 0.0, fmt::format("w_prune must be finite and > 0 (got {})", w_prune));
  require(finite(init_lambda) && init_lambda > 0.0 && init_lambda <= 1.0,
          fmt::format("init_lambda must be in (0, 1] (got {})", init_lambda));
  require(finite(final_lambda) && final_lambda > 0.0 && final_lambda <= 1.0,
          fmt::format("final_lambda must be in (0, 1] (got {})", final_lambda));
  require(finite(tau_lambda) && tau_lambda >= 0.0 && tau_lambda <= 1.0,
          fmt::format("tau_lambda must be in [0, 1] (got {})", tau_lambda));
  require(finite(init_S2) && init_S2 > 0.0, fmt::format("init_S2 must be finite and > 0 (got {})", init_S2));
  require(finite(add_threshold) && add_threshold > 0.0,
          fmt::format("add_threshold must be finite and > 0 (got {})", add_threshold));
  require(capacity >= 1, fmt::format("capacity must be >= 1 (got {})", capacity));
}

std::string to_string(Kernel k) { return k == Kernel::gaussian ? "gaussian" : "bisquare"; }

Kernel kernel_from_string(const std::string& name) {
  if (name == "gaussian") return Kernel::gaussian;
  if (name == "bisquare") return Kernel::bisquare;
  throw std::invalid_argument("kernel must be 'gaussian' or 'bisquare' (got '" + name + "')");
}

}  // namespace mcnn::learning
