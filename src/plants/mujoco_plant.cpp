#include "mcnn/plants/mujoco_plant.hpp"
#include "mcnn/io/per_joint_limit.hpp"

#include "io/binary_archive.hpp"
#include "mcnn/io/field_yaml.hpp"

#include <cstring>

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>

namespace mcnn::plants {

namespace {

/// Whether actuator a of model m drives joint `jnt` (MuJoCo's joint and joint-in-parent transmissions).
bool drives_joint(const mjModel* m, int a, int jnt) {
  const int type = m->actuator_trntype[a];
  return (type == mjTRN_JOINT || type == mjTRN_JOINTINPARENT) && m->actuator_trnid[2 * a] == jnt;
}

/// The bound on |force| of actuator a that holds in both directions, or 0 when the model bounds it
/// nowhere: the smaller magnitude of its forcerange when force-limited, else, for a ctrl-limited
/// direct motor (fixed gain, no bias, no activation dynamics: force = gain·ctrl), |gain| times the
/// smaller magnitude of its ctrlrange.
double actuator_force_bound(const mjModel* m, int a) {
  const auto two_sided = [](const mjtNum* range) { return std::min(std::abs(range[0]), std::abs(range[1])); };
  if (m->actuator_forcelimited[a]) return two_sided(m->actuator_forcerange + 2 * a);
  const bool motor = m->actuator_gaintype[a] == mjGAIN_FIXED && m->actuator_biastype[a] == mjBIAS_NONE &&
                     m->actuator_dyntype[a] == mjDYN_NONE;
  if (motor && m->actuator_ctrllimited[a])
    return std::abs(m->actuator_gainprm[mjNGAIN * a]) * two_sided(m->actuator_ctrlrange + 2 * a);
  return 0.0;
}

/// The effort limits of the controlled joints `ids` (names `names`) from the model's actuators:
/// limit_n = Σ |gear_a| · F_a over the actuators a on joint n (actuator_force_bound). Empty when no
/// controlled joint has an actuator; a reason naming the joint when some have and one cannot be bounded.
Eigen::VectorXd model_effort_limits(const mjModel* m, const std::vector<int>& ids,
                                    const std::vector<std::string>& names, std::string& problem) {
  Eigen::VectorXd limit = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(ids.size()));
  std::vector<int> count(ids.size(), 0);
  for (std::size_t n = 0; n < ids.size(); ++n) {
    for (int a = 0; a < m->nu; ++a) {
      if (!drives_joint(m, a, ids[n])) continue;
      ++count[n];
      const double bound = actuator_force_bound(m, a);
      if (!(bound > 0.0) || !std::isfinite(bound)) {
        const char* name = mj_id2name(m, mjOBJ_ACTUATOR, a);
        problem = fmt::format(
            "joint '{}': its actuator {} bounds no force in both directions (no two-sided forcerange, and not a "
            "ctrl-limited motor); set plant.effort_limit",
            names[n], name ? fmt::format("'{}'", name) : fmt::format("#{}", a));
        return {};
      }
      limit[static_cast<Eigen::Index>(n)] += std::abs(m->actuator_gear[6 * a]) * bound;
    }
  }
  if (std::all_of(count.begin(), count.end(), [](int c) { return c == 0; })) return {};
  for (std::size_t n = 0; n < ids.size(); ++n) {
    if (count[n] == 0) {
      problem = fmt::format(
          "joint '{}' has no actuator in the model while other controlled joints have: set plant.effort_limit",
          names[n]);
      return {};
    }
  }
  return limit;
}

}  // namespace

MujocoPlant::MujocoPlant(const MujocoPlantParameters& p) : p_(p) {
  if (!std::filesystem::exists(p.model_path))
    throw std::runtime_error(fmt::format("MuJoCo model '{}': file not found", p.model_path));
  char error[1000] = "";
  {
    // Repetitions make their plants in parallel; MuJoCo's XML compiler is not documented as
    // thread-safe, so loads are serialised (set-up only, never on the step path).
    static std::mutex load_mutex;
    const std::lock_guard<std::mutex> lock(load_mutex);
    model_ = mj_loadXML(p.model_path.c_str(), nullptr, error, sizeof(error));
  }
  if (!model_) throw std::runtime_error(fmt::format("MuJoCo rejected the model '{}': {}", p.model_path, error));
  const auto fail = [&](const std::string& why) {
    mj_deleteModel(model_);
    model_ = nullptr;
    throw std::invalid_argument(fmt::format("MuJoCo model '{}': {}", p.model_path, why));
  };
  if (p.timestep < 0.0 || !std::isfinite(p.timestep)) fail(fmt::format("timestep must be >= 0 (got {})", p.timestep));
  if (p.timestep > 0.0) model_->opt.timestep = p.timestep;
  if (!p.integrator.empty()) {
    if (p.integrator == "euler") {
      model_->opt.integrator = mjINT_EULER;
    } else if (p.integrator == "rk4") {
      model_->opt.integrator = mjINT_RK4;
    } else if (p.integrator == "implicit") {
      model_->opt.integrator = mjINT_IMPLICIT;
    } else {
      fail(fmt::format("integrator must be euler, rk4 or implicit (got '{}')", p.integrator));
    }
  }
  const auto joint = [&](const std::string& name) {
    const int id = mj_name2id(model_, mjOBJ_JOINT, name.c_str());
    if (id < 0) fail(fmt::format("no joint named '{}'", name));
    const int type = model_->jnt_type[id];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) fail(fmt::format("joint '{}' is not a hinge or slide joint", name));
    return id;
  };
  if (p.joints.empty()) fail("no controlled joints given");
  std::set<std::string> controlled, held;
  std::vector<int> driven;  // the controlled joints, then the held ones: mcnn applies their forces
  for (const std::string& name : p.joints) {
    if (!controlled.insert(name).second) fail(fmt::format("joint '{}' is listed twice in joints", name));
    const int id = joint(name);
    qpos_adr_.push_back(model_->jnt_qposadr[id]);
    dof_adr_.push_back(model_->jnt_dofadr[id]);
    driven.push_back(id);
  }
  const auto n_joints = static_cast<Eigen::Index>(p.joints.size());
  if (p.effort_limit.size() == 0) {
    std::string problem;
    p_.effort_limit = model_effort_limits(model_, driven, p.joints, problem);
    if (!problem.empty()) fail(problem);
  } else if (!io::is_per_joint_limit(p.effort_limit, n_joints)) {
    fail(io::per_joint_limit_problem(p.effort_limit, n_joints, "effort_limit"));
  }
  for (const auto& h : p.held) {
    if (!held.insert(h.joint).second) fail(fmt::format("joint '{}' is listed twice in held", h.joint));
    const int id = joint(h.joint);
    if (!(h.effort > 0.0)) fail(fmt::format("held joint '{}': effort must be > 0 (got {})", h.joint, h.effort));
    held_.push_back({model_->jnt_qposadr[id], model_->jnt_dofadr[id], h.position, h.kp, h.kd, h.start, h.initial,
                     h.effort, h.release});
    driven.push_back(id);
  }
  // The model's actuators on the joints mcnn drives are switched off (zero gear: no joint force), so that
  // a position servo left at ctrl = 0 does not pull against the command; the other actuators see ctrl = 0.
  for (int a = 0; a < model_->nu; ++a) {
    for (const int id : driven)
      if (drives_joint(model_, a, id)) std::fill_n(model_->actuator_gear + 6 * a, 6, 0.0);
  }
  if (!(p.initial_spread >= 0.0)) fail(fmt::format("initial_spread must be >= 0 (got {})", p.initial_spread));
  if (!(p.held_spread >= 0.0)) fail(fmt::format("held_spread must be >= 0 (got {})", p.held_spread));
  if (p.dropped) {
    const auto& d = *p.dropped;
    drop_body_ = mj_name2id(model_, mjOBJ_BODY, d.body.c_str());
    if (drop_body_ < 0) fail(fmt::format("dropped body: no body named '{}'", d.body));
    const int jnt = model_->body_jntadr[drop_body_];
    if (jnt < 0 || model_->jnt_type[jnt] != mjJNT_FREE)
      fail(fmt::format("dropped body '{}' has no free joint", d.body));
    drop_qpos_ = model_->jnt_qposadr[jnt];
    drop_dof_ = model_->jnt_dofadr[jnt];
    drop_site_ = mj_name2id(model_, mjOBJ_SITE, d.site.c_str());
    if (drop_site_ < 0) fail(fmt::format("dropped body: no site named '{}'", d.site));
    if (!(d.height >= 0.0) || !(d.spread >= 0.0) || !(d.speed >= 0.0) || !(d.fall_below > 0.0)) {
      fail("dropped body: height, spread and speed must be >= 0 and fall_below > 0");
    }
  }
  for (const std::string& name : p.logged_bodies) {
    const int id = mj_name2id(model_, mjOBJ_BODY, name.c_str());
    if (id < 0) fail(fmt::format("no body named '{}'", name));
    bodies_.push_back(id);
  }
  for (const auto& c : p.changes) {
    const int id = mj_name2id(model_, mjOBJ_BODY, c.body.c_str());
    if (id <= 0) fail(fmt::format("mass change: no body named '{}'", c.body));
    if (!(c.mass > 0.0) || !std::isfinite(c.mass) || !std::isfinite(c.time))
      fail(fmt::format("mass change of '{}': mass must be finite and > 0, time finite", c.body));
    changes_.push_back({c.time, c.mass, id});
  }
  std::stable_sort(changes_.begin(), changes_.end(), [](const Change& a, const Change& b) { return a.time < b.time; });
  for (const Change& c : changes_) {
    original_mass_.push_back(model_->body_mass[c.body]);
    for (int k = 0; k < 3; ++k) original_inertia_.push_back(model_->body_inertia[3 * c.body + k]);
  }
  data_ = mj_makeData(model_);
  inverse_data_ = mj_makeData(model_);
  q_ = Eigen::VectorXd::Zero(joints());
  qdot_ = Eigen::VectorXd::Zero(joints());
  reset(0);
}

MujocoPlant::~MujocoPlant() {
  if (inverse_data_) mj_deleteData(inverse_data_);
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void MujocoPlant::apply_mass_changes(double t) noexcept {
  // Back to the model's values (newest first, so a body changed twice ends at its original), then
  // forward through the changes that are due.
  for (std::size_t i = changes_.size(); i-- > 0;) {
    model_->body_mass[changes_[i].body] = original_mass_[i];
    for (int k = 0; k < 3; ++k) model_->body_inertia[3 * changes_[i].body + k] = original_inertia_[3 * i + k];
  }
  applied_changes_ = 0;
  while (applied_changes_ < changes_.size() && changes_[applied_changes_].time <= t + 1e-12) {
    const Change& c = changes_[applied_changes_];
    const double factor = c.mass / model_->body_mass[c.body];
    model_->body_mass[c.body] = c.mass;
    for (int k = 0; k < 3; ++k) model_->body_inertia[3 * c.body + k] *= factor;
    ++applied_changes_;
  }
}

void MujocoPlant::reset(std::uint64_t seed) {
  mj_resetData(model_, data_);
  apply_mass_changes(data_->time);
  rng_.seed(seed);
  drops_ = 0;
  if (p_.initial_spread > 0.0) {
    std::uniform_real_distribution<double> u(-p_.initial_spread, p_.initial_spread);
    for (const int adr : qpos_adr_) data_->qpos[adr] += u(rng_);
  }
  std::uniform_real_distribution<double> hold(-p_.held_spread, p_.held_spread);
  for (Held& h : held_) h.offset = p_.held_spread > 0.0 ? hold(rng_) : 0.0;
  mj_forward(model_, data_);
  read_state();
}

void MujocoPlant::drop_body() noexcept {
  const auto& d = *p_.dropped;
  std::uniform_real_distribution<double> offset(-d.spread, d.spread), speed(-d.speed, d.speed);
  const double* site = data_->site_xpos + 3 * drop_site_;
  double* qpos = data_->qpos + drop_qpos_;
  qpos[0] = site[0] + offset(rng_);
  qpos[1] = site[1] + offset(rng_);
  qpos[2] = site[2] + d.height;
  qpos[3] = 1.0;
  qpos[4] = qpos[5] = qpos[6] = 0.0;
  double* qvel = data_->qvel + drop_dof_;
  qvel[0] = speed(rng_);
  qvel[1] = speed(rng_);
  for (int k = 2; k < 6; ++k) qvel[k] = 0.0;
  ++drops_;
  mj_forward(model_, data_);
}

Eigen::Vector3d MujocoPlant::dropped_body_in_site() const noexcept {
  if (drop_body_ < 0) return Eigen::Vector3d::Zero();
  const Eigen::Map<const Eigen::Vector3d> body(data_->xpos + 3 * drop_body_), site(data_->site_xpos + 3 * drop_site_);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(data_->site_xmat + 9 * drop_site_);
  return rotation.transpose() * (body - site);
}

void MujocoPlant::read_state() noexcept {
  for (int n = 0; n < joints(); ++n) {
    q_[n] = data_->qpos[qpos_adr_[static_cast<std::size_t>(n)]];
    qdot_[n] = data_->qvel[dof_adr_[static_cast<std::size_t>(n)]];
  }
}

void MujocoPlant::step(const Eigen::Ref<const Eigen::VectorXd>& tau, double duration) noexcept {
  const int steps = std::max(1, static_cast<int>(std::lround(duration / model_->opt.timestep)));
  for (int s = 0; s < steps; ++s) {
    if (applied_changes_ < changes_.size() && changes_[applied_changes_].time <= data_->time + 1e-12)
      apply_mass_changes(data_->time);
    const bool torque_on = data_->time >= p_.torque_start - 1e-12;
    for (int n = 0; n < joints(); ++n) {
      double u = torque_on ? tau[n] : 0.0;
      if (p_.effort_limit.size() != 0) u = std::clamp(u, -p_.effort_limit[n], p_.effort_limit[n]);
      data_->qfrc_applied[dof_adr_[static_cast<std::size_t>(n)]] = u;
    }
    for (const Held& h : held_) {
      if (data_->time >= h.release) continue;  // released: the controller's torque (or nothing) acts alone
      const bool started = data_->time >= h.start;
      const double target = (started ? h.position : h.initial) + h.offset;
      data_->qfrc_applied[h.dof] =
          std::isnan(target)
              ? 0.0
              : std::clamp(h.kp * (target - data_->qpos[h.qpos]) - h.kd * data_->qvel[h.dof], -h.effort, h.effort);
    }
    mj_step(model_, data_);
  }
  if (p_.dropped) {
    const auto& d = *p_.dropped;
    const bool due = d.first_drop >= 0.0 && data_->time >= d.first_drop - 1e-9;
    const bool fell = data_->xpos[3 * drop_body_ + 2] < data_->site_xpos[3 * drop_site_ + 2] - d.fall_below;
    if (due && (drops_ == 0 || fell)) drop_body();
  }
  read_state();
}

bool MujocoPlant::inverse_dynamics(const Eigen::Ref<const Eigen::VectorXd>& q,
                                   const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                   const Eigen::Ref<const Eigen::VectorXd>& qddot,
                                   Eigen::Ref<Eigen::VectorXd> tau) noexcept {
  const int N = joints();
  if (q.size() != N || qdot.size() != N || qddot.size() != N || tau.size() != N) return false;
  mj_copyData(inverse_data_, model_, data_);
  for (int n = 0; n < N; ++n) {
    const auto i = static_cast<std::size_t>(n);
    inverse_data_->qpos[qpos_adr_[i]] = q[n];
    inverse_data_->qvel[dof_adr_[i]] = qdot[n];
    inverse_data_->qacc[dof_adr_[i]] = qddot[n];
  }
  mj_inverse(model_, inverse_data_);
  for (int n = 0; n < N; ++n) tau[n] = inverse_data_->qfrc_inverse[dof_adr_[static_cast<std::size_t>(n)]];
  return tau.allFinite();
}

double MujocoPlant::time() const noexcept { return data_->time; }
double MujocoPlant::timestep() const noexcept { return model_->opt.timestep; }

std::vector<std::string> MujocoPlant::signal_names() const {
  std::vector<std::string> names;
  for (const std::string& b : p_.logged_bodies) {
    for (const char* axis : {"x", "y", "z"}) names.push_back(fmt::format("{}_{}", b, axis));
  }
  if (p_.dropped) {
    for (const char* axis : {"x", "y", "z"})
      names.push_back(fmt::format("{}_in_{}_{}", p_.dropped->body, p_.dropped->site, axis));
    names.push_back(p_.dropped->body + "_drops");
  }
  return names;
}

void MujocoPlant::signals(Eigen::Ref<Eigen::VectorXd> values) const noexcept {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    for (int k = 0; k < 3; ++k) values[static_cast<Eigen::Index>(3 * i) + k] = data_->xpos[3 * bodies_[i] + k];
  }
  if (p_.dropped) {
    const auto base = static_cast<Eigen::Index>(3 * bodies_.size());
    values.segment<3>(base) = dropped_body_in_site();
    values[base + 3] = drops_;
  }
}

namespace {
constexpr char kMujocoMagic[8] = {'M', 'C', 'N', 'N', 'M', 'J', 'C', '1'};

template <class A>
void describe_data(A& a, mjData_* d) {
  a.scalar("time", d->time);
  a.array("energy", d->energy, 2);
  a.array("solver_fwdinv", d->solver_fwdinv, 2);
  a.scalar("ne", d->ne);
  a.scalar("nf", d->nf);
  a.scalar("nefc", d->nefc);
  a.scalar("ncon", d->ncon);
  a.scalar("solver_iter", d->solver_iter);
  a.scalar("solver_nnz", d->solver_nnz);
}
}  // namespace

std::string MujocoPlant::save_state() const {
  int nbuffer = data_->nbuffer;
  std::string buffer(static_cast<const char*>(data_->buffer), static_cast<std::size_t>(nbuffer));
  int drops = drops_;
  std::mt19937_64 rng = rng_;
  int held = static_cast<int>(held_.size());
  return io::detail::write_record(kMujocoMagic, 1, [&](auto& w) {
    w.scalar("nbuffer", nbuffer);
    describe_data(w, data_);
    w.scalar("buffer", buffer);
    w.scalar("drops", drops);
    io::detail::random_state(w, "rng", rng);
    w.scalar("held", held);
    for (const Held& h : held_) {
      double offset = h.offset;
      w.scalar("held offset", offset);
    }
  });
}

void MujocoPlant::restore_state(const std::string& bytes, const std::string& where) {
  // Everything is read into temporaries (the scalars of mjData into a scratch mjData) and committed
  // only once the whole record has been read.
  const std::unique_ptr<mjData_, void (*)(mjData_*)> scratch(mj_makeData(model_), &mj_deleteData);
  if (!scratch)
    throw std::runtime_error(
        fmt::format("cannot restore MuJoCo plant state '{}': MuJoCo could not allocate data", where));
  std::string buffer;
  int drops = 0;
  std::mt19937_64 rng;
  std::vector<double> offsets(held_.size());
  io::detail::read_record(bytes, kMujocoMagic, 1, "MuJoCo plant state", where, [&](auto& r) {
    int nbuffer = 0, held = 0;
    r.scalar("nbuffer", nbuffer);
    if (nbuffer != data_->nbuffer) {
      throw io::detail::FormatError(
          fmt::format("its MuJoCo data has {} bytes, this model's {}: another model", nbuffer, data_->nbuffer));
    }
    describe_data(r, scratch.get());
    r.scalar("buffer", buffer);
    if (buffer.size() != static_cast<std::size_t>(nbuffer)) throw io::detail::FormatError("buffer of the wrong size");
    r.scalar("drops", drops);
    io::detail::random_state(r, "rng", rng);
    r.scalar("held", held);
    if (held != static_cast<int>(held_.size())) throw io::detail::FormatError("another number of held joints");
    for (double& o : offsets) r.scalar("held offset", o);
  });
  std::memcpy(data_->buffer, buffer.data(), buffer.size());
  data_->time = scratch->time;
  data_->energy[0] = scratch->energy[0];
  data_->energy[1] = scratch->energy[1];
  data_->solver_fwdinv[0] = scratch->solver_fwdinv[0];
  data_->solver_fwdinv[1] = scratch->solver_fwdinv[1];
  data_->ne = scratch->ne;
  data_->nf = scratch->nf;
  data_->nefc = scratch->nefc;
  data_->ncon = scratch->ncon;
  data_->solver_iter = scratch->solver_iter;
  data_->solver_nnz = scratch->solver_nnz;
  drops_ = drops;
  rng_ = rng;
  for (std::size_t i = 0; i < held_.size(); ++i) held_[i].offset = offsets[i];
  apply_mass_changes(data_->time);  // the masses follow from the time
  read_state();
}

PlantFactory MujocoPlant::from_yaml(const io::YamlReader& rd, const YAML::Node& section, const std::string& dir) {
  MujocoPlantParameters m;
  // The effort limits have one entry per controlled joint: read after the joints, wherever they are.
  io::read_fields(rd, section, "plant.", m, {"type", "effort_limit"});
  if (m.model_path.empty()) rd.fail(section, "plant.model", "missing: a mujoco plant needs 'model' (an MJCF file)");
  if (m.joints.empty())
    rd.fail(section, "plant.joints", "missing: a mujoco plant needs the list of controlled 'joints'");
  if (const YAML::Node v = section["effort_limit"]) {
    m.effort_limit =
        io::read_value<Eigen::VectorXd>(rd, v, "plant.effort_limit", io::positive, static_cast<int>(m.joints.size()));
  }
  if (m.dropped && (m.dropped->body.empty() || m.dropped->site.empty())) {
    rd.fail(section["dropped_body"], "plant.dropped_body",
            "needs 'body' (with a free joint) and 'site' (where it is dropped)");
  }
  if (!std::filesystem::path(m.model_path).is_absolute())
    m.model_path = (std::filesystem::path(dir) / m.model_path).string();
  double physics_step = 0.0;
  try {
    const MujocoPlant probe(m);             // a missing file, MuJoCo's errors, unknown joints: reported now
    m.effort_limit = probe.effort_limit();  // the file's, or the model's actuators'
    physics_step = probe.timestep();
  } catch (const std::exception& e) {
    rd.fail(section, "plant", e.what());
  }
  PlantFactory f;
  f.joints = static_cast<int>(m.joints.size());
  f.effort_limit = m.effort_limit;
  f.physics_step = physics_step;
  f.make = [m]() -> std::unique_ptr<Plant> { return std::make_unique<MujocoPlant>(m); };
  return f;
}

}  // namespace mcnn::plants
