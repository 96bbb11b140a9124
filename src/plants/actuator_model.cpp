#include "mcnn/plants/actuator_model.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/io/field_yaml.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace mcnn::plants {

ActuatorModel::ActuatorModel(int joints, ActuatorParameters p, double dt) {
  if (joints < 1) throw std::invalid_argument("actuator model: needs at least one joint");
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument(fmt::format("actuator model: dt = {} must be > 0", dt));
  if (!(p.time_constant >= 0.0) || !std::isfinite(p.time_constant))
    throw std::invalid_argument(fmt::format("actuator model: time_constant = {} must be >= 0", p.time_constant));
  a_ = p.time_constant > 0.0 ? std::exp(-dt / p.time_constant) : 0.0;
  y_ = Eigen::VectorXd::Zero(joints);
}

const Eigen::VectorXd& ActuatorModel::apply(const Eigen::Ref<const Eigen::VectorXd>& command) noexcept {
  y_ = a_ * y_ + (1.0 - a_) * command;
  return y_;
}

namespace {
constexpr char kActuatorMagic[8] = {'M', 'C', 'N', 'N', 'A', 'C', 'T', 'U'};
}

std::string ActuatorModel::save_state() const {
  Eigen::VectorXd y = y_;
  return io::detail::write_record(kActuatorMagic, 1,
                                  [&](auto& w) { w.vector("applied torque", y, static_cast<int>(y.size())); });
}

void ActuatorModel::restore_state(const std::string& bytes, const std::string& where) {
  Eigen::VectorXd y = y_;
  io::detail::read_record(bytes, kActuatorMagic, 1, "actuator state", where, [&](auto& r) {
    r.vector("applied torque", y, static_cast<int>(y_.size()));
    if (!y.allFinite()) throw io::detail::FormatError("an applied torque is not finite");
  });
  y_ = y;
}

ActuatorParameters ActuatorParameters::from_yaml(const io::YamlReader& rd, const YAML::Node& section) {
  ActuatorParameters p;
  io::read_fields(rd, section, "actuators.", p);
  return p;
}

}  // namespace mcnn::plants
