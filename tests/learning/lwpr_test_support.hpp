#pragma once
// Helpers shared by the LWPR tests.

#include "learning/lwpr_state.hpp"
#include "mcnn/learning/lwpr.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

namespace mcnn::learning::testing {

/// Scalar convenience wrappers: fail the test on a rejected call.
inline void update1(Lwpr& m, const Eigen::VectorXd& x, double y) {
  Eigen::VectorXd yy(1);
  yy << y;
  const LwprStatus s = m.update(x, yy);
  ASSERT_TRUE(succeeded(s)) << describe(s);
}

inline double predict1(const Lwpr& m, const Eigen::VectorXd& x, double cutoff = 0.001) {
  Eigen::VectorXd y(1);
  const LwprStatus s = m.predict(x, y, cutoff);
  EXPECT_TRUE(succeeded(s)) << describe(s);
  return y[0];
}

inline Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

/// Field k of output 0 (white box).
inline ConstField field0(const Lwpr& m, int k) { return m.state().field(m.state().outputs[0], k); }

}  // namespace mcnn::learning::testing
