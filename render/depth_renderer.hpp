#pragma once
// Metric depth images from a model camera, rendered offscreen (needs a current GL context).

#include <mujoco/mujoco.h>

#include <vector>

namespace quadsim::render {

/// Renders planar depth (along the camera axis) of one model camera. Geoms of `exclude_body`
/// (the vehicle itself) and geoms that cannot appear within `max_range` inside the field of
/// view are culled from the scene before rendering; shadows, reflections, sky box and fog are
/// off. Depth comes from MuJoCo 2.2.2's ordinary depth buffer: z = n / (1 - d (1 - n/f)) with
/// n = znear * extent and f = zfar * extent.
class DepthRenderer {
 public:
  /// `model` must outlive the renderer. `tessellation_slices` (>= 3, or 0 for the model's
  /// setting) overrides the number of slices of cylinders and spheres in this renderer only.
  DepthRenderer(mjModel* model, int camera_id, int width, int height, int exclude_body,
                int tessellation_slices = 0);
  ~DepthRenderer();
  DepthRenderer(const DepthRenderer&) = delete;
  DepthRenderer& operator=(const DepthRenderer&) = delete;

  /// Renders the camera's view of `data` (whose kinematics must be current). `depth` receives
  /// width * height metres, rows top to bottom; pixels with nothing nearer than `max_range`
  /// get 0 ("no return").
  void render(mjData* data, double max_range, std::vector<float>& depth);

  int width() const { return width_; }
  int height() const { return height_; }
  /// Geoms drawn in the last render (after culling).
  int lastGeomCount() const { return last_geoms_; }
  /// Wall time of the last render's stages, ms: scene update and culling, drawing, depth
  /// readback, conversion to metres.
  struct Timing {
    double scene_ms = 0, draw_ms = 0, readback_ms = 0, convert_ms = 0;
  };
  const Timing& lastTiming() const { return timing_; }

 private:
  mjModel* model_;
  int camera_id_, width_, height_, exclude_body_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<float> buffer_;
  int last_geoms_ = 0;
  Timing timing_;
};

}  // namespace quadsim::render
