// The MuJoCo plant against statics and free fall, and its errors.
#include "mcnn/io/atomic_file.hpp"
#include "../test_temp.hpp"
#include "mcnn/io/yaml_reader.hpp"
#include "mcnn/plants/mujoco_plant.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

namespace mcnn::plants {
namespace {

std::string write_model(const std::string& name, const std::string& xml) {
  const auto dir = mcnn::test::temp_dir() / "mcnn_mujoco_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  io::write_file_atomically(path, xml);
  return path;
}

// A 1 kg point-like mass 0.5 m below a damped hinge about y; a vertical hinge (no gravity load) on a
// second body; a free ball far away.
const char* kModel = R"(<mujoco>
  <option timestep="0.001" integrator="RK4" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="link">
      <joint name="swing" type="hinge" axis="0 1 0" damping="0.5"/>
      <geom type="sphere" size="0.01" pos="0 0 -0.5" mass="1"/>
    </body>
    <body name="turntable" pos="3 0 0">
      <joint name="spin" type="hinge" axis="0 0 1" damping="0.1"/>
      <geom type="box" size="0.1 0.1 0.01" mass="0.5"/>
    </body>
    <body name="ball" pos="0 3 0"><freejoint/><geom type="sphere" size="0.05" mass="0.1"/></body>
    <site name="target" pos="1 -2 1"/>
  </worldbody>
</mujoco>)";

MujocoPlantParameters params() {
  MujocoPlantParameters p;
  p.model_path = write_model("pendulum.xml", kModel);
  p.joints = {"swing"};
  return p;
}

TEST(MujocoPlant, HeldTorqueBalancesGravityAtTheStaticAngle) {
  // τ = m g l sin q at equilibrium: sin q = 0.1 / (1 · 9.81 · 0.5).
  MujocoPlant plant(params());
  EXPECT_EQ(plant.joints(), 1);
  EXPECT_DOUBLE_EQ(plant.timestep(), 0.001);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(1, 0.1);
  for (int k = 0; k < 1500; ++k) plant.step(tau, 0.02);  // 30 s, damped
  EXPECT_NEAR(plant.time(), 30.0, 1e-9);
  EXPECT_NEAR(plant.q()[0], std::asin(0.1 / (9.81 * 0.5)), 1e-5);
  EXPECT_NEAR(plant.qdot()[0], 0.0, 1e-6);
}

TEST(MujocoPlant, EffortLimitsTorqueStartHeldJointsAndLoggedBodies) {
  MujocoPlantParameters p = params();
  p.effort_limit = Eigen::VectorXd::Constant(1, 0.05);
  p.held = {{"spin", 0.3, 5.0, 1.0, 0.0}};
  p.torque_start = 1.0;
  p.logged_bodies = {"ball"};
  MujocoPlant plant(p);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(1, 0.1);
  plant.step(tau, 0.5);
  EXPECT_EQ(plant.q()[0], 0.0) << "no torque before torque_start";
  ASSERT_EQ(plant.signal_names(), (std::vector<std::string>{"ball_x", "ball_y", "ball_z"}));
  Eigen::VectorXd s(3);
  plant.signals(s);
  EXPECT_NEAR(s[2], -0.5 * 9.81 * 0.5 * 0.5, 2e-3);  // free fall for 0.5 s
  for (int k = 0; k < 1500; ++k) plant.step(tau, 0.02);
  EXPECT_NEAR(plant.q()[0], std::asin(0.05 / (9.81 * 0.5)), 1e-5) << "command clamped to the effort limit";
  const mjData* d = plant.data();
  EXPECT_NEAR(d->qpos[1], 0.3, 1e-6) << "the held joint (qpos 1) settles at its target";
  plant.reset(0);
  EXPECT_EQ(plant.time(), 0.0);
  EXPECT_EQ(plant.q()[0], 0.0);
}

TEST(MujocoPlant, AMassChangeMovesTheStaticAngleAndAResetRestoresTheModel) {
  MujocoPlantParameters p = params();
  p.changes = {{0.5, "link", 2.0}};  // the 1 kg mass doubles at 0.5 s
  MujocoPlant plant(p);
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(1, 0.05);
  plant.step(tau, 0.4);
  const double before = plant.q()[0];
  for (int k = 0; k < 1500; ++k) plant.step(tau, 0.02);
  // Static balance τ = m g l sin q with m = 2 kg, l = 0.5 m.
  EXPECT_NEAR(plant.q()[0], std::asin(0.05 / (2.0 * 9.81 * 0.5)), 1e-5);
  EXPECT_NEAR(plant.model()->body_mass[1], 2.0, 1e-12);
  plant.reset(0);
  EXPECT_NEAR(plant.model()->body_mass[1], 1.0, 1e-12) << "reset restores the model's mass";
  plant.step(tau, 0.4);
  EXPECT_EQ(plant.q()[0], before) << "the same run before the change";
  // A checkpoint after the change restores the changed mass with the time.
  for (int k = 0; k < 50; ++k) plant.step(tau, 0.02);
  const std::string saved = plant.save_state();
  MujocoPlant copy(p);
  copy.restore_state(saved, "memory");
  EXPECT_NEAR(copy.model()->body_mass[1], 2.0, 1e-12);
  plant.step(tau, 0.02);
  copy.step(tau, 0.02);
  EXPECT_EQ(plant.q()[0], copy.q()[0]);
  p.changes = {{1.0, "nothing", 1.0}};
  EXPECT_THROW(
      {
        try {
          MujocoPlant bad(p);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("mass change: no body named 'nothing'"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
}

// The suite's 3-DOF vertical arm (models/arm3_vertical.xml) held horizontal and at rest: the inverse
// dynamics are the static gravity torques, by hand: shoulder 9.81 (1.5·0.175 + 1.0·0.5 + 0.5·0.725),
// elbow 9.81 (1.0·0.15 + 0.5·0.375), wrist 9.81 · 0.5 · 0.075 (the arm extends along +x and a
// positive rotation about +y lowers it, so holding it takes negative torques).
TEST(MujocoPlant, InverseDynamicsOfTheVerticalArmAtRestAreItsGravityTorques) {
  MujocoPlantParameters p;
  p.model_path = MCNN_SOURCE_DIR "/models/arm3_vertical.xml";
  p.joints = {"shoulder", "elbow", "wrist"};
  MujocoPlant plant(p);
  Eigen::VectorXd tau(3);
  ASSERT_TRUE(
      plant.inverse_dynamics(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), tau));
  EXPECT_NEAR(tau[0], -9.81 * (1.5 * 0.175 + 1.0 * 0.5 + 0.5 * 0.725), 1e-9);
  EXPECT_NEAR(tau[1], -9.81 * (1.0 * 0.15 + 0.5 * 0.375), 1e-9);
  EXPECT_NEAR(tau[2], -9.81 * 0.5 * 0.075, 1e-9);
  // With an acceleration: the extra torque is M q̈ (armature included); the same torque makes the
  // forward simulation accelerate by q̈ (to 1 %: damping and the RK4 stages act within the step).
  const Eigen::Vector3d qddot(0.5, -1.0, 2.0);
  ASSERT_TRUE(plant.inverse_dynamics(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), qddot, tau));
  plant.step(tau, 0.001);  // one physics step (RK4) from rest
  EXPECT_NEAR(plant.qdot()[0] / 0.001, qddot[0], 0.01 * std::abs(qddot[0]));
  EXPECT_NEAR(plant.qdot()[1] / 0.001, qddot[1], 0.01 * std::abs(qddot[1]));
  EXPECT_NEAR(plant.qdot()[2] / 0.001, qddot[2], 0.01 * std::abs(qddot[2]));
}

TEST(MujocoPlant, ErrorsNameTheFileTheJointAndMuJoCosMessage) {
  const auto message = [](const MujocoPlantParameters& p) {
    try {
      MujocoPlant plant(p);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  MujocoPlantParameters p = params();
  p.model_path = "/nonexistent/arm.xml";
  EXPECT_EQ(message(p), "MuJoCo model '/nonexistent/arm.xml': file not found");
  p.model_path = write_model("broken.xml", "<mujoco><worldbody><body><geom type='sphere'/></body></worldbody>");
  EXPECT_NE(message(p).find("MuJoCo rejected the model"), std::string::npos) << message(p);
  p = params();
  p.joints = {"elbow"};
  EXPECT_NE(message(p).find("no joint named 'elbow'"), std::string::npos);
  p = params();
  p.integrator = "leapfrog";
  EXPECT_NE(message(p).find("integrator must be euler, rk4 or implicit"), std::string::npos);
  p = params();
  p.logged_bodies = {"table"};
  EXPECT_NE(message(p).find("no body named 'table'"), std::string::npos);
}

TEST(MujocoPlant, ADroppedBodyIsDroppedAtItsTimeAndAgainWhenItFallsWithSeededPlaces) {
  MujocoPlantParameters p = params();
  p.dropped = MujocoPlantParameters::DroppedBody{"ball", "target", 0.5, 0.0, 0.1, 0.0, 0.2};
  MujocoPlant plant(p);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 24; ++k) plant.step(zero, 0.02);  // 0.48 s: not yet
  EXPECT_EQ(plant.drops(), 0);
  plant.step(zero, 0.02);  // 0.50 s: dropped onto the site, at rest, within the spread
  EXPECT_EQ(plant.drops(), 1);
  const Eigen::Vector3d first = plant.dropped_body_in_site();
  EXPECT_LE(first.head<2>().cwiseAbs().maxCoeff(), 0.1);
  EXPECT_NEAR(first.z(), 0.0, 1e-12);
  // Free fall of 0.2 m takes sqrt(2 · 0.2 / 9.81) = 0.202 s, seen at the next 0.02 s check: a drop
  // every 0.22 s, at 0.50, 0.72, 0.94, 1.16, 1.38, 1.60, 1.82 s.
  for (int k = 0; k < 75; ++k) plant.step(zero, 0.02);  // to 2.0 s
  EXPECT_EQ(plant.drops(), 7);
  const std::vector<std::string> names = plant.signal_names();
  ASSERT_EQ(names.back(), "ball_drops");
  Eigen::VectorXd values(static_cast<Eigen::Index>(names.size()));
  plant.signals(values);
  EXPECT_EQ(values[values.size() - 1], 7.0);
  // The same seed gives the same places, another seed others; reset clears the count.
  const auto first_place = [&](std::uint64_t seed) {
    plant.reset(seed);
    EXPECT_EQ(plant.drops(), 0);
    for (int k = 0; k < 25; ++k) plant.step(zero, 0.02);
    return Eigen::Vector3d(plant.dropped_body_in_site());
  };
  EXPECT_EQ(first_place(3), first_place(3));
  EXPECT_NE(first_place(3), first_place(4));
  p.dropped->body = "link";
  EXPECT_THROW({ MujocoPlant bad(p); }, std::invalid_argument);  // no free joint
}

TEST(MujocoPlant, InitialSpreadIsSeededAndHeldJointsFollowInitialTargetAndRelease) {
  MujocoPlantParameters p = params();
  p.initial_spread = 0.05;
  p.held.push_back(
      {"swing", 0.3, 50.0, 5.0, 1.0, 0.0, 2.0, 3.0});  // 0 until 1 s, then 0.3, clamped to 2 N·m, off at 3 s
  MujocoPlant plant(p);
  plant.reset(11);
  const double start = plant.q()[0];
  EXPECT_NE(start, 0.0);
  EXPECT_LE(std::abs(start), 0.05);
  plant.reset(11);
  EXPECT_EQ(plant.q()[0], start);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 50; ++k) plant.step(zero, 0.02);  // 1 s at the initial target 0 (gravity pulls nothing at 0)
  EXPECT_NEAR(plant.q()[0], 0.0, 0.01);
  for (int k = 0; k < 100; ++k) plant.step(zero, 0.02);  // to 3 s: at 0.3 rad, less the sag kp·Δq = m g l sin q
  EXPECT_NEAR(plant.q()[0], 0.3, 0.06);
  for (int k = 0; k < 100; ++k) plant.step(zero, 0.02);  // released: swings back towards hanging
  EXPECT_LT(std::abs(plant.q()[0]), 0.25);
  // held_spread moves the held targets per repetition: the settled pose at 2 s differs between seeds
  // by the difference of the two draws (within U(±0.04)), and repeats for the same seed.
  p.held_spread = 0.04;
  MujocoPlant spread(p);
  const auto settled = [&](std::uint64_t seed) {
    spread.reset(seed);
    for (int k = 0; k < 100; ++k) spread.step(zero, 0.02);
    return spread.q()[0];
  };
  const double a = settled(1), b = settled(2);
  EXPECT_EQ(settled(1), a);
  EXPECT_GT(std::abs(a - b), 1e-4);
  EXPECT_LT(std::abs(a - b), 0.08 + 0.01);
}

// Hinges about z without gravity: a box with two motors, one with a force-limited position servo, one
// with an unbounded servo, one bare. Box inertia about z: m (0.4² + 0.1²) / 12.
const char* kActuatedModel = R"(<mujoco>
  <option timestep="0.001" integrator="RK4" gravity="0 0 0"/>
  <worldbody>
    <body name="a"><joint name="motorised" type="hinge" axis="0 0 1" damping="0.5"/>
      <geom type="box" size="0.2 0.05 0.05" mass="1"/></body>
    <body name="b" pos="1 0 0"><joint name="servoed" type="hinge" axis="0 0 1" damping="0.5"/>
      <geom type="box" size="0.2 0.05 0.05" mass="1"/></body>
    <body name="c" pos="2 0 0"><joint name="unbounded" type="hinge" axis="0 0 1" damping="0.5"/>
      <geom type="box" size="0.2 0.05 0.05" mass="1"/></body>
    <body name="d" pos="3 0 0"><joint name="bare" type="hinge" axis="0 0 1" damping="0.5"/>
      <geom type="box" size="0.2 0.05 0.05" mass="1"/></body>
  </worldbody>
  <actuator>
    <motor name="big" joint="motorised" gear="2" ctrllimited="true" ctrlrange="-8 6"/>
    <motor name="small" joint="motorised" gear="1" ctrllimited="true" ctrlrange="-1 1"/>
    <position name="servo" joint="servoed" kp="50" forcelimited="true" forcerange="-5 5"/>
    <position name="stiff" joint="unbounded" kp="50"/>
  </actuator>
</mujoco>)";

TEST(MujocoPlant, EffortLimitsComeFromTheModelsActuatorsWhichAreSwitchedOff) {
  MujocoPlantParameters p;
  p.model_path = write_model("actuated.xml", kActuatedModel);
  p.joints = {"motorised", "servoed"};
  MujocoPlant plant(p);
  // Σ |gear| · bound: 2 · min(8, 6) + 1 · 1 = 13 on the motors' joint; the servo's forcerange 5.
  ASSERT_EQ(plant.effort_limit().size(), 2);
  EXPECT_DOUBLE_EQ(plant.effort_limit()[0], 13.0);
  EXPECT_DOUBLE_EQ(plant.effort_limit()[1], 5.0);
  // A command of 100 is clamped to the limits; with the actuators off only damping opposes it, so the
  // speed settles at limit / damping (time constant I / c ≈ 0.03 s). A servo still acting at ctrl = 0
  // would hold the joint near q = 5 / 50.
  for (int k = 0; k < 100; ++k) plant.step(Eigen::Vector2d(100.0, 100.0), 0.01);
  EXPECT_NEAR(plant.qdot()[0], 13.0 / 0.5, 1e-6);
  EXPECT_NEAR(plant.qdot()[1], 5.0 / 0.5, 1e-6);
  EXPECT_GT(plant.q()[1], 5.0);

  p.effort_limit = Eigen::Vector2d(1.0, 2.0);  // the file's limits win
  EXPECT_EQ(MujocoPlant(p).effort_limit(), Eigen::Vector2d(1.0, 2.0));

  // From a plant section: the factory reports the model's limits to the controller.
  const YAML::Node section = YAML::Load("{model: '" + p.model_path + "', joints: [servoed, motorised]}");
  const PlantFactory f = MujocoPlant::from_yaml(io::YamlReader("plant.yaml"), section, "");
  EXPECT_EQ(f.effort_limit, Eigen::Vector2d(5.0, 13.0));
}

TEST(MujocoPlant, ActuatorsThatBoundNoForceOrAJointWithoutOneAreErrorsNamingTheJoint) {
  const auto message = [](const std::vector<std::string>& joints) {
    MujocoPlantParameters p;
    p.model_path = write_model("actuated.xml", kActuatedModel);
    p.joints = joints;
    try {
      MujocoPlant plant(p);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string unbounded = message({"motorised", "unbounded"});
  EXPECT_NE(unbounded.find("joint 'unbounded': its actuator 'stiff' bounds no force"), std::string::npos) << unbounded;
  EXPECT_NE(unbounded.find("set plant.effort_limit"), std::string::npos) << unbounded;
  const std::string bare = message({"servoed", "bare"});
  EXPECT_NE(bare.find("joint 'bare' has no actuator in the model"), std::string::npos) << bare;
  EXPECT_EQ(message({"bare"}), "(no error)") << "no controlled joint has an actuator: no limit, as before";
}

}  // namespace
}  // namespace mcnn::plants
