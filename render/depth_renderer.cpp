#include "render/depth_renderer.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace quadsim::render {

DepthRenderer::DepthRenderer(mjModel* model, int camera_id, int width, int height, int exclude_body,
                             int tessellation_slices)
    : model_(model),
      camera_id_(camera_id),
      width_(width),
      height_(height),
      exclude_body_(exclude_body) {
  if (camera_id < 0 || camera_id >= model->ncam)
    throw std::invalid_argument("depth: no such camera");
  // this context's offscreen buffer and primitive meshes are made from the model's visual
  // settings: set them for the depth camera, then restore
  const mjVisual saved = model_->vis;
  model_->vis.global.offwidth = width;
  model_->vis.global.offheight = height;
  model_->vis.quality.offsamples = 0;
  if (tessellation_slices > 0) {
    model_->vis.quality.numslices = tessellation_slices;
    model_->vis.quality.numstacks = 1;
  }
  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(model_, &scene_, model_->ngeom + 100);
  mjr_makeContext(model_, &context_, mjFONTSCALE_100);
  model_->vis = saved;
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < width ||
      context_.offHeight < height)
    throw std::runtime_error(
        "MuJoCo: offscreen framebuffer unavailable (is a GL context current?)");
  for (int f : {mjRND_SHADOW, mjRND_REFLECTION, mjRND_SKYBOX, mjRND_FOG, mjRND_HAZE})
    scene_.flags[f] = 0;
  camera_.type = mjCAMERA_FIXED;
  camera_.fixedcamid = camera_id;
  buffer_.resize(static_cast<size_t>(width) * height);
}

DepthRenderer::~DepthRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void DepthRenderer::render(mjData* data, double max_range, std::vector<float>& depth) {
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  const auto t0 = Clock::now();
  mjv_updateScene(model_, data, &option_, nullptr, &camera_, mjCAT_STATIC | mjCAT_DYNAMIC, &scene_);

  // cull: the vehicle, and geoms whose bounding sphere misses the range-limited view cone
  const mjtNum* cam_pos = data->cam_xpos + 3 * camera_id_;
  const mjtNum* cam_mat = data->cam_xmat + 9 * camera_id_;
  const double forward[3] = {-cam_mat[2], -cam_mat[5], -cam_mat[8]};  // camera -z in world
  const double fovy = model_->cam_fovy[camera_id_] * M_PI / 180.0;
  const double tan_y = std::tan(fovy / 2), tan_x = tan_y * width_ / height_;
  const double tan_cone = std::hypot(tan_x, tan_y);
  const double cos_cone = 1.0 / std::sqrt(1 + tan_cone * tan_cone);
  int kept = 0;
  for (int g = 0; g < scene_.ngeom; ++g) {
    const mjvGeom& geom = scene_.geoms[g];
    // only geoms are surfaces the camera sees: sites (markers) and other decor are not drawn
    bool keep = geom.objtype == mjOBJ_GEOM;
    if (keep) {
      const int id = geom.objid;
      if (model_->geom_bodyid[id] == exclude_body_) {
        keep = false;
      } else if (model_->geom_type[id] == mjGEOM_PLANE) {
        // MuJoCo 2.2.2 draws an infinite plane as a large tessellated grid (about 6 ms of the
        // 9 ms of a 640x480 forest frame on llvmpipe); within the sensing range a thin box whose
        // top face is the plane gives the same depth
        mjvGeom& box = scene_.geoms[g];
        const double n[3] = {box.mat[2], box.mat[5], box.mat[8]};  // plane normal (local z)
        double offset = 0;
        for (int i = 0; i < 3; ++i) offset += (cam_pos[i] - box.pos[i]) * n[i];
        const float half_thickness = 0.05f;
        for (int i = 0; i < 3; ++i)
          box.pos[i] = static_cast<float>(cam_pos[i] - (offset + half_thickness) * n[i]);
        box.type = mjGEOM_BOX;
        box.size[0] = box.size[1] =
            static_cast<float>(max_range / cos_cone + 1.0);  // the cone's reach
        box.size[2] = half_thickness;
        box.texid = -1;
      } else {
        const double r = model_->geom_rbound[id];
        double w[3], along = 0;
        for (int i = 0; i < 3; ++i) {
          w[i] = geom.pos[i] - cam_pos[i];
          along += w[i] * forward[i];
        }
        const double dist = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        const double lateral = std::sqrt(std::max(0.0, dist * dist - along * along));
        keep = dist - r <= max_range && along >= -r && lateral <= along * tan_cone + r / cos_cone;
      }
    }
    if (keep) scene_.geoms[kept++] = geom;
  }
  scene_.ngeom = kept;
  last_geoms_ = kept;

  // render and read back depth
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  const mjrRect viewport{0, 0, width_, height_};
  const auto t1 = Clock::now();
  mjr_render(viewport, &scene_, &context_);
  mjr_finish();
  const auto t2 = Clock::now();
  mjr_readPixels(nullptr, buffer_.data(), viewport, &context_);
  const auto t3 = Clock::now();

  // buffer depth -> metres, bottom-up rows -> top-down
  const double n = model_->vis.map.znear * model_->stat.extent;
  const double f = model_->vis.map.zfar * model_->stat.extent;
  const double k = 1.0 - n / f;
  depth.resize(buffer_.size());
  for (int row = 0; row < height_; ++row) {
    const float* src = buffer_.data() + static_cast<size_t>(height_ - 1 - row) * width_;
    float* dst = depth.data() + static_cast<size_t>(row) * width_;
    for (int u = 0; u < width_; ++u) {
      const double z = n / (1.0 - src[u] * k);
      dst[u] = (src[u] >= 1.0f || z > max_range) ? 0.0f : static_cast<float>(z);
    }
  }
  timing_ = Timing{ms(t0, t1), ms(t1, t2), ms(t2, t3), ms(t3, Clock::now())};
}

}  // namespace quadsim::render
