#include "render/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace quadsim::render {
namespace {
constexpr double kTopViewFovyDeg = 8.0;
}  // namespace

SceneRenderer::SceneRenderer(mjModel* model, int width, int height, int max_overlay_geoms)
    : model_(model), width_(width), height_(height), max_overlay_geoms_(max_overlay_geoms) {
  // the offscreen framebuffer takes its size from the model's visual settings
  model_->vis.global.offwidth = width;
  model_->vis.global.offheight = height;
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model_, &scene_, model_->ngeom + max_overlay_geoms + 100);
  mjr_makeContext(model_, &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < width ||
      context_.offHeight < height)
    throw std::runtime_error(
        "MuJoCo: offscreen framebuffer unavailable (is a GL context current?)");
  // no site, joint or frame decorations in videos
  option_.sitegroup[0] = 0;
  buffer_.resize(static_cast<size_t>(width) * height * 3);
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void SceneRenderer::render(mjData* data, const View& view, const std::vector<Polyline>& overlays,
                           int x, int y, int w, int h, const std::vector<Box>& boxes) {
  // camera
  if (view.kind == View::Kind::kModelCamera) {
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = view.camera_id;
  } else {
    const Eigen::Vector3d c = (view.region_min + view.region_max) / 2;
    const Eigen::Vector3d extent = view.region_max - view.region_min;
    const double aspect = static_cast<double>(w) / h;
    const double fovy = kTopViewFovyDeg * M_PI / 180.0;
    const double half_height = std::max(extent.y() / 2, extent.x() / 2 / aspect) * 1.05;
    camera_.type = mjCAMERA_FREE;
    camera_.lookat[0] = c.x();
    camera_.lookat[1] = c.y();
    camera_.lookat[2] = view.region_min.z();
    camera_.elevation = -90;
    camera_.azimuth = 90;  // world +x to the right, +y up in the image
    camera_.distance = half_height / std::tan(fovy / 2) + extent.z();
  }
  mjv_updateScene(model_, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);

  // voxel boxes first (half the overlay budget at most), then the polylines
  const float voxel_rgba[4] = {0.85f, 0.2f, 0.2f, 0.55f};
  const int box_budget =
      std::min<int>(boxes.size(), std::min(max_overlay_geoms_ / 2, scene_.maxgeom - scene_.ngeom));
  for (int b = 0; b < box_budget; ++b) {
    mjvGeom* g = scene_.geoms + scene_.ngeom;
    const mjtNum size[3] = {boxes[b].half_size, boxes[b].half_size, boxes[b].half_size};
    const mjtNum pos[3] = {boxes[b].center.x(), boxes[b].center.y(), boxes[b].center.z()};
    mjv_initGeom(g, mjGEOM_BOX, size, pos, nullptr, voxel_rgba);
    g->category = mjCAT_DECOR;
    ++scene_.ngeom;
  }

  // overlays as capsule connectors, subsampled to fit the scene's geom budget
  int budget = std::min(max_overlay_geoms_, scene_.maxgeom - scene_.ngeom);
  size_t total_segments = 0;
  for (const Polyline& p : overlays)
    total_segments += p.points.size() > 1 ? p.points.size() - 1 : 0;
  const size_t stride = std::max<size_t>(1, (total_segments + budget - 1) / std::max(budget, 1));
  for (const Polyline& p : overlays) {
    for (size_t i = 0; i + 1 < p.points.size() && budget > 0; i += stride) {
      const Eigen::Vector3d& a = p.points[i];
      const Eigen::Vector3d& b = p.points[std::min(i + stride, p.points.size() - 1)];
      if ((b - a).norm() < 1e-6) continue;
      mjvGeom* g = scene_.geoms + scene_.ngeom;
      mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, p.rgba.data());
      mjv_makeConnector(g, mjGEOM_CAPSULE, p.width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
      g->category = mjCAT_DECOR;
      g->emission = 0.4f;
      ++scene_.ngeom;
      --budget;
    }
  }
  // the top view looks from far away through a narrow field of view, close to orthographic
  // (MuJoCo 2.2.2 has no orthographic camera): widen the far plane and narrow the free
  // camera's field of view for this render only
  const float saved_fovy = model_->vis.global.fovy;
  const float saved_zfar = model_->vis.map.zfar;
  if (view.kind == View::Kind::kTop) {
    model_->vis.global.fovy = static_cast<float>(kTopViewFovyDeg);
    model_->vis.map.zfar = static_cast<float>((camera_.distance + 10.0) / model_->stat.extent);
    mjv_updateCamera(model_, data, &camera_, &scene_);
    scene_.flags[mjRND_SKYBOX] = 0;  // the sky box would sit between the far camera and the world
  }
  mjr_render(mjrRect{x, y, w, h}, &scene_, &context_);
  scene_.flags[mjRND_SKYBOX] = 1;
  model_->vis.global.fovy = saved_fovy;
  model_->vis.map.zfar = saved_zfar;
}

Image SceneRenderer::read() {
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  mjr_readPixels(buffer_.data(), nullptr, mjrRect{0, 0, width_, height_}, &context_);
  Image img;
  img.width = width_;
  img.height = height_;
  img.rgb.resize(buffer_.size());
  const size_t row = static_cast<size_t>(width_) * 3;
  for (int r = 0; r < height_; ++r)
    std::memcpy(img.rgb.data() + r * row, buffer_.data() + (height_ - 1 - r) * row, row);
  return img;
}

}  // namespace quadsim::render
