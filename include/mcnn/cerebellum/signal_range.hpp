#pragma once
/// @file
/// The normalisation Nsym used inside the cerebellar network (docs/model.md §3.1).

#include "mcnn/io/field_table.hpp"

#include <algorithm>
#include <cmath>

namespace mcnn::cerebellum {

/// A closed interval [lo, hi] with lo < hi (validated by the configuration, never on the hot path).
struct SignalRange {
  double lo = -1.0;
  double hi = 1.0;
};

/// Nsym(x; [lo, hi]): saturate x to [lo, hi]; with z = hi − (|lo| + |hi|)/2, map [z, hi] linearly onto
/// [0, 1] and [lo, z] onto [−1, 0]. For a symmetric range [−m, m] this is clamp(x/m, −1, 1).
/// Result in [−1, 1]. Requires lo < hi (then z lies in [lo, hi] whenever lo ≤ 0 ≤ hi).
inline double nsym(double x, const SignalRange& r) {
  const double v = std::clamp(x, r.lo, r.hi);
  const double z = r.hi - (std::abs(r.lo) + std::abs(r.hi)) / 2.0;
  if (v >= z) return r.hi > z ? (v - z) / (r.hi - z) : 0.0;
  return z > r.lo ? (v - z) / (z - r.lo) : 0.0;
}

/// The DCN activation k(z) = 2 / (1 + e^(−2z)) − 1, which equals tanh z (thesis Eq. II.2.14, C.17).
inline double dcn_activation(double z) { return std::tanh(z); }

}  // namespace mcnn::cerebellum

/// In files a range is the list [lo, hi], with lo < hi.
template <>
struct mcnn::io::NumberList<mcnn::cerebellum::SignalRange> {
  static constexpr int size = 2;
  static double& at(cerebellum::SignalRange& r, int i) { return i == 0 ? r.lo : r.hi; }
  static double at(const cerebellum::SignalRange& r, int i) { return i == 0 ? r.lo : r.hi; }
  static const char* problem(const cerebellum::SignalRange& r) {
    if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return "bounds must be finite";
    return r.lo < r.hi ? nullptr : "lo must be smaller than hi";
  }
};
