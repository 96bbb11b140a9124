// Creation, copying, pruning, forgetting and capacity of the receptive-field sets.
#include "learning/lwpr_test_support.hpp"

#include <cmath>

namespace mcnn::learning {
namespace {
using testing::field0;
using testing::update1;
using testing::vec;

LwprParameters one_d(double init_D, double w_gen) {
  LwprParameters p = LwprParameters::defaults(1, 1);
  p.set_init_D_spherical(init_D);
  p.update_D = false;
  p.w_gen = w_gen;
  return p;
}

TEST(LwprStructure, CreatesAFieldExactlyWhenTheLargestActivationIsAtMostWGen) {
  // One field at c = 0 with D = 1: w(x) = exp(−x²/2) ≤ 0.5 ⇔ |x| ≥ √(2 ln 2).
  Lwpr m(one_d(1.0, 0.5));
  update1(m, vec({0.0}), 1.0);
  ASSERT_EQ(m.num_receptive_fields(0), 1);
  const double edge = std::sqrt(2.0 * std::log(2.0));
  update1(m, vec({edge - 1e-6}), 1.0);
  EXPECT_EQ(m.num_receptive_fields(0), 1) << "w just above w_gen must not create a field";
  update1(m, vec({-(edge - 1e-6)}), 1.0);
  EXPECT_EQ(m.num_receptive_fields(0), 1);
  update1(m, vec({edge + 1e-6}), 1.0);
  ASSERT_EQ(m.num_receptive_fields(0), 2) << "w just below w_gen must create a field";
  EXPECT_DOUBLE_EQ(m.receptive_field(0, 1).center[0], edge + 1e-6);
}

TEST(LwprStructure, NewFieldCopiesTheMetricOfTheNearestTrustworthyField) {
  Lwpr m(one_d(1.0, 0.5));
  for (int i = 0; i < 10; ++i) update1(m, vec({0.01 * i}), 0.0);  // field 0 becomes trustworthy (> 2 updates)
  ASSERT_TRUE(field0(m, 0).trustworthy());
  // White box: make field 0 narrower, M = 2 (D = 4).
  OutputFields& of = m.state().outputs[0];
  of.metric[0] = 2.0;
  of.diag_at(0, 0) = 4.0;
  // x = 0.7: w = exp(−0.5·4·0.49) = 0.375 ∈ (0.1·w_gen, w_gen] → the new field copies D = 4.
  update1(m, vec({0.7}), 0.0);
  ASSERT_EQ(m.num_receptive_fields(0), 2);
  EXPECT_DOUBLE_EQ(m.receptive_field(0, 1).metric(0, 0), 4.0);
  // x = −2: w = exp(−8) < 0.05 → a fresh field with init_D = 1.
  update1(m, vec({-2.0}), 0.0);
  ASSERT_EQ(m.num_receptive_fields(0), 3);
  EXPECT_DOUBLE_EQ(m.receptive_field(0, 2).metric(0, 0), 1.0);
}

/// Two fields at 0 and 1.2 (D = 1), then the one at index `narrow` made narrower (D = 1.21), then a
/// sample at 0.6 that activates both above w_prune = 0.6 (w = 0.835 and 0.804).
Lwpr two_overlapping_fields(int narrow) {
  LwprParameters p = one_d(1.0, 0.5);
  p.w_prune = 0.6;
  Lwpr m(p);
  update1(m, vec({0.0}), 0.0);
  update1(m, vec({1.2}), 0.0);  // w = exp(−0.72) = 0.487 ≤ 0.5 → second field
  EXPECT_EQ(m.num_receptive_fields(0), 2);
  OutputFields& of = m.state().outputs[0];
  of.metric[static_cast<std::size_t>(narrow)] = 1.1;
  of.diag_at(narrow, 0) = 1.21;
  update1(m, vec({0.6}), 0.0);
  return m;
}

TEST(LwprStructure, PrunesTheNarrowerOfTwoFieldsBothAboveWPrune) {
  const Lwpr a = two_overlapping_fields(1);  // the field at 1.2 is narrower → it goes
  ASSERT_EQ(a.num_receptive_fields(0), 1);
  EXPECT_DOUBLE_EQ(a.receptive_field(0, 0).center[0], 0.0);
  EXPECT_EQ(a.num_pruned(0), 1);
  const Lwpr b = two_overlapping_fields(0);  // the field at 0 is narrower → it goes
  ASSERT_EQ(b.num_receptive_fields(0), 1);
  EXPECT_DOUBLE_EQ(b.receptive_field(0, 0).center[0], 1.2);
}

TEST(LwprStructure, ForgettingFactorFollowsItsScheduleToFinalLambda) {
  // λ_k = λ_f + (λ_0 − λ_f) τ^k after k updates of a field.
  LwprParameters p = one_d(1e-6, 0.1);
  p.init_lambda = 0.9;
  p.final_lambda = 0.999;
  p.tau_lambda = 0.95;
  Lwpr m(p);
  update1(m, vec({0.0}), 0.0);  // creates the field; it is updated by the following samples
  const auto expected = [&](int k) {
    return p.final_lambda + (p.init_lambda - p.final_lambda) * std::pow(p.tau_lambda, k);
  };
  for (int k = 1; k <= 1000; ++k) {
    update1(m, vec({0.001 * k}), 0.0);
    if (k == 10 || k == 100) {
      EXPECT_NEAR(field0(m, 0).lambda()[0], expected(k), 1e-14) << k;
    }
  }
  EXPECT_NEAR(field0(m, 0).lambda()[0], p.final_lambda, 1e-15);
}

TEST(LwprStructure, StoreGrowsBeyondCapacityAndReportsIt) {
  LwprParameters p = one_d(100.0, 0.1);
  p.capacity = 2;
  Lwpr m(p);
  Eigen::VectorXd y(1);
  y << 1.0;
  EXPECT_EQ(m.update(vec({0.0}), y), LwprStatus::ok);
  EXPECT_EQ(m.update(vec({5.0}), y), LwprStatus::ok);
  EXPECT_EQ(m.update(vec({10.0}), y), LwprStatus::capacity_grown);
  EXPECT_EQ(m.capacity_growths(), 1);
  EXPECT_EQ(m.num_receptive_fields(0), 3);
  EXPECT_EQ(m.update(vec({15.0}), y), LwprStatus::ok);  // room was doubled
  EXPECT_DOUBLE_EQ(m.receptive_field(0, 2).center[0], 10.0);
}

TEST(LwprStructure, MaxFieldsStopsCreationAndTheRestStillLearns) {
  // Narrow fields (D = 100) every 5 units: each new x would create one. With max_fields = 2 the third and
  // fourth create none (and nothing grows), while the first two fields keep learning their samples.
  LwprParameters p = one_d(100.0, 0.1);
  p.capacity = 2;
  p.max_fields = 2;
  Lwpr capped(p);
  p.max_fields = 0;
  Lwpr free(p);
  Eigen::VectorXd y(1);
  y << 1.0;
  for (const double x : {0.0, 5.0, 10.0, 15.0}) {
    EXPECT_EQ(capped.update(vec({x}), y), LwprStatus::ok) << x;
    (void)free.update(vec({x}), y);
  }
  EXPECT_EQ(capped.num_receptive_fields(0), 2);
  EXPECT_EQ(capped.capacity_growths(), 0);
  EXPECT_EQ(free.num_receptive_fields(0), 4);
  const double n_before = capped.receptive_field(0, 1).n_data;
  y << 3.0;
  EXPECT_EQ(capped.update(vec({5.01}), y), LwprStatus::ok);
  EXPECT_GT(capped.receptive_field(0, 1).n_data, n_before) << "the field at 5 still learns";
  p.max_fields = -1;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST(LwprStructure, RecycleFieldsMovesTheLeastUpdatedUntrustworthyFieldOfAFullStore) {
  // Narrow fields (D = 100) and max_fields = 2. The field at 0 gets 10 samples (trustworthy: more than
  // 2·n_in = 2), the one at 5 gets 2 (not), so a sample at 10 finds the store full. With recycle_fields
  // the field at 5 is re-initialised at 10, as a new field is (offset = that sample's y); without it
  // nothing changes. The trustworthy field is never moved: once both are trustworthy, x = 20 moves none.
  LwprParameters p = one_d(100.0, 0.1);
  p.capacity = 2;
  p.max_fields = 2;
  p.recycle_fields = true;
  Lwpr recycling(p);
  p.recycle_fields = false;
  Lwpr capped(p);
  Eigen::VectorXd y(1);
  for (Lwpr* m : {&recycling, &capped}) {
    y << 1.0;
    for (int i = 0; i < 10; ++i) ASSERT_EQ(m->update(vec({0.0}), y), LwprStatus::ok);
    y << 2.0;
    for (int i = 0; i < 2; ++i) ASSERT_EQ(m->update(vec({5.0}), y), LwprStatus::ok);
    ASSERT_TRUE(m->receptive_field(0, 0).trustworthy);
    ASSERT_FALSE(m->receptive_field(0, 1).trustworthy);
    y << 7.0;
    ASSERT_EQ(m->update(vec({10.0}), y), LwprStatus::ok);
    EXPECT_EQ(m->num_receptive_fields(0), 2);
    EXPECT_EQ(m->capacity_growths(), 0);
    EXPECT_DOUBLE_EQ(m->receptive_field(0, 0).center[0], 0.0);
  }
  EXPECT_DOUBLE_EQ(recycling.receptive_field(0, 1).center[0], 10.0);
  EXPECT_DOUBLE_EQ(recycling.receptive_field(0, 1).offset, 7.0);
  EXPECT_LT(recycling.receptive_field(0, 1).n_data, 1.0);  // a fresh field: its 2 updates are gone
  EXPECT_DOUBLE_EQ(capped.receptive_field(0, 1).center[0], 5.0);
  EXPECT_DOUBLE_EQ(capped.receptive_field(0, 1).offset, 2.0);
  // Both trustworthy: a far sample moves neither field.
  for (int i = 0; i < 5; ++i) ASSERT_EQ(recycling.update(vec({10.0}), y), LwprStatus::ok);
  ASSERT_TRUE(recycling.receptive_field(0, 1).trustworthy);
  ASSERT_EQ(recycling.update(vec({20.0}), y), LwprStatus::ok);
  EXPECT_DOUBLE_EQ(recycling.receptive_field(0, 0).center[0], 0.0);
  EXPECT_DOUBLE_EQ(recycling.receptive_field(0, 1).center[0], 10.0);
}

TEST(LwprStructure, OutputsHaveIndependentFieldSets) {
  LwprParameters p = LwprParameters::defaults(1, 2);
  p.set_init_D_spherical(1.0);
  p.update_D = false;
  p.norm_in << 1.0;
  Lwpr m(p);
  Eigen::VectorXd y(2);
  for (int i = 0; i < 50; ++i) {
    y << 2.0 * i, -1.0;
    ASSERT_TRUE(succeeded(m.update(vec({0.1 * i}), y)));
  }
  EXPECT_EQ(m.num_receptive_fields(0), m.num_receptive_fields(1));  // same inputs, same creation rule
  EXPECT_NE(m.receptive_field(0, 0).offset, m.receptive_field(1, 0).offset);
}

}  // namespace
}  // namespace mcnn::learning
