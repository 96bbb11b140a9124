#include "mcnn/plants/rigid_body_plant.hpp"
#include "mcnn/io/per_joint_limit.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/io/field_yaml.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mcnn::plants {

RigidBodyPlant::RigidBodyPlant(int joints, double substep, Eigen::VectorXd q0, Eigen::VectorXd qdot0)
    : joints_(joints), substep_(substep), q0_(std::move(q0)), qdot0_(std::move(qdot0)) {
  if (joints_ < 1) throw std::invalid_argument("plant: needs at least one joint");
  if (!(substep_ > 0.0) || !std::isfinite(substep_)) {
    throw std::invalid_argument(fmt::format("plant: integration substep must be finite and > 0 (got {})", substep_));
  }
  if (q0_.size() != joints_ || qdot0_.size() != joints_) {
    throw std::invalid_argument(fmt::format("plant: initial state needs {} positions and velocities (got {} and {})",
                                            joints_, q0_.size(), qdot0_.size()));
  }
  q_ = q0_;
  qdot_ = qdot0_;
  for (Eigen::VectorXd* v : {&id_q_, &id_v_, &id_tau_, &id_a0_, &id_a_}) *v = Eigen::VectorXd::Zero(joints_);
  id_minv_ = Eigen::MatrixXd::Identity(joints_, joints_);
  id_lu_ = Eigen::PartialPivLU<Eigen::MatrixXd>(joints_);
  for (Eigen::VectorXd* v : {&tau_, &k1q_, &k1v_, &k2q_, &k2v_, &k3q_, &k3v_, &k4q_, &k4v_, &tq_, &tv_, &acc_}) {
    *v = Eigen::VectorXd::Zero(joints_);
  }
}

void RigidBodyPlant::set_initial_spread(double q_spread, double qdot_spread) {
  if (!(q_spread >= 0.0) || !(qdot_spread >= 0.0)) throw std::invalid_argument("plant: initial spreads must be >= 0");
  q_spread_ = q_spread;
  qdot_spread_ = qdot_spread;
}

bool RigidBodyPlant::inverse_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                      const Eigen::Ref<const Eigen::VectorXd>& qddot,
                                      Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  if (q.size() != joints_ || qdot.size() != joints_ || qddot.size() != joints_ || tau.size() != joints_) return false;
  id_q_ = q;
  id_v_ = qdot;
  id_tau_.setZero();
  acceleration(id_q_, id_v_, id_tau_, id_a0_);
  for (int i = 0; i < joints_; ++i) {
    id_tau_[i] = 1.0;
    acceleration(id_q_, id_v_, id_tau_, id_a_);
    id_minv_.col(i) = id_a_ - id_a0_;
    id_tau_[i] = 0.0;
  }
  id_lu_.compute(id_minv_);
  id_a_ = qddot - id_a0_;
  tau = id_lu_.solve(id_a_);
  return tau.allFinite();
}

void RigidBodyPlant::set_effort_limit(Eigen::VectorXd limit) {
  io::check_per_joint_limit(limit, joints_, "plant: effort_limit");
  effort_limit_ = std::move(limit);
}

void RigidBodyPlant::schedule_change(double t, const std::string& name, double value) {
  double* target = parameter(name);
  if (!target) {
    throw std::invalid_argument(
        fmt::format("plant: no parameter '{}' (known: {})", name, fmt::join(parameter_names(), ", ")));
  }
  if (!std::isfinite(t) || !std::isfinite(value))
    throw std::invalid_argument("plant: change time and value must be finite");
  // The changed parameters must be physical too (a negative mass diverged silently).
  const double original = *target;
  *target = value;
  try {
    check_parameters();
  } catch (const std::invalid_argument& e) {
    *target = original;
    throw std::invalid_argument(
        fmt::format("plant: the change of '{}' to {} at t = {} s: {}", name, value, t, e.what()));
  }
  *target = original;
  changes_.push_back({t, target, value, *target});
  std::stable_sort(changes_.begin(), changes_.end(), [](const Change& a, const Change& b) { return a.t < b.t; });
}

void RigidBodyPlant::reset(std::uint64_t seed) {
  // Undo applied changes (newest first), so every repetition starts from the configured parameters.
  for (std::size_t i = next_change_; i-- > 0;) *changes_[i].target = changes_[i].original;
  next_change_ = 0;
  parameters_changed();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int n = 0; n < joints_; ++n) {
    q_[n] = q0_[n] + q_spread_ * u(rng);
    qdot_[n] = qdot0_[n] + qdot_spread_ * u(rng);
  }
  t_ = 0.0;
}

void RigidBodyPlant::step(const Eigen::Ref<const Eigen::VectorXd>& tau, double duration) noexcept {
  if (!(duration > 0.0)) return;
  tau_ = tau;
  if (effort_limit_.size() != 0) tau_ = tau_.cwiseMax(-effort_limit_).cwiseMin(effort_limit_);
  const int steps = std::max(1, static_cast<int>(std::ceil(duration / substep_ - 1e-9)));
  const double h = duration / steps;
  for (int s = 0; s < steps; ++s) {
    // Classical RK4 on (q, q̇).
    acceleration(q_, qdot_, tau_, acc_);
    k1q_ = qdot_;
    k1v_ = acc_;
    tq_ = q_ + 0.5 * h * k1q_;
    tv_ = qdot_ + 0.5 * h * k1v_;
    acceleration(tq_, tv_, tau_, acc_);
    k2q_ = tv_;
    k2v_ = acc_;
    tq_ = q_ + 0.5 * h * k2q_;
    tv_ = qdot_ + 0.5 * h * k2v_;
    acceleration(tq_, tv_, tau_, acc_);
    k3q_ = tv_;
    k3v_ = acc_;
    tq_ = q_ + h * k3q_;
    tv_ = qdot_ + h * k3v_;
    acceleration(tq_, tv_, tau_, acc_);
    k4q_ = tv_;
    k4v_ = acc_;
    q_ += (h / 6.0) * (k1q_ + 2.0 * k2q_ + 2.0 * k3q_ + k4q_);
    qdot_ += (h / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
    t_ += h;
    bool changed = false;
    while (next_change_ < changes_.size() && changes_[next_change_].t <= t_ + 1e-12) {
      *changes_[next_change_].target = changes_[next_change_].value;
      ++next_change_;
      changed = true;
    }
    if (changed) parameters_changed();
  }
}

namespace {
constexpr char kMagic[8] = {'M', 'C', 'N', 'N', 'R', 'B', 'P', '1'};
}

std::string RigidBodyPlant::save_state() const {
  int joints = joints_, changes = static_cast<int>(changes_.size()), applied = static_cast<int>(next_change_);
  double t = t_;
  Eigen::VectorXd q = q_, qdot = qdot_;
  return io::detail::write_record(kMagic, 1, [&](auto& w) {
    w.scalar("joints", joints);
    w.scalar("scheduled changes", changes);
    w.scalar("applied changes", applied);
    w.scalar("time", t);
    w.vector("q", q, joints);
    w.vector("qdot", qdot, joints);
  });
}

void RigidBodyPlant::restore_state(const std::string& bytes, const std::string& where) {
  int joints = 0, changes = 0, applied = 0;
  double t = 0.0;
  Eigen::VectorXd q, qdot;
  io::detail::read_record(bytes, kMagic, 1, "plant state", where, [&](auto& r) {
    r.scalar("joints", joints);
    r.scalar("scheduled changes", changes);
    if (joints != joints_ || changes != static_cast<int>(changes_.size())) {
      throw io::detail::FormatError(
          fmt::format("it is a plant with {} joints and {} scheduled changes (this one: {} and {})", joints, changes,
                      joints_, changes_.size()));
    }
    r.scalar("applied changes", applied);
    if (applied < 0 || applied > changes) throw io::detail::FormatError("bad count of applied changes");
    r.scalar("time", t);
    r.vector("q", q, joints);
    r.vector("qdot", qdot, joints);
  });
  for (std::size_t i = next_change_; i-- > 0;) *changes_[i].target = changes_[i].original;
  for (std::size_t i = 0; i < static_cast<std::size_t>(applied); ++i) *changes_[i].target = changes_[i].value;
  next_change_ = static_cast<std::size_t>(applied);
  parameters_changed();
  t_ = t;
  q_ = q;
  qdot_ = qdot;
}

const std::set<std::string>& RigidBodyPlant::common_keys() {
  static const std::set<std::string> keys = {"type", "initial_spread", "effort_limit", "changes"};
  return keys;
}

YAML::Node RigidBodyPlant::own_keys(const YAML::Node& section) {
  YAML::Node own(YAML::NodeType::Map);
  for (const auto& kv : section) {
    if (common_keys().count(kv.first.as<std::string>()) == 0) own.force_insert(kv.first, kv.second);
  }
  return own;
}

namespace {
/// The initial spread and the scheduled changes of an analytic plant section.
struct Common {
  double q_spread = 0.0, qdot_spread = 0.0;
  struct Change {
    double time = 0.0;
    std::string parameter;
    double value = 0.0;
    static constexpr auto fields() {
      using C = Change;
      return std::make_tuple(io::field("time", &C::time, "when the change happens", "s"),
                             io::field("parameter", &C::parameter, "the plant parameter's name"),
                             io::field("value", &C::value, "its new value"));
    }
  };
  std::vector<Change> changes;
  std::vector<YAML::Node> change_nodes;

  static constexpr auto fields() {
    return std::make_tuple(
        io::field("q", &Common::q_spread, "U(−s, s) added to each initial position", "rad", io::non_negative),
        io::field("qdot", &Common::qdot_spread, "U(−s, s) added to each initial velocity", "rad/s", io::non_negative));
  }
};
}  // namespace

PlantFactory RigidBodyPlant::factory_from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                               std::function<std::unique_ptr<RigidBodyPlant>()> make) {
  Common c;
  if (const YAML::Node v = section["initial_spread"]) io::read_fields(rd, v, "plant.initial_spread.", c);
  if (const YAML::Node v = section["changes"]) {
    if (!v.IsSequence()) rd.fail(v, "plant.changes", "expected a list of {time, parameter, value}");
    for (const auto& item : v) {
      c.changes.push_back(io::read_value<Common::Change>(rd, item, "plant.changes"));
      c.change_nodes.push_back(item);
    }
  }
  Eigen::VectorXd effort_limit;
  if (const YAML::Node v = section["effort_limit"])
    effort_limit = io::read_value<Eigen::VectorXd>(rd, v, "plant.effort_limit", io::positive, joints);
  // One plant now, so that bad parameter values and unknown change parameters are reported at load time.
  std::unique_ptr<RigidBodyPlant> probe;
  try {
    probe = make();
  } catch (const std::invalid_argument& e) {
    rd.fail(section, "plant", e.what());
  }
  probe->set_initial_spread(c.q_spread, c.qdot_spread);
  probe->set_effort_limit(effort_limit);
  for (std::size_t i = 0; i < c.changes.size(); ++i) {
    try {
      probe->schedule_change(c.changes[i].time, c.changes[i].parameter, c.changes[i].value);
    } catch (const std::invalid_argument& e) {
      rd.fail(c.change_nodes[i], "plant.changes", e.what());
    }
  }
  PlantFactory f;
  f.joints = joints;
  f.effort_limit = effort_limit;
  f.make = [make, q = c.q_spread, v = c.qdot_spread, changes = c.changes, effort_limit]() -> std::unique_ptr<Plant> {
    std::unique_ptr<RigidBodyPlant> p = make();
    p->set_initial_spread(q, v);
    p->set_effort_limit(effort_limit);
    for (const Common::Change& ch : changes) p->schedule_change(ch.time, ch.parameter, ch.value);
    return p;
  };
  return f;
}

}  // namespace mcnn::plants
