// Your own loop around the MuJoCo iCub wrist task, with a shipped experiment file doing the set-up
// (model, held arm, ball, reference, PID and circuits): 80 s of architecture IV with the ball, then
// the MAE of the last 4 s trial per wrist joint and how often the ball fell off the tray.
//   build/examples/mcnn_example_icub [experiment.yaml]   (default: examples/icub/appendix_c/archIV_caseA.yaml)
#include <mcnn/control/cerebellar_controller.hpp>
#include <mcnn/experiments/experiment_config.hpp>
#include <mcnn/plants/mujoco_plant.hpp>

#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

using namespace mcnn;

int main(int argc, char** argv) try {
  const std::string file = argc > 1 ? argv[1] : MCNN_SOURCE_DIR "/examples/icub/appendix_c/archIV_caseA.yaml";
  const experiments::ExperimentConfig x = experiments::load_experiment(file);
  auto plant = x.make_plant();
  plant->reset(/*seed=*/1);  // seeded start pose, hold pose and ball drops
  control::CerebellarController controller(x.controller, x.reference);
  const int N = plant->joints();
  Eigen::VectorXd tau(N), mae = Eigen::VectorXd::Zero(N);
  const int ticks = static_cast<int>(std::lround(x.duration / x.dt)),
            last = static_cast<int>(std::lround(x.period / x.dt));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * x.dt;
    if (!control::succeeded(controller.update(t, plant->q(), plant->qdot(), tau))) return 1;
    if (k >= ticks - last) mae += (controller.signals().q_r - plant->q()).cwiseAbs() / last;
    plant->step(tau, x.dt);  // 1 ms MuJoCo steps for one control period, the command held
  }
  std::printf("%s: last-trial MAE [rad] prosup %.4f, yaw %.4f, pitch %.4f", x.name.c_str(), mae[0], mae[1], mae[2]);
  if (const auto* mujoco = dynamic_cast<const plants::MujocoPlant*>(plant.get()))
    std::printf("; ball dropped %d times", mujoco->drops());
  std::printf("\n");
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "mcnn_example_icub: %s\n", e.what());
  return 1;
}
