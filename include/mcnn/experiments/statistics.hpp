#pragma once
/// @file
/// Statistics across repetitions: mean, sample standard deviation and the half-width of the 95 %
/// confidence interval of the mean, t_{0.975, n−1} · s / √n (Student's t; n = 1 gives s = ci = 0;
/// n = 0 gives NaN for all three, written as null in summary.json).

#include <vector>

namespace mcnn::experiments {

struct SampleStatistics {
  double mean = 0.0;
  double std = 0.0;   ///< sample standard deviation (n − 1 in the denominator)
  double ci95 = 0.0;  ///< half-width of the 95 % confidence interval of the mean
};

/// Student's t quantile t_{0.975, df} (exact table for df ≤ 30, then 1.96 + 2.4/df, within 0.2 %).
double student_t975(int df);

SampleStatistics sample_statistics(const std::vector<double>& values);

}  // namespace mcnn::experiments
