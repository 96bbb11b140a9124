#include "mcnn/control/architecture.hpp"

#include <stdexcept>

namespace mcnn::control {

namespace {

using S = LoopSignal;

// docs/model.md §5. The forward model predicts the velocity from the reference and the last command
// and corrects the velocity error; the inverse model maps reference and measured velocity to the
// command and corrects the torque.
constexpr CircuitWiring kForward{
    CircuitRole::forward, {S::qdot_r, S::tau_prev}, S::qdot, {S::epsilon, S::e_fb}, S::dqdot_c};
constexpr CircuitWiring kInverseOnFeedbackError{
    CircuitRole::inverse, {S::qdot_r, S::qdot}, S::tau_prev, {S::epsilon, S::e_fb}, S::dtau_c};
constexpr CircuitWiring kInverseOnTotalError{
    CircuitRole::inverse, {S::qdot_r, S::qdot}, S::tau_prev, {S::epsilon, S::e_tot}, S::dtau_c};

const ArchitectureWiring kFeedbackOnly{0, {}, S::e_fb};
const ArchitectureWiring kInverse{1, {kInverseOnFeedbackError, kInverseOnFeedbackError}, S::e_fb};
const ArchitectureWiring kForwardOnly{1, {kForward, kForward}, S::e_tot};
const ArchitectureWiring kTandem{2, {kForward, kInverseOnTotalError}, S::e_tot};  // forward ticks first

}  // namespace

std::string to_string(Architecture a) {
  switch (a) {
    case Architecture::feedback_only:
      return "I";
    case Architecture::inverse:
      return "II";
    case Architecture::forward:
      return "III";
    case Architecture::tandem:
      return "IV";
  }
  return "?";
}

Architecture architecture_from_string(const std::string& s) {
  if (s == "I" || s == "feedback_only") return Architecture::feedback_only;
  if (s == "II" || s == "inverse") return Architecture::inverse;
  if (s == "III" || s == "forward") return Architecture::forward;
  if (s == "IV" || s == "tandem") return Architecture::tandem;
  throw std::invalid_argument(
      "architecture must be I, II, III or IV (or feedback_only, inverse, forward, tandem), got '" + s + "'");
}

const ArchitectureWiring& wiring(Architecture a) noexcept {
  switch (a) {
    case Architecture::inverse:
      return kInverse;
    case Architecture::forward:
      return kForwardOnly;
    case Architecture::tandem:
      return kTandem;
    case Architecture::feedback_only:
      break;
  }
  return kFeedbackOnly;
}

bool uses_circuit(Architecture a, CircuitRole role) noexcept {
  const ArchitectureWiring& w = wiring(a);
  for (int i = 0; i < w.circuits; ++i) {
    if (w.circuit[static_cast<std::size_t>(i)].role == role) return true;
  }
  return false;
}

const char* to_string(CircuitRole r) noexcept { return r == CircuitRole::forward ? "forward" : "inverse"; }

}  // namespace mcnn::control
