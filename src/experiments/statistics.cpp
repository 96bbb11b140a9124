#include "mcnn/experiments/statistics.hpp"

#include <array>
#include <cmath>
#include <limits>

namespace mcnn::experiments {

double student_t975(int df) {
  static constexpr std::array<double, 30> table = {
      12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
      2.120,  2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (df < 1) return 0.0;
  if (df <= 30) return table[static_cast<std::size_t>(df - 1)];
  return 1.96 + 2.4 / df;
}

SampleStatistics sample_statistics(const std::vector<double>& v) {
  SampleStatistics s;
  if (v.empty()) {  // no completed repetition: no statistics (null in summary.json), not a perfect 0
    s.mean = s.std = s.ci95 = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) return s;
  double sq = 0.0;
  for (double x : v) sq += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(sq / static_cast<double>(v.size() - 1));
  s.ci95 = student_t975(static_cast<int>(v.size()) - 1) * s.std / std::sqrt(static_cast<double>(v.size()));
  return s;
}

}  // namespace mcnn::experiments
