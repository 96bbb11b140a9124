#include "commands.hpp"
#include "offscreen_renderer.hpp"
#include "progress.hpp"
#include "shared_files.hpp"

#include "mcnn/experiments/experiment_config.hpp"
#include "mcnn/experiments/runner.hpp"
#include "mcnn/plants/mujoco_plant.hpp"

#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcnn::apps {

namespace {

struct RenderOptions {
  std::string experiment, out = "out/render";
  long long seed = -1;
  double fps = 10.0, from = 0.0, until = -1.0;
  int width = 640, height = 480;
  std::string camera;                                                                // a camera of the model, by name
  std::vector<double> lookat;                                                        // empty: the model's centre
  double distance = std::nan(""), azimuth = std::nan(""), elevation = std::nan("");  // NaN: MuJoCo's framing
};

/// The view: `--camera NAME`; else, when no free-camera option is given and the model has cameras,
/// its first one; else a free camera framed as MuJoCo's viewer frames the model
/// (mjv_defaultFreeCamera: its centre, 1.5 × its extent), with the options given replacing those values.
CameraPose choose_camera(const mjModel* m, const RenderOptions& o) {
  CameraPose pose;
  if (!o.camera.empty()) {
    pose.fixed_camera = mj_name2id(m, mjOBJ_CAMERA, o.camera.c_str());
    if (pose.fixed_camera < 0) {
      std::string names;
      for (int i = 0; i < m->ncam; ++i) {
        const char* name = mj_id2name(m, mjOBJ_CAMERA, i);
        names += fmt::format("{}'{}'", names.empty() ? "" : ", ", name ? name : "");
      }
      throw std::invalid_argument(fmt::format("render: the model has no camera named '{}' (its cameras: {})", o.camera,
                                              names.empty() ? "none" : names));
    }
    return pose;
  }
  const bool free = !o.lookat.empty() || !std::isnan(o.distance) || !std::isnan(o.azimuth) || !std::isnan(o.elevation);
  if (!free && m->ncam > 0) {
    pose.fixed_camera = 0;
    return pose;
  }
  mjvCamera framed;
  mjv_defaultFreeCamera(m, &framed);
  for (int k = 0; k < 3; ++k)
    pose.lookat[k] = o.lookat.empty() ? framed.lookat[k] : o.lookat[static_cast<std::size_t>(k)];
  pose.distance = std::isnan(o.distance) ? framed.distance : o.distance;
  pose.azimuth = std::isnan(o.azimuth) ? framed.azimuth : o.azimuth;
  pose.elevation = std::isnan(o.elevation) ? framed.elevation : o.elevation;
  return pose;
}

int render(const RenderOptions& o) {
  experiments::ExperimentConfig x = experiments::load_experiment(o.experiment);
  if (o.until > 0.0) x.duration = std::min(x.duration, o.until);
  if (!(o.fps > 0.0)) throw std::invalid_argument(fmt::format("render: --fps must be > 0 (got {})", o.fps));
  if (!o.lookat.empty() && o.lookat.size() != 3) throw std::invalid_argument("render: --lookat needs 3 numbers x y z");
  if (!std::isnan(o.distance) && !(o.distance > 0.0))
    throw std::invalid_argument(fmt::format("render: --distance must be > 0 (got {})", o.distance));
  const std::string frames = o.out + "/frames";
  std::filesystem::create_directories(frames);
  for (const auto& entry : std::filesystem::directory_iterator(frames)) std::filesystem::remove(entry.path());
  CameraPose camera;
  std::unique_ptr<OffscreenRenderer> renderer;
  int count = 0;
  double next = o.from;
  experiments::RunOptions ro;
  ro.repetitions = 1;
  ro.jobs = 1;
  ro.write_csv = false;
  if (o.seed >= 0) ro.seed = static_cast<std::uint64_t>(o.seed);
  // Stops the run at Ctrl-C, or as soon as rendering fails (no point simulating on without frames).
  std::atomic<bool> stop{false};
  ro.stop = &stop;
  std::string error;
  ro.observer = [&](int, double t, const plants::Plant& plant) {
    if (InterruptScope::flag().load()) stop.store(true);
    if (t + 1e-9 < next) return;
    const auto* mujoco = dynamic_cast<const plants::MujocoPlant*>(&plant);
    if (!mujoco) {
      error = "render: the experiment's plant is not a MuJoCo plant (plant.type: mujoco)";
      stop.store(true);
      return;
    }
    try {
      if (!renderer) {
        camera = choose_camera(mujoco->model(), o);
        renderer = std::make_unique<OffscreenRenderer>(mujoco->model(), o.width, o.height);
      }
      write_ppm(fmt::format("{}/frame_{:05d}.ppm", frames, count++), renderer->render(mujoco->data(), camera), o.width,
                o.height);
    } catch (const std::exception& e) {
      error = e.what();
      stop.store(true);
    }
    next += 1.0 / o.fps;
  };
  const InterruptScope interrupt;
  (void)experiments::run_experiment(x, o.out, ro);
  if (!error.empty()) throw std::runtime_error(error);
  fmt::print("{} frames of {} ({} x {}, {} per simulated second) in {}\n", count, x.name, o.width, o.height, o.fps,
             frames);
  if (run_python_script("frames_to_animation.py", {frames, fmt::format("{}", o.fps)}).ok()) {
    fmt::print("animation: {}/scene.gif, frames as PNG in {}\n", o.out, frames);
  } else {
    fmt::print("frames are PPM images; scripts/frames_to_animation.py (python3-pil) turns them into PNG and a GIF\n");
  }
  return 0;
}

}  // namespace

std::function<int()> add_render_command(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Run one repetition of a MuJoCo experiment and render it headless to frames and a GIF");
  cmd->add_option("experiment", o->experiment, "Experiment file (YAML) with a MuJoCo plant")->required();
  cmd->add_option("--out", o->out, "Output folder (frames/, scene.gif)")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the repetition (default: the file's)")->check(at_least(0));
  cmd->add_option("--fps", o->fps, "Frames per simulated second")->capture_default_str();
  cmd->add_option("--from", o->from, "First frame at this time [s]")->capture_default_str();
  cmd->add_option("--until", o->until, "Stop the run at this time [s] (default: the file's duration)");
  cmd->add_option("--width", o->width, "Image width [px]")->capture_default_str();
  cmd->add_option("--height", o->height, "Image height [px]")->capture_default_str();
  cmd->add_option("--camera", o->camera,
                  "A camera of the model, by name (default: its first camera; without one, a free camera framing "
                  "the model as MuJoCo's viewer does)");
  cmd->add_option("--lookat", o->lookat, "Free camera: target x y z [m] (default: the model's centre)")->expected(3);
  cmd->add_option("--distance", o->distance, "Free camera: distance [m] (default: 1.5 x the model's extent)");
  cmd->add_option("--azimuth", o->azimuth, "Free camera: azimuth [deg] (default: the model's visual/global)");
  cmd->add_option("--elevation", o->elevation, "Free camera: elevation [deg] (default: the model's visual/global)");
  return [o] { return render(*o); };
}

}  // namespace mcnn::apps
