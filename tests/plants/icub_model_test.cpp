// The shipped iCub right-arm model (models/icub_right_arm_tray.xml) against the published data of
// docs/model.md §6.2, and 10 simulated seconds of architecture IV on the shipped Appendix-C task.
#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/plants/mujoco_plant.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <memory>
#include <string>

namespace mcnn::plants {
namespace {

const std::string kModel = MCNN_SOURCE_DIR "/models/icub_right_arm_tray.xml";
const std::string kTask = MCNN_SOURCE_DIR "/examples/icub/appendix_c/archIV_caseA.yaml";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

std::unique_ptr<mjModel, ModelDeleter> load_model() {
  char error[1000] = "";
  std::unique_ptr<mjModel, ModelDeleter> m(mj_loadXML(kModel.c_str(), nullptr, error, sizeof(error)));
  EXPECT_TRUE(m) << error;
  return m;
}

// docs/model.md §6.2, one row per body with a joint: joint name, body, mass, axis in the body, limits.
struct PublishedJoint {
  const char* joint;
  const char* body;
  double mass;
  std::array<double, 3> axis;
  double lo, hi;
};
const std::array<PublishedJoint, 7> kPublished = {{
    {"r_shoulder_pitch", "r_shoulder_1", 0.189, {-1.21459e-06, 1, -3.85699e-06}, -1.65806, 0.0872665},
    {"r_shoulder_roll", "r_shoulder_2", 0.179, {3.69422e-06, -1, 5.13352e-13}, 0, 2.80649},
    {"r_shoulder_yaw", "r_shoulder_3", 0.155, {1.49375e-13, 2.59732e-06, -1}, -0.645772, 1.74533},
    {"r_elbow", "r_elbow_1", 0.1, {-3.06312e-12, 1, -5.18329e-17}, 0.0959931, 1.85005},
    {"r_wrist_prosup", "r_forearm", 0.525, {-1.04601e-11, 1, 3.47912e-06}, -0.872665, 0.872665},
    {"r_wrist_pitch", "r_wrist_1", 0.1, {2.31608e-07, 1, -1.99999e-06}, -1.13446, 0.174533},
    {"r_wrist_yaw", "r_hand", 0.213, {-1.51463e-06, 2.34642e-06, 1}, -0.436332, 0.436332},
}};

TEST(IcubModel, MassesJointAxesAndLimitsAreThePublishedOnes) {
  const auto m = load_model();
  ASSERT_TRUE(m);
  for (const PublishedJoint& p : kPublished) {
    SCOPED_TRACE(p.joint);
    const int j = mj_name2id(m.get(), mjOBJ_JOINT, p.joint);
    ASSERT_GE(j, 0);
    EXPECT_EQ(m->jnt_bodyid[j], mj_name2id(m.get(), mjOBJ_BODY, p.body));
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE);
    EXPECT_TRUE(m->jnt_limited[j]);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * j], p.lo);
    EXPECT_DOUBLE_EQ(m->jnt_range[2 * j + 1], p.hi);
    const double norm = std::sqrt(p.axis[0] * p.axis[0] + p.axis[1] * p.axis[1] + p.axis[2] * p.axis[2]);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(m->jnt_axis[3 * j + k], p.axis[static_cast<std::size_t>(k)] / norm, 1e-12);
    EXPECT_DOUBLE_EQ(m->body_mass[m->jnt_bodyid[j]], p.mass);
  }
  // Fixed bodies of the published chain, the tray top and the ball (docs/model.md §6.1: 0.1 kg, 0.01 kg, r = 0.025 m).
  EXPECT_DOUBLE_EQ(m->body_mass[mj_name2id(m.get(), mjOBJ_BODY, "chest")], 4.81);
  EXPECT_DOUBLE_EQ(m->body_mass[mj_name2id(m.get(), mjOBJ_BODY, "r_upper_arm")], 0.729);
  EXPECT_DOUBLE_EQ(m->body_mass[mj_name2id(m.get(), mjOBJ_BODY, "tray")], 0.1);
  EXPECT_DOUBLE_EQ(m->body_mass[mj_name2id(m.get(), mjOBJ_BODY, "ball")], 0.01);
  EXPECT_DOUBLE_EQ(m->geom_size[3 * mj_name2id(m.get(), mjOBJ_GEOM, "ball")], 0.025);
  const int top = mj_name2id(m.get(), mjOBJ_GEOM, "tray_top");  // 0.3 × 0.3 × 0.01 m = 9e−4 m³
  EXPECT_NEAR(8.0 * m->geom_size[3 * top] * m->geom_size[3 * top + 1] * m->geom_size[3 * top + 2], 9e-4, 1e-12);
  // The calibration of docs/model.md §6.2: wrist armature 0.22 / 0.067 / 0.21 kg·m² (prosup / yaw / pitch), damping 0.1.
  for (const auto& [name, armature] :
       {std::pair{"r_wrist_prosup", 0.22}, std::pair{"r_wrist_yaw", 0.067}, std::pair{"r_wrist_pitch", 0.21}}) {
    const int dof = m->jnt_dofadr[mj_name2id(m.get(), mjOBJ_JOINT, name)];
    EXPECT_DOUBLE_EQ(m->dof_armature[dof], armature) << name;
    EXPECT_DOUBLE_EQ(m->dof_damping[dof], 0.1) << name;
  }
}

TEST(IcubModel, TrayIsLevelAtTheHoldPoseAndTheWristLoadsAreTheDocumentedOnes) {
  const auto m = load_model();
  ASSERT_TRUE(m);
  mjData* d = mj_makeData(m.get());
  for (const auto& [name, q] : {std::pair{"r_shoulder_pitch", -0.9}, std::pair{"r_shoulder_roll", 0.1},
                                std::pair{"r_shoulder_yaw", -0.1}, std::pair{"r_elbow", 1.14}}) {
    d->qpos[m->jnt_qposadr[mj_name2id(m.get(), mjOBJ_JOINT, name)]] = q;
  }
  mj_forward(m.get(), d);
  const int site = mj_name2id(m.get(), mjOBJ_SITE, "tray_surface");
  EXPECT_NEAR(d->site_xmat[9 * site + 8], 1.0, 1e-9);  // tray normal · world z
  // Holding torques (gravity; the arm at rest) on the wrist joints, as documented in the MJCF.
  const auto hold = [&](const char* joint) {
    return d->qfrc_bias[m->jnt_dofadr[mj_name2id(m.get(), mjOBJ_JOINT, joint)]];
  };
  EXPECT_NEAR(hold("r_wrist_prosup"), -0.09, 0.01);
  EXPECT_NEAR(hold("r_wrist_yaw"), -0.17, 0.01);
  EXPECT_NEAR(hold("r_wrist_pitch"), 0.0, 0.002);
  mj_deleteData(d);
}

TEST(IcubModel, TenSecondsOfTheTandemSchemeWithTheBallStayFiniteAndTheBallNeverSinksIntoTheTray) {
  experiments::ExperimentConfig x = experiments::load_experiment(kTask);
  ASSERT_EQ(x.controller.architecture, control::Architecture::tandem);
  x.controller.learn_start = 1.0;  // learning and corrections act within the 10 s
  x.controller.correct_start = 4.0;
  auto plant = x.make_plant();
  auto* mujoco = dynamic_cast<MujocoPlant*>(plant.get());
  ASSERT_NE(mujoco, nullptr);
  plant->reset(7);
  control::CerebellarController controller(x.controller, x.reference);
  Eigen::VectorXd tau(3);
  double lowest_on_tray = 1.0;
  bool was_on_tray = false;
  for (int k = 0; k < 500; ++k) {
    const double t = k * x.dt;
    ASSERT_TRUE(control::succeeded(controller.update(t, plant->q(), plant->qdot(), tau))) << "t = " << t;
    plant->step(tau, x.dt);
    ASSERT_TRUE(plant->q().allFinite() && plant->qdot().allFinite() && tau.allFinite()) << "t = " << t;
    const Eigen::Vector3d ball = mujoco->dropped_body_in_site();
    ASSERT_TRUE(ball.allFinite());
    if (std::abs(ball.x()) < 0.12 && std::abs(ball.y()) < 0.12 && ball.z() < 0.2 && ball.z() > -0.05) {
      was_on_tray = true;
      lowest_on_tray = std::min(lowest_on_tray, ball.z());
    }
  }
  EXPECT_NEAR(plant->time(), 10.0, 1e-9);
  EXPECT_GE(mujoco->drops(), 1);  // dropped at 5 s
  ASSERT_TRUE(was_on_tray);
  // Over the tray the ball's centre stays one radius (0.025 m) above the surface, up to contact softness.
  EXPECT_GT(lowest_on_tray, 0.025 - 0.003);
  EXPECT_LT(lowest_on_tray, 0.025 + 0.003);  // and it did come to rest on it
  // The wrist moved under the controller (not frozen by the hold, released at 3 s).
  EXPECT_GT(controller.signals().tau_tot.cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
}  // namespace mcnn::plants
