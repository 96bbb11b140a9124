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
}  // namespace

void LwprParameters::validate() const {
  // Bounds and sizes of every field, from the table.
  io::check_bounds(*this, "LWPR parameter ");
  // What the table cannot say: relations between fields.
  require((init_D - init_D.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + init_D.cwiseAbs().maxCoeff()),
          "init_D: must be symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(init_D);
  require(llt.info() == Eigen::Success, "init_D: must be positive definite");
  if (diag_only) {
    const Eigen::MatrixXd off = init_D - Eigen::MatrixXd(init_D.diagonal().asDiagonal());
    require(off.cwiseAbs().maxCoeff() == 0.0, "init_D: must be diagonal when diag_only is true");
  }
}

std::string to_string(Kernel k) { return std::string(io::enum_name(k)); }

Kernel kernel_from_string(const std::string& name) {
  Kernel k{};
  if (!io::enum_from_name(name, k)) {
    throw std::invalid_argument("kernel must be " + io::enum_choices<Kernel>() + " (got '" + name + "')");
  }
  return k;
}

}  // namespace mcnn::learning
