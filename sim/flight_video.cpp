#include "sim/flight_video.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "render/gl_context.hpp"
#include "render/scene_renderer.hpp"
#include "render/video_encoder.hpp"

namespace quadsim::sim {

namespace {

using Rgba = std::array<float, 4>;
constexpr Rgba kReferenceRgba{0.15f, 0.45f, 1.0f, 0.9f};
constexpr Rgba kLocalRgba{0.95f, 0.1f, 0.1f, 1.0f};
constexpr Rgba kGuideRgba{0.1f, 0.85f, 0.2f, 0.8f};
constexpr Rgba kFlownRgba{1.0f, 0.55f, 0.1f, 1.0f};
constexpr Rgba kStartRgba{0.1f, 0.8f, 0.95f, 1.0f};
constexpr Rgba kGoalRgba{0.85f, 0.2f, 0.85f, 1.0f};
constexpr Rgba kBoundsRgba{0.95f, 0.95f, 0.95f, 1.0f};
constexpr Rgba kPanelRgba{0.0f, 0.0f, 0.0f, 0.55f};
// the mean colour of the worlds' ground checker (worlds/mjcf.cpp), for video.ground_texture off
constexpr Rgba kPlainGroundRgba{0.39f, 0.43f, 0.37f, 1.0f};
// the plain ground's grid: lines over the bounds and 10 m round them
constexpr Rgba kGroundGridRgba{0.52f, 0.56f, 0.50f, 1.0f};
constexpr double kGroundGridMarginM = 10.0;

render::View::Grid groundGrid(const worlds::World& world, double spacing) {
  render::View::Grid grid;
  grid.min = world.bounds_min.head<2>().array() - kGroundGridMarginM;
  grid.max = world.bounds_max.head<2>().array() + kGroundGridMarginM;
  grid.spacing = spacing;
  grid.rgba = kGroundGridRgba;
  return grid;
}
constexpr std::array<float, 3> kTextRgb{1.0f, 1.0f, 1.0f};

}  // namespace

std::vector<render::Polyline> pathOverlays(const FrameContext& f, double scale,
                                           double guide_fade_s) {
  std::vector<render::Polyline> out;
  out.push_back(render::Polyline{*f.reference_path, kReferenceRgba, 0.015 * scale});
  if (f.local_paths)
    for (const auto& p : *f.local_paths)
      out.push_back(render::Polyline{p, kLocalRgba, 0.018 * scale});
  if (f.guide_paths)
    for (size_t i = 0; i < f.guide_paths->size(); ++i) {
      Rgba rgba = kGuideRgba;
      if (guide_fade_s > 0 && f.local_path_times && i < f.local_path_times->size()) {
        const double age = f.time - (*f.local_path_times)[i];
        if (age >= guide_fade_s) continue;
        rgba[3] *= static_cast<float>(1 - std::max(0.0, age) / guide_fade_s);
      }
      out.push_back(render::Polyline{(*f.guide_paths)[i], rgba, 0.008 * scale});
    }
  out.push_back(render::Polyline{*f.flown_path, kFlownRgba, 0.02 * scale});
  return out;
}

namespace {

// the start (where the vehicle rests) and the goal, as spheres of `radius`
std::vector<render::Marker> startGoalMarks(const worlds::World& world, double radius) {
  std::vector<render::Marker> marks;
  marks.push_back(
      render::Marker{world.start_position + Eigen::Vector3d(0, 0, radius), radius, kStartRgba});
  if (world.goal) marks.push_back(render::Marker{*world.goal, radius, kGoalRgba});
  return marks;
}

// the world's bounds as a closed line near the ground
render::Polyline boundsOutline(const worlds::World& world, double width) {
  const Eigen::Vector3d lo = world.bounds_min, hi = world.bounds_max;
  const double z = lo.z() + 0.05;
  return render::Polyline{{{lo.x(), lo.y(), z},
                           {hi.x(), lo.y(), z},
                           {hi.x(), hi.y(), z},
                           {lo.x(), hi.y(), z},
                           {lo.x(), lo.y(), z}},
                          kBoundsRgba,
                          width};
}

// the occupied voxels of a map at z >= min_z, sorted by x, then y, then z
std::vector<planner::map::Index> occupiedCells(const planner::map::VoxelMap& map, double min_z) {
  std::vector<planner::map::Index> cells;
  map.forEachOccupied([&](const planner::map::Index& i) {
    if (map.centerOf(i).z() >= min_z) cells.push_back(i);
  });
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  });
  return cells;
}

}  // namespace

std::vector<render::Box> mapBoxes(const std::vector<planner::map::Index>& sorted,
                                  const planner::map::VoxelMap& map, const Eigen::Vector3d& here,
                                  double radius, size_t limit) {
  // a run of cells: x in [x0, x1], y in [y0, y1], z in [z0, z1], voxel indices
  struct Run {
    int x0, x1, y0, y1, z0, z1;
  };
  const double r2 = radius * radius, res = map.resolution();
  // vertical runs (the cells are sorted by x, y, z)
  std::vector<Run> runs;
  const planner::map::Index* last = nullptr;
  for (const planner::map::Index& i : sorted) {
    if (radius > 0 && (map.centerOf(i) - here).squaredNorm() > r2) continue;
    if (last && i.x() == last->x() && i.y() == last->y() && i.z() == last->z() + 1)
      runs.back().z1 = i.z();
    else
      runs.push_back(Run{i.x(), i.x(), i.y(), i.y(), i.z(), i.z()});
    last = &i;
  }
  // runs of equal z extent side by side along y, then strips of equal y and z extent along x
  auto merge = [&runs](auto key, auto next_to, auto grow) {
    std::sort(runs.begin(), runs.end(),
              [&](const Run& a, const Run& b) { return key(a) < key(b); });
    std::vector<Run> out;
    for (const Run& r : runs)
      if (!out.empty() && next_to(out.back(), r))
        grow(out.back(), r);
      else
        out.push_back(r);
    runs.swap(out);
  };
  merge([](const Run& r) { return std::tie(r.x0, r.z0, r.z1, r.y0); },
        [](const Run& a, const Run& b) {
          return a.x0 == b.x0 && a.z0 == b.z0 && a.z1 == b.z1 && b.y0 == a.y1 + 1;
        },
        [](Run& a, const Run& b) { a.y1 = b.y1; });
  merge([](const Run& r) { return std::tie(r.y0, r.y1, r.z0, r.z1, r.x0); },
        [](const Run& a, const Run& b) {
          return a.y0 == b.y0 && a.y1 == b.y1 && a.z0 == b.z0 && a.z1 == b.z1 && b.x0 == a.x1 + 1;
        },
        [](Run& a, const Run& b) { a.x1 = b.x1; });
  std::vector<render::Box> boxes;
  for (const Run& r : runs) {
    if (boxes.size() >= limit) break;
    const Eigen::Vector3d lo = map.centerOf(planner::map::Index(r.x0, r.y0, r.z0));
    const Eigen::Vector3d hi = map.centerOf(planner::map::Index(r.x1, r.y1, r.z1));
    boxes.push_back(render::Box{(lo + hi) / 2, (hi - lo + Eigen::Vector3d::Constant(res)) / 2});
  }
  return boxes;
}

namespace {

std::string fixed(double v, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// lines of text on a dark panel, its top-left corner at (x, top); returns the panel's rectangle
// (x, y, w, h, origin bottom-left)
std::array<int, 4> drawPanel(render::SceneRenderer& r, int x, int top,
                             const std::vector<std::string>& lines) {
  const int line_h = r.textHeight() + 4, pad = r.textHeight() / 2;
  int w = 0;
  for (const std::string& l : lines) w = std::max(w, r.textWidth(l));
  const int h = static_cast<int>(lines.size()) * line_h + 2 * pad;
  r.rectangle(x, top - h, w + 2 * pad, h, kPanelRgba);
  for (size_t i = 0; i < lines.size(); ++i)
    r.text(x + pad, top - pad - static_cast<int>(i + 1) * line_h + 2, lines[i], kTextRgb);
  return {x, top - h, w + 2 * pad, h};
}

// the time, speed, flight state and the planner's last outcome, top left; returns its rectangle
std::array<int, 4> drawHud(render::SceneRenderer& r, const FrameContext& f) {
  std::vector<std::string> lines{
      "t " + fixed(f.time, 1) + " s   " + fixed(f.world->state().velocity.norm(), 2) + " m/s",
      std::string("state ") + controllers::toString(f.state)};
  if (f.local_paths) {
    lines.push_back(f.planner_outcome.empty()
                        ? std::string("planner: on the global trajectory")
                        : "planner: " + f.planner_outcome + " " +
                              fixed(f.time - f.planner_outcome_time, 1) + " s ago");
    lines.push_back("local replans " + std::to_string(f.local_paths->size()));
  }
  return drawPanel(r, 10, r.height() - 10, lines);
}

// copies the rectangle (x, y, w, h; origin bottom-left) between an image and a patch of it
void copyRect(const render::Image& from, const std::array<int, 4>& rect, render::Image& patch) {
  const auto [x, y, w, h] = rect;
  patch.width = w;
  patch.height = h;
  patch.rgb.resize(static_cast<size_t>(w) * h * 3);
  for (int row = 0; row < h; ++row)
    std::copy_n(
        from.rgb.data() + (static_cast<size_t>(from.height - y - h + row) * from.width + x) * 3,
        static_cast<size_t>(w) * 3, patch.rgb.data() + static_cast<size_t>(row) * w * 3);
}
void pasteRect(const render::Image& patch, const std::array<int, 4>& rect, render::Image& to) {
  const auto [x, y, w, h] = rect;
  for (int row = 0; row < h; ++row)
    std::copy_n(patch.rgb.data() + static_cast<size_t>(row) * w * 3, static_cast<size_t>(w) * 3,
                to.rgb.data() + (static_cast<size_t>(to.height - y - h + row) * to.width + x) * 3);
}

// a bar of a round length in metres, at most max_px long, its lower-left corner at (x, y)
void drawScaleBar(render::SceneRenderer& r, int x, int y, double metres_per_pixel, int max_px) {
  if (metres_per_pixel <= 0) return;
  double metres = 1;
  for (double m : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0})
    if (m / metres_per_pixel <= max_px) metres = m;
  const int px = static_cast<int>(std::lround(metres / metres_per_pixel));
  const std::string label = fixed(metres, 0) + " m";
  const int pad = r.textHeight() / 2, bar = std::max(4, r.textHeight() / 3);
  r.rectangle(x, y, std::max(px, r.textWidth(label)) + 2 * pad, bar + r.textHeight() + 3 * pad,
              kPanelRgba);
  r.rectangle(x + pad, y + pad, px, bar, {1, 1, 1, 1});
  r.text(x + pad, y + 2 * pad + bar, label, kTextRgb);
}

// what each colour of the top view is, top left
void drawLegend(render::SceneRenderer& r, bool autonomous, bool map) {
  struct Row {
    Rgba rgba;
    const char* what;
    bool mark;
  };
  std::vector<Row> rows{{kReferenceRgba, "global trajectory", false}};
  if (autonomous) {
    rows.push_back({kLocalRgba, "local replacements", false});
    rows.push_back({kGuideRgba, "guide paths (front end)", false});
  }
  rows.push_back({kFlownRgba, "flown path", false});
  if (map) rows.push_back({render::kBoxRgba, "mapped obstacles (voxels)", true});
  rows.push_back({kBoundsRgba, "world bounds", false});
  rows.push_back({kStartRgba, "start", true});
  rows.push_back({kGoalRgba, "goal", true});
  const int line_h = r.textHeight() + 6, pad = r.textHeight() / 2, swatch = 2 * r.textHeight();
  int w = 0;
  for (const Row& row : rows) w = std::max(w, r.textWidth(row.what));
  const int h = static_cast<int>(rows.size()) * line_h + 2 * pad, top = r.height() - 10;
  r.rectangle(10, top - h, w + swatch + 4 * pad, h, kPanelRgba);
  for (size_t i = 0; i < rows.size(); ++i) {
    const int y = top - pad - static_cast<int>(i + 1) * line_h + 4;
    const int sh = rows[i].mark ? r.textHeight() - 2 : std::max(3, r.textHeight() / 4);
    const Rgba opaque{rows[i].rgba[0], rows[i].rgba[1], rows[i].rgba[2], 1.0f};
    r.rectangle(10 + pad, y + (r.textHeight() - sh) / 2, rows[i].mark ? r.textHeight() - 2 : swatch,
                sh, opaque);
    r.text(10 + 2 * pad + swatch, y, rows[i].what, kTextRgb);
  }
}

}  // namespace

FlightVideo::FlightVideo(const std::string& path, const VideoConfig& config,
                         const worlds::World& world)
    : config_(config), world_(world) {
  gl_ = std::make_unique<render::GlContext>(config.width, config.height);
  encoder_ = std::make_unique<render::VideoEncoder>(path, config.width, config.height, config.fps,
                                                    config.crf);
  encoding_ = std::thread([this] { encodeLoop(); });
}

FlightVideo::~FlightVideo() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  if (encoding_.joinable()) encoding_.join();
}

void FlightVideo::encodeLoop() {
  for (;;) {
    render::Image image;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [this] { return closing_ || !queue_.empty(); });
      if (queue_.empty()) return;  // closing, nothing left
      image = std::move(queue_.front());
    }
    try {
      if (!error_) encoder_->addFrame(image);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.pop_front();
    }
    changed_.notify_all();
  }
}

void FlightVideo::rethrowEncodingError() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
}

void FlightVideo::bind(mjModel* model) {
  if (model == model_) return;
  gl_->makeCurrent();
  renderer_ = std::make_unique<render::SceneRenderer>(model, config_.width, config_.height);
  model_ = model;
  chase_camera_ = mj_name2id(model, mjOBJ_CAMERA, "chase");
  if (chase_camera_ < 0) throw std::runtime_error("video: the model has no camera named 'chase'");
}

void FlightVideo::submit(render::Image image) {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return queue_.size() < 2 || error_; });
    if (error_) std::rethrow_exception(error_);
    queue_.push_back(std::move(image));
    ++submitted_;
  }
  changed_.notify_all();
}

void FlightVideo::onFrame(const FrameContext& frame) {
  const auto start = std::chrono::steady_clock::now();
  // the renderer is bound to the model of the flight, made on its first frame
  bind(frame.world->model());
  const Eigen::Vector3d here = frame.world->state().position;
  // the map's occupied voxels, collected again only when the map changed
  std::vector<render::Box> boxes;
  if (frame.map && config_.draw_map) {
    if (frame.map != voxels_map_ || frame.map->version() != voxels_version_) {
      voxels_ = occupiedCells(*frame.map, config_.draw_map_min_z_m);
      voxels_map_ = frame.map;
      voxels_version_ = frame.map->version();
    }
    boxes = mapBoxes(voxels_, *frame.map, here, config_.draw_map_radius_m, 1u << 20);
  }
  const auto collected = std::chrono::steady_clock::now();

  // chase view over the whole frame, top view as an inset in the top-right corner
  const int w = config_.width, h = config_.height;
  gl_->makeCurrent();
  render::View chase;
  chase.camera_id = chase_camera_;
  if (config_.see_through) chase.see_through_to = here;
  if (!config_.ground_texture) {
    chase.plain_planes = kPlainGroundRgba;
    if (config_.ground_grid_m > 0) chase.ground_grid = groundGrid(world_, config_.ground_grid_m);
  }
  renderer_->render(frame.world->data(), chase, pathOverlays(frame, 1.0, config_.guide_fade_s), 0,
                    0, w, h, boxes, startGoalMarks(world_, 0.12));
  // the top view is redrawn at video.top_view_hz and its pixels pasted in between
  const int iw = w * 2 / 5, ih = h * 2 / 5;
  const std::array<int, 4> top_rect{w - iw - 8, h - ih - 8, iw, ih};
  const bool refresh_top = config_.top_view && (top_.rgb.empty() || frame.time >= next_top_);
  if (refresh_top) {
    ++top_view_draws_;
    render::View top;
    top.kind = render::View::Kind::kTop;
    top.region_min = world_.bounds_min;
    top.region_max = world_.bounds_max;
    if (!config_.ground_texture) top.plain_planes = kPlainGroundRgba;
    renderer_->render(frame.world->data(), top, pathOverlays(frame, 3.5, config_.guide_fade_s),
                      top_rect[0], top_rect[1], iw, ih, boxes, startGoalMarks(world_, 0.3));
  }
  // the display is drawn at 10 Hz (its text is costly for llvmpipe) and pasted in between
  const bool refresh_hud = config_.hud && (hud_.rgb.empty() || frame.time >= next_hud_);
  if (refresh_hud) hud_rect_ = drawHud(*renderer_, frame);
  const auto drawn = std::chrono::steady_clock::now();
  render::Image image = renderer_->read();
  if (refresh_top) {
    copyRect(image, top_rect, top_);
    // a quarter frame early: frame times are multiples of 1/fps, rounded
    next_top_ = config_.top_view_hz > 0 ? frame.time + 1 / config_.top_view_hz - 0.25 / config_.fps
                                        : frame.time;
  } else if (config_.top_view) {
    pasteRect(top_, top_rect, image);
  }
  if (refresh_hud) {
    copyRect(image, hud_rect_, hud_);
    next_hud_ = frame.time + 0.1;
  } else if (config_.hud) {
    pasteRect(hud_, hud_rect_, image);
  }
  const auto read = std::chrono::steady_clock::now();
  submit(std::move(image));  // to the encoder thread
  const auto end = std::chrono::steady_clock::now();
  using Seconds = std::chrono::duration<double>;
  split_.voxels_s += Seconds(collected - start).count();
  split_.draw_s += Seconds(drawn - collected).count();
  split_.read_s += Seconds(read - drawn).count();
  split_.encode_s += Seconds(end - read).count();
  render_seconds_ += Seconds(end - start).count();
}

void FlightVideo::finish() {
  const auto start = std::chrono::steady_clock::now();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return queue_.empty(); });
  }
  rethrowEncodingError();
  encoder_->finish();
  // the frames still being encoded at the end are video work too
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  split_.encode_s += s;
  render_seconds_ += s;
}

long FlightVideo::frames() const { return submitted_; }

render::Image renderTopView(const worlds::World& world, const FrameContext& frame, int width,
                            int height) {
  render::GlContext gl(width, height);
  gl.makeCurrent();
  mjModel* model = frame.world->model();
  const std::vector<render::Box> boxes =
      frame.map
          ? mapBoxes(occupiedCells(*frame.map, 0.2), *frame.map, Eigen::Vector3d::Zero(), 0, 40000)
          : std::vector<render::Box>{};
  // every guide path at the end of the flight, and the bounds: the region to keep within
  std::vector<render::Polyline> overlays = pathOverlays(frame, 3.0, 0);
  overlays.push_back(boundsOutline(world, 0.04));
  size_t geoms = boxes.size() + 1000;
  for (const auto& p : overlays) geoms += p.points.size();
  render::SceneRenderer renderer(model, width, height, static_cast<int>(geoms));
  render::View top;
  top.kind = render::View::Kind::kTop;
  // the bounds and a margin of 3 % around them, so that their outline shows
  const double pad_m = 0.03 * (world.bounds_max - world.bounds_min).head<2>().maxCoeff();
  top.region_min = world.bounds_min - Eigen::Vector3d(pad_m, pad_m, 0);
  top.region_max = world.bounds_max + Eigen::Vector3d(pad_m, pad_m, 0);
  renderer.render(frame.world->data(), top, overlays, 0, 0, width, height, boxes,
                  startGoalMarks(world, 0.3));
  drawLegend(renderer, frame.local_paths != nullptr, frame.map != nullptr);
  drawScaleBar(renderer, 10, 10, renderer.topViewMetresPerPixel(), width / 5);
  return renderer.read();
}

}  // namespace quadsim::sim
