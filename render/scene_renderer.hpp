#pragma once
// MuJoCo scene rendering offscreen: chase and top views, overlays (polylines, boxes), and
// pixel readback. Needs a current GL context (render/gl_context.hpp).

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <vector>

namespace quadsim::render {

/// A polyline drawn into the scene as thin capsules.
struct Polyline {
  std::vector<Eigen::Vector3d> points;  ///< m, world frame
  std::array<float, 4> rgba{1, 1, 1, 1};
  double width = 0.02;  ///< m, capsule radius
};

/// An axis-aligned box drawn into the scene (voxels).
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m, world frame
  double half_size = 0.05;                           ///< m
};

/// A camera.
struct View {
  enum class Kind { kModelCamera, kTop };
  Kind kind = Kind::kModelCamera;
  int camera_id = 0;  ///< for kModelCamera: index of a camera in the model
  /// for kTop: the region to frame, m
  Eigen::Vector3d region_min = Eigen::Vector3d(-5, -5, 0);
  Eigen::Vector3d region_max = Eigen::Vector3d(5, 5, 3);
};

/// An image, rows top to bottom, RGB.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

/// Renders a model's scene offscreen. The model's offscreen buffer size is set to the
/// requested size before the rendering context is made.
class SceneRenderer {
 public:
  /// `model` must outlive the renderer. Throws std::runtime_error if the GL context is missing.
  SceneRenderer(mjModel* model, int width, int height, int max_overlay_geoms = 6000);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Renders `view` of `data` with `overlays` into the viewport (x, y, w, h) of the buffer
  /// (origin bottom-left, as in OpenGL).
  void render(mjData* data, const View& view, const std::vector<Polyline>& overlays, int x, int y,
              int w, int h, const std::vector<Box>& boxes = {});

  /// Reads the whole buffer as an image (flipped to top-to-bottom rows).
  Image read();

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  mjModel* model_;
  int width_, height_, max_overlay_geoms_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace quadsim::render
