#pragma once
/// @file
/// A plant simulated by MuJoCo (Debian's libmujoco-dev 2.2.2): any MJCF model, with named hinge or
/// slide joints mapped to the controller's joints and torque-controlled (generalised force added to
/// the joint, clamped to its effort limit, held for the control period; the model's own actuators on
/// the joints mcnn drives are switched off, and their force bounds give the default effort limits),
/// other joints held at a position by a stiff PD, the physics timestep and integrator from the
/// configuration, seeded perturbations of the initial state, and a free body (a ball) dropped onto a
/// target at a given time and again whenever it falls off.

#include "mcnn/io/field_table.hpp"
#include "mcnn/plants/plant.hpp"
#include "mcnn/plants/plant_factory.hpp"

#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace mcnn::plants {

struct MujocoPlantParameters {
  std::string model_path;           ///< MJCF file
  std::vector<std::string> joints;  ///< controlled joints, in the controller's order
  /// |τ_n| ≤ limit_n [N·m or N]. Empty: the model's, from the actuators on each controlled joint (Σ |gear|
  /// times the force bound of each: its two-sided forcerange, or |gain| times the ctrlrange of a
  /// ctrl-limited motor); no limit when no controlled joint has an actuator; an error when some have
  /// and one cannot be bounded.
  Eigen::VectorXd effort_limit;
  /// Joints held by the PD τ = clamp(kp (q* − q) − kd q̇, ±effort) with q* = `position` from `start`
  /// seconds on; before `start` q* = `initial`, or the joint is free when `initial` is NaN. From
  /// `release` seconds on the PD is off (e.g. a controlled joint held in position mode until its
  /// torque control starts, as a real robot switches control modes). On a controlled joint the PD
  /// replaces the commanded torque until `release`.
  struct HeldJoint {
    std::string joint;
    double position = 0.0;
    double kp = 100.0;
    double kd = 10.0;
    double start = 0.0;
    double initial = std::numeric_limits<double>::quiet_NaN();
    double effort = std::numeric_limits<double>::infinity();   ///< |τ| limit of the PD [N·m]
    double release = std::numeric_limits<double>::infinity();  ///< PD off from this time [s]

    static constexpr auto fields() {
      using H = HeldJoint;
      using io::field;
      return std::make_tuple(field("joint", &H::joint, "the held joint's name in the model"),
                             field("position", &H::position, "target q* from `start` on", "rad"),
                             field("kp", &H::kp, "PD stiffness", "N·m/rad", io::non_negative),
                             field("kd", &H::kd, "PD damping", "N·m·s/rad", io::non_negative),
                             field("start", &H::start, "time from which q* = position", "s"),
                             field("initial", &H::initial, "target before `start` (absent: free)", "rad"),
                             field("effort", &H::effort, "|τ| limit of the PD", "N·m", io::positive),
                             field("release", &H::release, "time from which the PD is off", "s"));
    }
  };
  std::vector<HeldJoint> held;
  double timestep = 0.0;      ///< physics step [s]; 0 = the model's
  std::string integrator;     ///< "euler", "rk4", "implicit"; empty = the model's
  double torque_start = 0.0;  ///< controlled joints receive the commanded torque from this time on (0 before)
  std::vector<std::string> logged_bodies;  ///< bodies whose world position is logged as ground truth
  /// At reset each controlled joint starts at its model position plus U(−s, s) [rad or m], seeded.
  double initial_spread = 0.0;
  /// At reset each held joint's targets (`initial` and `position`) move by one draw of U(−s, s),
  /// seeded: the pose the robot holds differs slightly between repetitions.
  double held_spread = 0.0;
  /// A body with a free joint (e.g. a ball) that waits where the model puts it, is dropped onto a
  /// site at `first_drop` seconds and dropped again whenever it falls `fall_below` metres below the
  /// site. Each drop puts its centre `height` above the site (world z) at a seeded horizontal offset
  /// U(−spread, spread) in world x and y, with a seeded horizontal velocity U(−speed, speed), at rest
  /// otherwise. Checked once per control period.
  struct DroppedBody {
    std::string body;
    std::string site;
    double first_drop = 5.0;  ///< s; negative = never dropped
    double height = 0.05;
    double spread = 0.05;
    double speed = 0.05;
    double fall_below = 0.1;

    static constexpr auto fields() {
      using D = DroppedBody;
      using io::field;
      return std::make_tuple(
          field("body", &D::body, "the body with a free joint"), field("site", &D::site, "the site it is dropped onto"),
          field("first_drop", &D::first_drop, "time of the first drop (negative: never)", "s"),
          field("height", &D::height, "drop height above the site", "m", io::non_negative),
          field("spread", &D::spread, "horizontal offset U(−spread, spread)", "m", io::non_negative),
          field("speed", &D::speed, "horizontal velocity U(−speed, speed)", "m/s", io::non_negative),
          field("fall_below", &D::fall_below, "redropped this far below the site", "m", io::non_negative));
    }
  };
  std::optional<DroppedBody> dropped;
  /// A body whose mass becomes `mass` at `time` (e.g. a payload picked up by a gripper); its inertia
  /// tensor is scaled by the same factor (same shape, same density). Applied at the first physics step
  /// that starts at or after `time`; a reset restores the model's masses.
  struct MassChange {
    double time = 0.0;
    std::string body;
    double mass = 0.0;

    static constexpr auto fields() {
      using M = MassChange;
      using io::field;
      return std::make_tuple(field("time", &M::time, "when the mass changes", "s"),
                             field("body", &M::body, "the body's name in the model"),
                             field("mass", &M::mass, "its new mass (> 0)", "kg", io::positive));
    }
  };
  std::vector<MassChange> changes;

  static int joint_count(const MujocoPlantParameters& p) { return static_cast<int>(p.joints.size()); }
  /// Keys of a `plant: {type: mujoco, ...}` section (the model path is relative to the experiment file).
  static constexpr auto fields() {
    using P = MujocoPlantParameters;
    using io::field;
    return std::make_tuple(
        field("model", &P::model_path, "MJCF file"),
        field("joints", &P::joints, "controlled joints, in the controller's order"),
        io::sized_field("effort_limit", &P::effort_limit, &P::joint_count,
                        "|τ_n| limit per controlled joint (absent: the model's actuators' limits)", "N·m",
                        io::positive),
        field("held", &P::held,
              "joints held by a PD: list of {joint, position, kp, kd, start, initial, effort, release}"),
        field("timestep", &P::timestep, "physics step (0: the model's)", "s", io::non_negative),
        field("integrator", &P::integrator, "euler, rk4 or implicit (empty: the model's)"),
        field("torque_start", &P::torque_start, "the commanded torque acts from this time on", "s"),
        field("logged_bodies", &P::logged_bodies, "bodies whose world position is logged"),
        field("initial_spread", &P::initial_spread, "U(−s, s) added to each controlled joint at reset", "rad",
              io::non_negative),
        field("held_spread", &P::held_spread, "U(−s, s) added to each held joint's targets at reset", "rad",
              io::non_negative),
        field("dropped_body", &P::dropped, "a free body dropped onto a site, again whenever it falls off"),
        field("changes", &P::changes, "body mass changes: list of {time, body, mass}"));
  }
};

class MujocoPlant final : public Plant {
 public:
  /// Loads and checks everything; throws std::runtime_error with MuJoCo's message for a model it
  /// rejects, and std::invalid_argument naming a joint or body that is not in the model, a joint that
  /// is not a hinge/slide, or a bad setting.
  explicit MujocoPlant(const MujocoPlantParameters& p);
  /// Reads a `plant: {type: mujoco, ...}` section (the fields of MujocoPlantParameters; the model
  /// path relative to `dir`) and loads the model once, so that MuJoCo's errors and unknown joints are
  /// reported at the section.
  static PlantFactory from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  int joints() const noexcept override { return static_cast<int>(qpos_adr_.size()); }
  void reset(std::uint64_t seed) override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& tau, double duration) noexcept override;
  const Eigen::VectorXd& q() const noexcept override { return q_; }
  const Eigen::VectorXd& qdot() const noexcept override { return qdot_; }
  double time() const noexcept override;
  /// The whole of MuJoCo's mjData (its buffer and scalars, so that even derived quantities such as
  /// body positions are those of the saved moment), the generator of the seeded draws, the drop count
  /// and the held joints' offsets.
  std::string save_state() const override;
  void restore_state(const std::string& bytes, const std::string& where) override;
  std::vector<std::string> signal_names() const override;
  void signals(Eigen::Ref<Eigen::VectorXd> values) const noexcept override;

  /// MuJoCo's mj_inverse on a preallocated copy of the current mjData with the controlled joints'
  /// q, q̇, q̈ replaced (every other degree of freedom keeps its state and acceleration): the
  /// generalised forces qfrc_inverse of the controlled joints. Real-time safe.
  bool inverse_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                        const Eigen::Ref<const Eigen::VectorXd>& qddot,
                        Eigen::Ref<Eigen::VectorXd> tau) noexcept override;
  /// The effort limits in force: MujocoPlantParameters::effort_limit, or the model's (see there); empty = none.
  const Eigen::VectorXd& effort_limit() const noexcept { return p_.effort_limit; }
  /// The physics step in use [s].
  double timestep() const noexcept;
  /// How often the dropped body was dropped since reset (the first drop included); 0 without one.
  int drops() const noexcept { return drops_; }
  /// The dropped body's centre in the frame of its target site [m] (zero without one).
  Eigen::Vector3d dropped_body_in_site() const noexcept;
  /// Raw access for advanced users (e.g. rendering); valid while the plant lives.
  const mjModel_* model() const noexcept { return model_; }
  const mjData_* data() const noexcept { return data_; }

 private:
  void read_state() noexcept;
  /// The model's masses and inertias with every change whose time is ≤ t applied (no allocation).
  void apply_mass_changes(double t) noexcept;
  void drop_body() noexcept;
  MujocoPlantParameters p_;
  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  mjData_* inverse_data_ = nullptr;  // scratch of inverse_dynamics
  std::vector<int> qpos_adr_, dof_adr_;
  struct Held {
    int qpos, dof;
    double position, kp, kd, start, initial, effort, release;
    double offset = 0.0;  // this repetition's draw of held_spread
  };
  std::vector<Held> held_;
  std::vector<int> bodies_;
  struct Change {
    double time, mass;
    int body;
  };
  std::vector<Change> changes_;           // sorted by time
  std::vector<double> original_mass_;     // per change: the body's mass in the model
  std::vector<double> original_inertia_;  // per change: its 3 principal inertias
  std::size_t applied_changes_ = 0;
  int drop_qpos_ = -1, drop_dof_ = -1, drop_body_ = -1, drop_site_ = -1;
  int drops_ = 0;
  std::mt19937_64 rng_;
  Eigen::VectorXd q_, qdot_;
};

}  // namespace mcnn::plants
