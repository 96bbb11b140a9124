#pragma once
/// @file
/// Base of the analytic plants: q̈ = f(t, q, q̇, τ) integrated with a fixed-step classical RK4 at a
/// sub-step of the control period, and parameter changes scheduled at given times (e.g. a payload that
/// steps from 0 to 1 kg at t = 60 s).

#include "mcnn/plants/plant.hpp"
#include "mcnn/plants/plant_factory.hpp"

#include <Eigen/LU>

#include <functional>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace mcnn::plants {

class RigidBodyPlant : public Plant {
 public:
  /// `substep` > 0 is the RK4 step [s]; a control period is split into ceil(duration / substep) equal steps.
  RigidBodyPlant(int joints, double substep, Eigen::VectorXd q0, Eigen::VectorXd qdot0);

  int joints() const noexcept override { return joints_; }
  void reset(std::uint64_t seed) override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& tau, double duration) noexcept override;
  const Eigen::VectorXd& q() const noexcept override { return q_; }
  const Eigen::VectorXd& qdot() const noexcept override { return qdot_; }
  double time() const noexcept override { return t_; }
  /// Time, q, q̇ and how many scheduled changes have been applied.
  std::string save_state() const override;
  void restore_state(const std::string& bytes, const std::string& where) override;

  /// Uniform perturbation of the initial state at reset: q0 + U(±q_spread), q̇0 + U(±qdot_spread).
  void set_initial_spread(double q_spread, double qdot_spread);
  /// Actuator saturation: every step applies clamp(τ_n, −limit_n, limit_n), as a real motor's effort
  /// limit does. Empty: none. Throws std::invalid_argument unless it has N entries > 0 (or none).
  void set_effort_limit(Eigen::VectorXd limit);
  const Eigen::VectorXd& effort_limit() const noexcept { return effort_limit_; }
  /// At time `t` (the first RK4 step that ends at or after it), parameter `name` becomes `value`.
  /// Throws std::invalid_argument naming the parameter when the plant has none of that name.
  void schedule_change(double t, const std::string& name, double value);
  /// q̈ = M⁻¹(q)(τ − h(q, q̇)) is affine in τ: a0 = q̈(τ = 0) and the columns of M⁻¹ = q̈(e_i) − a0
  /// come from N + 1 calls of `acceleration`, then τ = M (q̈ − a0) by an LU solve (preallocated).
  bool inverse_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                        const Eigen::Ref<const Eigen::VectorXd>& qddot,
                        Eigen::Ref<Eigen::VectorXd> tau) noexcept override;
  /// Names of the parameters that can be scheduled.
  virtual std::vector<std::string> parameter_names() const = 0;

  /// For the `from_yaml` of analytic plants: reads `initial_spread: {q, qdot}`, `effort_limit` (N·m, one
  /// number or one per joint) and
  /// `changes: [{time, parameter, value}]` of `section`, checks the plant's parameters and the changes
  /// on one plant built by `make` (errors name their key), and returns a factory whose plants all get
  /// them. The plant's own keys are the section without common_keys().
  static PlantFactory factory_from_yaml(const io::YamlReader& rd, const YAML::Node& section, int joints,
                                        std::function<std::unique_ptr<RigidBodyPlant>()> make);
  /// "type", "initial_spread", "effort_limit", "changes".
  static const std::set<std::string>& common_keys();
  /// The section without common_keys(), for reading the plant's own fields.
  static YAML::Node own_keys(const YAML::Node& section);

 protected:
  /// q̈ for the state (q, q̇) under torque τ. Must not allocate.
  virtual void acceleration(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                            const Eigen::Ref<const Eigen::VectorXd>& tau, Eigen::VectorXd& qddot) const noexcept = 0;
  /// The address of a parameter by name, or nullptr (used once, when scheduling).
  virtual double* parameter(const std::string& name) = 0;
  /// Throws std::invalid_argument naming the parameter when the current parameters are out of their
  /// bounds (plants with a field table: io::check_bounds); used to refuse a non-physical scheduled change.
  virtual void check_parameters() const {}
  /// Called after a scheduled change (e.g. to recompute derived quantities).
  virtual void parameters_changed() noexcept {}

 private:
  struct Change {
    double t;
    double* target;
    double value;
    double original;
  };
  int joints_;
  double substep_;
  Eigen::VectorXd q0_, qdot0_, q_, qdot_;
  double t_ = 0.0;
  double q_spread_ = 0.0, qdot_spread_ = 0.0;
  Eigen::VectorXd effort_limit_;  // empty: no saturation
  Eigen::VectorXd tau_;           // the saturated command of the current step
  std::vector<Change> changes_;   // sorted by time
  std::size_t next_change_ = 0;
  // inverse-dynamics scratch
  Eigen::VectorXd id_q_, id_v_, id_tau_, id_a0_, id_a_;
  Eigen::MatrixXd id_minv_;
  Eigen::PartialPivLU<Eigen::MatrixXd> id_lu_;
  // RK4 scratch
  Eigen::VectorXd k1q_, k1v_, k2q_, k2v_, k3q_, k3v_, k4q_, k4v_, tq_, tv_, acc_;
};

}  // namespace mcnn::plants
