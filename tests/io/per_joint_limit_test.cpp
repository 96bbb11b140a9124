#include "mcnn/io/per_joint_limit.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace {

using mcnn::io::check_per_joint_limit;
using mcnn::io::is_per_joint_limit;
using mcnn::io::per_joint_limit_problem;

Eigen::VectorXd vec(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

TEST(PerJointLimit, NoneOrOneFinitePositiveEntryPerJoint) {
  EXPECT_TRUE(is_per_joint_limit(Eigen::VectorXd(), 3));
  EXPECT_TRUE(is_per_joint_limit(vec({0.5, 1.0, 2.0}), 3));
  EXPECT_FALSE(is_per_joint_limit(vec({0.5, 1.0}), 3));
  EXPECT_FALSE(is_per_joint_limit(vec({0.5, 0.0, 2.0}), 3));
  EXPECT_FALSE(is_per_joint_limit(vec({0.5, 1.0, -2.0}), 3));
  EXPECT_FALSE(is_per_joint_limit(vec({std::numeric_limits<double>::infinity(), 1.0, 2.0}), 3));
  EXPECT_FALSE(is_per_joint_limit(vec({0.5, std::numeric_limits<double>::quiet_NaN(), 2.0}), 3));
}

TEST(PerJointLimit, TheMessageNamesTheKeyTheCountAndTheFirstBadEntry) {
  EXPECT_EQ(per_joint_limit_problem(vec({1.0, 2.0}), 3, "plant: effort_limit"),
            "plant: effort_limit needs 3 finite entries > 0, or none (got 2 entries)");
  EXPECT_EQ(per_joint_limit_problem(vec({1.0, 0.0, -1.0}), 3, "torque_limit"),
            "torque_limit needs 3 finite entries > 0, or none (got 0 at entry 2)");
  try {
    check_per_joint_limit(vec({1.0, 2.0, -3.0}), 3, "limit");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "limit needs 3 finite entries > 0, or none (got -3 at entry 3)");
  }
  EXPECT_NO_THROW(check_per_joint_limit(Eigen::VectorXd(), 3, "limit"));
}

}  // namespace
