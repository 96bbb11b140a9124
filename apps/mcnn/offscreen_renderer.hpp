#pragma once
// Headless rendering of a MuJoCo model to RGB images: an EGL context without a window (Mesa's
// surfaceless platform, software rendering via llvmpipe when there is no GPU) and MuJoCo's
// offscreen framebuffer. Not real-time code: for pictures of experiments.

#include <cstdint>
#include <string>
#include <vector>

struct mjModel_;
struct mjData_;

namespace mcnn::apps {

/// Where the camera looks from: a free camera orbiting `lookat` (MuJoCo's azimuth/elevation in degrees),
/// or, with `fixed_camera` ≥ 0, the model's camera of that id (the other fields unused).
struct CameraPose {
  double lookat[3] = {0.0, 0.0, 0.0};
  double distance = 1.0;
  double azimuth = 90.0;
  double elevation = -30.0;
  int fixed_camera = -1;
};

class OffscreenRenderer {
 public:
  /// Creates the GL context and MuJoCo's render context for `model` at width × height pixels (at most
  /// the model's <visual><global offwidth offheight>). Throws std::runtime_error naming the failing
  /// step (no EGL display, no OpenGL config, ...) when this machine cannot render.
  OffscreenRenderer(const mjModel_* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// Renders the state `data` seen from `camera`; returns width × height × 3 bytes, top row first.
  const std::vector<std::uint8_t>& render(const mjData_* data, const CameraPose& camera);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Impl;
  void release() noexcept;  // frees the contexts; safe to call twice
  Impl* impl_;
  int width_, height_;
  std::vector<std::uint8_t> pixels_, flipped_;
};

/// Writes an RGB image as binary PPM (P6), atomically.
void write_ppm(const std::string& path, const std::vector<std::uint8_t>& rgb, int width, int height);

}  // namespace mcnn::apps
