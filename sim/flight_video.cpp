#include "sim/flight_video.hpp"

#include <chrono>
#include <stdexcept>

#include "render/gl_context.hpp"
#include "render/scene_renderer.hpp"
#include "render/video_encoder.hpp"

namespace quadsim::sim {

namespace {

// the paths of a frame as overlays, `scale` times thicker (the top view is zoomed out)
std::vector<render::Polyline> pathOverlays(const FrameContext& f, double scale) {
  std::vector<render::Polyline> out;
  out.push_back(render::Polyline{*f.reference_path, {0.15f, 0.45f, 1.0f, 0.9f}, 0.015 * scale});
  if (f.local_paths)
    for (const auto& p : *f.local_paths)
      out.push_back(render::Polyline{p, {0.95f, 0.1f, 0.1f, 1.0f}, 0.018 * scale});
  if (f.guide_paths)
    for (const auto& p : *f.guide_paths)
      out.push_back(render::Polyline{p, {0.1f, 0.85f, 0.2f, 0.8f}, 0.008 * scale});
  out.push_back(render::Polyline{*f.flown_path, {1.0f, 0.55f, 0.1f, 1.0f}, 0.02 * scale});
  return out;
}

}  // namespace

FlightVideo::FlightVideo(const std::string& path, const VideoConfig& config,
                         const worlds::World& world)
    : config_(config), world_(world) {
  gl_ = std::make_unique<render::GlContext>(config.width, config.height);
  encoder_ = std::make_unique<render::VideoEncoder>(path, config.width, config.height, config.fps,
                                                    config.crf);
}

FlightVideo::~FlightVideo() = default;

void FlightVideo::onFrame(const FrameContext& frame) {
  const auto start = std::chrono::steady_clock::now();
  mjModel* model = frame.world->model();
  // the renderer is bound to the model of the flight, made on its first frame
  if (model != model_) {
    gl_->makeCurrent();
    renderer_ = std::make_unique<render::SceneRenderer>(model, config_.width, config_.height);
    model_ = model;
    chase_camera_ = mj_name2id(model, mjOBJ_CAMERA, "chase");
    if (chase_camera_ < 0) throw std::runtime_error("video: the model has no camera named 'chase'");
  }
  std::vector<render::Polyline> overlays = pathOverlays(frame, 1.0);

  // occupied voxels near the vehicle
  std::vector<render::Box> boxes;
  if (frame.map && config_.draw_map) {
    const Eigen::Vector3d here = frame.world->state().position;
    const double r2 = config_.draw_map_radius_m * config_.draw_map_radius_m;
    const double half = frame.map->resolution() / 2;
    frame.map->forEachOccupied([&](const planner::map::Index& i) {
      const Eigen::Vector3d c = frame.map->centerOf(i);
      if (c.z() >= config_.draw_map_min_z_m && (c - here).squaredNorm() <= r2)
        boxes.push_back(render::Box{c, half});
    });
  }

  // chase view over the whole frame, top view as an inset in the top-right corner
  const int w = config_.width, h = config_.height;
  gl_->makeCurrent();
  render::View chase;
  chase.camera_id = chase_camera_;
  renderer_->render(frame.world->data(), chase, overlays, 0, 0, w, h, boxes);
  if (config_.top_view) {
    render::View top;
    top.kind = render::View::Kind::kTop;
    top.region_min = world_.bounds_min;
    top.region_max = world_.bounds_max;
    const int iw = w * 2 / 5, ih = h * 2 / 5;
    renderer_->render(frame.world->data(), top, pathOverlays(frame, 3.5), w - iw - 8, h - ih - 8,
                      iw, ih, boxes);
  }
  encoder_->addFrame(renderer_->read());
  render_seconds_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void FlightVideo::finish() { encoder_->finish(); }

long FlightVideo::frames() const { return encoder_->frames(); }

render::Image renderTopView(const worlds::World& world, const FrameContext& frame, int width,
                            int height) {
  render::GlContext gl(width, height);
  gl.makeCurrent();
  mjModel* model = frame.world->model();
  std::vector<render::Box> boxes;
  if (frame.map) {
    const double half = frame.map->resolution() / 2;
    frame.map->forEachOccupied([&](const planner::map::Index& i) {
      const Eigen::Vector3d c = frame.map->centerOf(i);
      if (c.z() >= 0.2 && boxes.size() < 40000) boxes.push_back(render::Box{c, half});
    });
  }
  std::vector<render::Polyline> overlays = pathOverlays(frame, 3.0);
  {  // the world's bounds, in white near the ground: the region the mission must keep within
    const Eigen::Vector3d lo = world.bounds_min, hi = world.bounds_max;
    const double z = lo.z() + 0.05;
    overlays.push_back(render::Polyline{{{lo.x(), lo.y(), z},
                                         {hi.x(), lo.y(), z},
                                         {hi.x(), hi.y(), z},
                                         {lo.x(), hi.y(), z},
                                         {lo.x(), lo.y(), z}},
                                        {0.95f, 0.95f, 0.95f, 1.0f},
                                        0.04});
  }
  size_t geoms = boxes.size() + 1000;
  for (const auto& p : overlays) geoms += p.points.size();
  render::SceneRenderer renderer(model, width, height, static_cast<int>(geoms));
  render::View top;
  top.kind = render::View::Kind::kTop;
  // the bounds and a margin of 3 % around them, so that their outline shows
  const Eigen::Vector3d pad(0.03 * (world.bounds_max - world.bounds_min).head<2>().maxCoeff(),
                            0.03 * (world.bounds_max - world.bounds_min).head<2>().maxCoeff(), 0);
  top.region_min = world.bounds_min - pad;
  top.region_max = world.bounds_max + pad;
  renderer.render(frame.world->data(), top, overlays, 0, 0, width, height, boxes);
  return renderer.read();
}

}  // namespace quadsim::sim
