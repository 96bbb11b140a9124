#pragma once
/// @file
/// A plant simulated by MuJoCo (Debian's libmujoco-dev 2.2.2): any MJCF model, with named hinge or
/// slide joints mapped to the controller's joints and torque-controlled (generalised force added to
/// the joint, clamped to its effort limit, held for the control period), other joints held at a
/// position by a stiff PD, and the physics timestep and integrator from the configuration.

#include "mcnn/plants/plant.hpp"

#include <memory>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace mcnn::plants {

struct MujocoPlantParameters {
  std::string model_path;           ///< MJCF file
  std::vector<std::string> joints;  ///< controlled joints, in the controller's order
  Eigen::VectorXd effort_limit;     ///< |τ_n| ≤ limit_n [N·m]; empty = no limit
  /// Joints held at a target position by τ = kp (q* − q) − kd q̇ from `start` seconds on (before: free).
  struct HeldJoint {
    std::string joint;
    double position = 0.0;
    double kp = 100.0;
    double kd = 10.0;
    double start = 0.0;
  };
  std::vector<HeldJoint> held;
  double timestep = 0.0;       ///< physics step [s]; 0 = the model's
  std::string integrator;      ///< "euler", "rk4", "implicit"; empty = the model's
  double torque_start = 0.0;   ///< controlled joints receive the commanded torque from this time on (0 before)
  std::vector<std::string> logged_bodies;  ///< bodies whose world position is logged as ground truth
};

class MujocoPlant final : public Plant {
 public:
  /// Loads and checks everything; throws std::runtime_error with MuJoCo's message for a model it
  /// rejects, and std::invalid_argument naming a joint or body that is not in the model, a joint that
  /// is not a hinge/slide, or a bad setting.
  explicit MujocoPlant(const MujocoPlantParameters& p);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  int joints() const noexcept override { return static_cast<int>(qpos_adr_.size()); }
  void reset(std::uint64_t seed) override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& tau, double duration) noexcept override;
  const Eigen::VectorXd& q() const noexcept override { return q_; }
  const Eigen::VectorXd& qdot() const noexcept override { return qdot_; }
  double time() const noexcept override;
  std::vector<std::string> signal_names() const override;
  void signals(Eigen::Ref<Eigen::VectorXd> values) const noexcept override;

  /// The physics step in use [s].
  double timestep() const noexcept;
  /// Raw access for advanced users (e.g. rendering); valid while the plant lives.
  const mjModel_* model() const noexcept { return model_; }
  const mjData_* data() const noexcept { return data_; }

 private:
  void read_state() noexcept;
  MujocoPlantParameters p_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  std::vector<int> qpos_adr_, dof_adr_;
  struct Held {
    int qpos, dof;
    double position, kp, kd, start;
  };
  std::vector<Held> held_;
  std::vector<int> bodies_;
  Eigen::VectorXd q_, qdot_;
};

}  // namespace mcnn::plants
