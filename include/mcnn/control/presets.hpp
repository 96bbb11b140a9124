#pragma once
/// @file
/// Named controller settings of docs/model.md §7, so examples, tests and experiments share them.

#include "mcnn/control/cerebellar_controller.hpp"
#include "mcnn/plants/two_link_arm.hpp"

#include <memory>

namespace mcnn::control {

/// docs/model.md §7's shared setting for the planar 2-link arm (both joints alike): PID gains of joints 1–2 of
/// docs/model.md §4 at 50 Hz; Appendix-B plasticity and the authors' LWPR in both circuits; error ranges ±0.2 rad
/// (position) and ±0.8 rad/s (velocity); inverse circuit signal range ±10 and gain 5 N·m; forward
/// circuit signal range ±1 and gain 3 rad/s; learning from 20 s, corrections from 28 s.
ControllerParameters arm2_spec_setting(Architecture architecture);

/// docs/model.md §7's reference for the 2-link arm: q_r = q0 + A sin(2π 0.25 t), q0 = (−1.0, 0.5), A = (0.4, 0.5) rad.
std::shared_ptr<SinusoidPlanner> arm2_spec_reference();

/// docs/model.md §7's arm: links 1.0 / 0.8 kg, 0.3 / 0.25 m, uniform rods, viscous friction 0.05 N·m·s,
/// armature 0.05 kg·m², RK4 at 1 ms, starting at rest at q0.
plants::TwoLinkArmParameters arm2_spec_plant();

}  // namespace mcnn::control
