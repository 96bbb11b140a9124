#pragma once
/// @file
/// A plant's inverse dynamics as the controller sees it, τ = ID(q, q̇, q̈), and what a baseline can
/// read from it: the joints' own inertia at a configuration.

#include "mcnn/control/planner.hpp"

#include <Eigen/Core>

#include <functional>

namespace mcnn::control {

/// The plant's inverse dynamics τ(q, q̇, q̈) (plants::Plant::inverse_dynamics); false: none.
using InverseModel =
    std::function<bool(const Eigen::Ref<const Eigen::VectorXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                       const Eigen::Ref<const Eigen::VectorXd>&, Eigen::Ref<Eigen::VectorXd>)>;

/// The diagonal of the joint-space inertia at q and rest, J_n = ID_n(q, 0, e_n) − ID_n(q, 0, 0)
/// (armature included; gravity and friction cancel in the difference). Throws std::invalid_argument
/// when the model fails or an entry is not finite and > 0.
Eigen::VectorXd joint_inertia(const InverseModel& model, const Eigen::VectorXd& q);

/// The range of each joint's inertia along a reference.
struct JointInertiaRange {
  Eigen::VectorXd smallest, largest;
};

/// The joint inertia the reference visits: min and max over k = 0 … samples − 1 of
/// joint_inertia(model, q_r(k · span / samples)), per joint (span: the reference's period, or the
/// time the tuning should cover). Throws like joint_inertia, and for span ≤ 0 or samples < 1.
JointInertiaRange reference_joint_inertia(const InverseModel& model, const Planner& reference, double span,
                                          int samples = 32);

}  // namespace mcnn::control
