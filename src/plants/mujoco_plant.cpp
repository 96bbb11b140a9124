#include "mcnn/plants/mujoco_plant.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

namespace mcnn::plants {

MujocoPlant::MujocoPlant(const MujocoPlantParameters& p) : p_(p) {
  if (!std::filesystem::exists(p.model_path)) throw std::runtime_error(fmt::format("MuJoCo model '{}': file not found", p.model_path));
  char error[1000] = "";
  model_ = mj_loadXML(p.model_path.c_str(), nullptr, error, sizeof(error));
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
  for (const std::string& name : p.joints) {
    const int id = joint(name);
    qpos_adr_.push_back(model_->jnt_qposadr[id]);
    dof_adr_.push_back(model_->jnt_dofadr[id]);
  }
  if (p.effort_limit.size() != 0 && (p.effort_limit.size() != static_cast<Eigen::Index>(p.joints.size()) || !(p.effort_limit.minCoeff() > 0.0))) {
    fail(fmt::format("effort_limit needs {} entries > 0, or none", p.joints.size()));
  }
  for (const auto& h : p.held) {
    const int id = joint(h.joint);
    held_.push_back({model_->jnt_qposadr[id], model_->jnt_dofadr[id], h.position, h.kp, h.kd, h.start});
  }
  for (const std::string& name : p.logged_bodies) {
    const int id = mj_name2id(model_, mjOBJ_BODY, name.c_str());
    if (id < 0) fail(fmt::format("no body named '{}'", name));
    bodies_.push_back(id);
  }
  data_ = mj_makeData(model_);
  q_ = Eigen::VectorXd::Zero(joints());
  qdot_ = Eigen::VectorXd::Zero(joints());
  reset(0);
}

MujocoPlant::~MujocoPlant() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void MujocoPlant::reset(std::uint64_t /*seed*/) {
  mj_resetData(model_, data_);
  mj_forward(model_, data_);
  read_state();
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
    const bool torque_on = data_->time >= p_.torque_start - 1e-12;
    for (int n = 0; n < joints(); ++n) {
      double u = torque_on ? tau[n] : 0.0;
      if (p_.effort_limit.size() != 0) u = std::clamp(u, -p_.effort_limit[n], p_.effort_limit[n]);
      data_->qfrc_applied[dof_adr_[static_cast<std::size_t>(n)]] = u;
    }
    for (const Held& h : held_) {
      data_->qfrc_applied[h.dof] =
          data_->time >= h.start ? h.kp * (h.position - data_->qpos[h.qpos]) - h.kd * data_->qvel[h.dof] : 0.0;
    }
    mj_step(model_, data_);
  }
  read_state();
}

double MujocoPlant::time() const noexcept { return data_->time; }
double MujocoPlant::timestep() const noexcept { return model_->opt.timestep; }

std::vector<std::string> MujocoPlant::signal_names() const {
  std::vector<std::string> names;
  for (const std::string& b : p_.logged_bodies) {
    for (const char* axis : {"x", "y", "z"}) names.push_back(fmt::format("{}_{}", b, axis));
  }
  return names;
}

void MujocoPlant::signals(Eigen::Ref<Eigen::VectorXd> values) const noexcept {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    for (int k = 0; k < 3; ++k) values[static_cast<Eigen::Index>(3 * i) + k] = data_->xpos[3 * bodies_[i] + k];
  }
}

}  // namespace mcnn::plants
