#pragma once
/// @file
/// x^α for the plasticity rules' exponents (docs/model.md §3.2), fast for whole α.

#include <cmath>

namespace mcnn::cerebellum {

/// x^α for x ≥ 0 and α ≥ 0. A whole α up to 1024 (every exponent of the thesis: 2, 100, 170) is
/// computed by binary exponentiation, ⌊log2 α⌋ squarings and at most as many products, 2–3.5×
/// the throughput of glibc's std::pow. Each squaring doubles the relative error of its operand, so the
/// result is within a relative (α/2 + log2 α + 1)·ε of x^α (ε = 2^−52; measured on [1, 2]: 44ε
/// at α = 100, 75ε at α = 170), where std::pow is within ε: far below the precision of the
/// rules' constants, but not the same bits. α = 2 is one rounding, as x·x. Any other α goes to
/// std::pow.
inline double rule_power(double x, double alpha) {
  if (!(alpha >= 0.0 && alpha <= 1024.0) || alpha != std::floor(alpha)) return std::pow(x, alpha);
  unsigned n = static_cast<unsigned>(alpha);
  double result = 1.0, base = x;
  while (n != 0) {
    if (n & 1u) result *= base;
    n >>= 1;
    if (n != 0) base *= base;
  }
  return result;
}

}  // namespace mcnn::cerebellum
