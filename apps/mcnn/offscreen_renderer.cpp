#include "offscreen_renderer.hpp"

#include "mcnn/io/atomic_file.hpp"

#include <EGL/egl.h>
#include <fmt/format.h>
#include <mujoco/mujoco.h>

#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace mcnn::apps {

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  const mjModel* model = nullptr;
  mjvScene scene;
  mjvOption option;
  mjrContext render;
  bool scene_made = false, render_made = false;
};

OffscreenRenderer::OffscreenRenderer(const mjModel_* model, int width, int height)
    : impl_(new Impl), width_(width), height_(height) {
  const auto fail = [&](const std::string& step) {
    const EGLint code = eglGetError();
    release();
    throw std::runtime_error(fmt::format(
        "cannot render headless: {} (EGL error 0x{:x}; needs Mesa's EGL: libegl1, libegl-mesa0, libgl1-mesa-dri)", step,
        code));
  };
  // Without a display server, Mesa's surfaceless platform gives a context without any window.
  ::setenv("EGL_PLATFORM", "surfaceless", 0);
  impl_->display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (impl_->display == EGL_NO_DISPLAY || !eglInitialize(impl_->display, &major, &minor)) fail("no EGL display");
  const EGLint config_attributes[] = {EGL_SURFACE_TYPE,
                                      EGL_PBUFFER_BIT,
                                      EGL_RED_SIZE,
                                      8,
                                      EGL_GREEN_SIZE,
                                      8,
                                      EGL_BLUE_SIZE,
                                      8,
                                      EGL_ALPHA_SIZE,
                                      8,
                                      EGL_DEPTH_SIZE,
                                      24,
                                      EGL_RENDERABLE_TYPE,
                                      EGL_OPENGL_BIT,
                                      EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  if (!eglChooseConfig(impl_->display, config_attributes, &config, 1, &configs) || configs < 1)
    fail("no OpenGL configuration");
  if (!eglBindAPI(EGL_OPENGL_API)) fail("no desktop OpenGL API");
  impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (impl_->context == EGL_NO_CONTEXT) fail("no OpenGL context");
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    fail("cannot make the context current");
  impl_->model = model;
  mjv_defaultScene(&impl_->scene);
  mjv_defaultOption(&impl_->option);
  mjr_defaultContext(&impl_->render);
  mjv_makeScene(model, &impl_->scene, 2000);
  impl_->scene_made = true;
  mjr_makeContext(model, &impl_->render, mjFONTSCALE_100);
  impl_->render_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->render);
  if (impl_->render.currentBuffer != mjFB_OFFSCREEN) fail("no offscreen framebuffer");
  if (width > impl_->render.offWidth || height > impl_->render.offHeight || width < 1 || height < 1) {
    const int w = impl_->render.offWidth, h = impl_->render.offHeight;
    release();
    throw std::invalid_argument(
        fmt::format("render size {} x {} must be between 1 x 1 and the model's offscreen buffer {} x {} "
                    "(<visual><global offwidth offheight>)",
                    width, height, w, h));
  }
  pixels_.resize(static_cast<std::size_t>(3 * width * height));
  flipped_.resize(pixels_.size());
}

OffscreenRenderer::~OffscreenRenderer() { release(); }

void OffscreenRenderer::release() noexcept {
  if (!impl_) return;
  if (impl_->render_made) mjr_freeContext(&impl_->render);
  if (impl_->scene_made) mjv_freeScene(&impl_->scene);
  if (impl_->context != EGL_NO_CONTEXT) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(impl_->display, impl_->context);
  }
  if (impl_->display != EGL_NO_DISPLAY) eglTerminate(impl_->display);
  delete impl_;
  impl_ = nullptr;
}

const std::vector<std::uint8_t>& OffscreenRenderer::render(const mjData_* data, const CameraPose& pose) {
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  if (pose.fixed_camera >= 0) {
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = pose.fixed_camera;
  } else {
    camera.type = mjCAMERA_FREE;
    for (int k = 0; k < 3; ++k) camera.lookat[k] = pose.lookat[k];
    camera.distance = pose.distance;
    camera.azimuth = pose.azimuth;
    camera.elevation = pose.elevation;
  }
  // mjv_updateScene reads the model and data only; MuJoCo's signature is not const.
  mjv_updateScene(impl_->model, const_cast<mjData*>(data), &impl_->option, nullptr, &camera, mjCAT_ALL, &impl_->scene);
  const mjrRect viewport = {0, 0, width_, height_};
  mjr_render(viewport, &impl_->scene, &impl_->render);
  mjr_readPixels(pixels_.data(), nullptr, viewport, &impl_->render);
  const std::size_t row = static_cast<std::size_t>(3 * width_);
  for (int y = 0; y < height_; ++y) {  // OpenGL's first row is the bottom one
    std::memcpy(flipped_.data() + static_cast<std::size_t>(y) * row,
                pixels_.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row);
  }
  return flipped_;
}

void write_ppm(const std::string& path, const std::vector<std::uint8_t>& rgb, int width, int height) {
  std::string bytes = fmt::format("P6\n{} {}\n255\n", width, height);
  bytes.append(reinterpret_cast<const char*>(rgb.data()), rgb.size());
  io::write_file_atomically(path, bytes);
}

}  // namespace mcnn::apps
