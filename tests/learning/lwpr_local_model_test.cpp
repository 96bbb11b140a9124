// The local model of a receptive field against hand-derived expectations: on noise-free linear data
// the weighted PLS fit is exact, whatever the weights and the forgetting.
#include "learning/lwpr_test_support.hpp"

#include <cmath>
#include <random>

namespace mcnn::learning {
namespace {
using testing::field0;
using testing::predict1;
using testing::update1;
using testing::vec;

TEST(LwprLocalModel, SingleFieldRecoversTheSlopeOfLinearDataExactly) {
  // y = 3x − 0.5. With a very wide field every sample activates it, so one field learns everything.
  // Its weighted means satisfy β0 = 3 x̄ − 0.5, so y − β0 = 3 (x − x̄) exactly and the one-projection
  // PLS fit gives slope 3 up to the init_S2 regulariser (1e−10 against Σ w z² ≈ 10²).
  LwprParameters p = LwprParameters::defaults(1, 1);
  p.set_init_D_spherical(1e-6);
  p.update_D = false;
  Lwpr m(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 200; ++i) {
    const double x = u(rng);
    update1(m, vec({x}), 3.0 * x - 0.5);
  }
  ASSERT_EQ(m.num_receptive_fields(0), 1);
  const ReceptiveFieldSummary f = m.receptive_field(0, 0);
  EXPECT_TRUE(f.trustworthy);
  EXPECT_NEAR(f.slope[0], 3.0, 1e-9);
  for (double x : {-1.7, 0.0, 0.3, 1.234, 1.99}) EXPECT_NEAR(predict1(m, vec({x})), 3.0 * x - 0.5, 1e-9) << x;
}

/// A single very wide field with constant forgetting λ = 0.99. The very first update of a field projects
/// on its initial unit directions e_r, an inconsistent sample whose weight then decays as λ^t; with
/// λ = 0.99 it is gone (< 1e−8) after 2000 updates, and what remains is the exact fit.
LwprParameters wide_field_constant_forgetting(int n_in) {
  LwprParameters p = LwprParameters::defaults(n_in, 1);
  p.set_init_D_spherical(1e-6);
  p.update_D = false;
  p.init_lambda = p.final_lambda = 0.99;
  return p;
}

TEST(LwprLocalModel, OneProjectionCapturesDataOnALine) {
  // Inputs on the line x = t·v, v = (0.6, 0.8), and y = 2t + 1. The first PLS direction is ∝ Σ w z (y − β0),
  // i.e. exactly ±v; the regression along it is exact, and the residual inputs z − s₁p₁ vanish, so the second
  // projection sees nothing: slope = 2v, predictions on the line exact.
  Lwpr m(wide_field_constant_forgetting(2));
  const Eigen::Vector2d v(0.6, 0.8);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3000; ++i) {
    const double t = u(rng);
    update1(m, t * v, 2.0 * t + 1.0);
  }
  ASSERT_EQ(m.num_receptive_fields(0), 1);
  const ConstField f = field0(m, 0);
  const Eigen::Map<const Eigen::Vector2d> u1(f.U(0));
  EXPECT_NEAR(std::abs(u1.dot(v)), 1.0, 1e-12);
  const ReceptiveFieldSummary s = m.receptive_field(0, 0);
  EXPECT_NEAR(s.slope[0], 2.0 * 0.6, 1e-8);
  EXPECT_NEAR(s.slope[1], 2.0 * 0.8, 1e-8);
  for (double t : {-0.9, -0.2, 0.0, 0.5, 0.95}) EXPECT_NEAR(predict1(m, t * v), 2.0 * t + 1.0, 1e-8) << t;
}

TEST(LwprLocalModel, ThirdProjectionIsAddedWhenTwoDoNotExplainTheData) {
  // Correlated, anisotropic inputs x = A t (t ~ U[−1,1]³) and y linear in x with a direction PLS cannot
  // reach in two steps: the leave-one-out error with 2 projections stays far above that with 3, so the
  // third projection is added (rule: e²_cv(R) < add_threshold · e²_cv(R−1)). The fit is then close but
  // not exact: the directions u_r keep drifting slowly (they forget at 1 − (1 − λ)/10), and statistics
  // gathered under older directions fade only at rate λ.
  Lwpr m(wide_field_constant_forgetting(3));
  Eigen::Matrix3d A;
  A << 1.0, 0.0, 0.0, 0.9, 0.3, 0.0, 0.5, 0.4, 0.1;
  const Eigen::Vector3d beta(1.0, -2.0, 3.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d x = A * Eigen::Vector3d(u(rng), u(rng), u(rng));
    update1(m, x, beta.dot(x));
  }
  ASSERT_EQ(m.num_receptive_fields(0), 1);
  const ConstField f = field0(m, 0);
  ASSERT_EQ(f.n_reg(), 3);
  const double mse2 = f.sum_e_cv2()[1] / f.sum_w()[1], mse3 = f.sum_e_cv2()[2] / f.sum_w()[2];
  EXPECT_LT(mse3, 0.01 * mse2) << "the third projection must explain what the second could not";
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d x = A * Eigen::Vector3d(u(rng), u(rng), u(rng));
    EXPECT_NEAR(predict1(m, x), beta.dot(x), 5e-3);
  }
}

}  // namespace
}  // namespace mcnn::learning
