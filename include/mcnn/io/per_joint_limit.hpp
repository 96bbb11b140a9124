#pragma once
/// @file
/// Optional per-joint limits (effort limits, torque limits, PID output limits): either none (an empty
/// vector) or one finite entry > 0 per joint. One check and one message for every configuration
/// that takes such a limit.

#include <Eigen/Core>
#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>

namespace mcnn::io {

/// True when `limit` is empty, or has `joints` entries that are all finite and > 0.
inline bool is_per_joint_limit(const Eigen::VectorXd& limit, Eigen::Index joints) noexcept {
  return limit.size() == 0 || (limit.size() == joints && limit.allFinite() && limit.minCoeff() > 0.0);
}

/// "NAME needs J finite entries > 0, or none (got K entries)" (or "…, or none (got V at entry i)").
inline std::string per_joint_limit_problem(const Eigen::VectorXd& limit, Eigen::Index joints, std::string_view name) {
  if (limit.size() != joints)
    return fmt::format("{} needs {} finite entries > 0, or none (got {} entries)", name, joints, limit.size());
  Eigen::Index bad = 0;
  while (bad + 1 < limit.size() && std::isfinite(limit[bad]) && limit[bad] > 0.0) ++bad;
  return fmt::format("{} needs {} finite entries > 0, or none (got {} at entry {})", name, joints, limit[bad], bad + 1);
}

/// Throws std::invalid_argument with per_joint_limit_problem() unless is_per_joint_limit().
inline void check_per_joint_limit(const Eigen::VectorXd& limit, Eigen::Index joints, std::string_view name) {
  if (!is_per_joint_limit(limit, joints)) throw std::invalid_argument(per_joint_limit_problem(limit, joints, name));
}

}  // namespace mcnn::io
