#include "render/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace quadsim::render {
namespace {
// the top view looks down from far away through a narrow field of view: a 3 m pillar's top
// stands within 0.03 m (about 1 px at 1600 px over 30 m) of its foot 15 m off the centre
constexpr double kTopViewFovyDeg = 1.0;

// the segment a-b meets the axis-aligned box of half sizes `half` round the origin
bool segmentHitsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const Eigen::Vector3d& half) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector3d d = b - a;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(a[k]) > half[k]) return false;
      continue;
    }
    double lo = (-half[k] - a[k]) / d[k], hi = (half[k] - a[k]) / d[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

// the half sizes of a scene geom's box in its own frame (none for planes and meshes)
std::optional<Eigen::Vector3d> geomHalfBox(const mjvGeom& g) {
  switch (g.type) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID:
      return Eigen::Vector3d(g.size[0], g.size[1], g.size[2]);
    case mjGEOM_SPHERE:
      return Eigen::Vector3d::Constant(g.size[0]);
    case mjGEOM_CYLINDER:
      return Eigen::Vector3d(g.size[0], g.size[0], g.size[2]);
    case mjGEOM_CAPSULE:
      return Eigen::Vector3d(g.size[0], g.size[0], g.size[2] + g.size[0]);
    default:
      return std::nullopt;
  }
}
}  // namespace

std::vector<Eigen::Vector3d> simplifyPolyline(const std::vector<Eigen::Vector3d>& points,
                                              double tolerance) {
  if (points.size() < 3) return points;
  std::vector<char> keep(points.size(), 0);
  keep.front() = keep.back() = 1;
  std::vector<std::pair<size_t, size_t>> stack{{0, points.size() - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    if (b <= a + 1) continue;
    const Eigen::Vector3d& p = points[a];
    const Eigen::Vector3d d = points[b] - p;
    const double len2 = d.squaredNorm();
    double worst = -1;
    size_t at = a;
    for (size_t i = a + 1; i < b; ++i) {
      const Eigen::Vector3d v = points[i] - p;
      const double t = len2 > 0 ? std::clamp(v.dot(d) / len2, 0.0, 1.0) : 0.0;
      const double dist = (v - t * d).squaredNorm();
      if (dist > worst) {
        worst = dist;
        at = i;
      }
    }
    if (worst > tolerance * tolerance) {
      keep[at] = 1;
      stack.push_back({a, at});
      stack.push_back({at, b});
    }
  }
  std::vector<Eigen::Vector3d> out;
  for (size_t i = 0; i < points.size(); ++i)
    if (keep[i]) out.push_back(points[i]);
  return out;
}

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
  // text scaled to the image: 150 % from 720 rows, 200 % from 1000
  mjr_makeContext(
      model_, &context_,
      height >= 1000 ? mjFONTSCALE_200 : (height >= 700 ? mjFONTSCALE_150 : mjFONTSCALE_100));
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

void SceneRenderer::addGroundGrid(const View::Grid& grid) {
  const mjvGeom* plane = nullptr;
  for (int i = 0; i < scene_.ngeom && !plane; ++i)
    if (scene_.geoms[i].type == mjGEOM_PLANE) plane = scene_.geoms + i;
  if (!plane || !(grid.spacing > 0)) return;
  const double z = plane->pos[2] + 0.003;  // just above the plane: no depth fight with it
  auto line = [&](double x0, double y0, double x1, double y1) {
    if (scene_.ngeom >= scene_.maxgeom) return;
    mjvGeom* g = scene_.geoms + scene_.ngeom;
    mjv_initGeom(g, mjGEOM_LINE, nullptr, nullptr, nullptr, grid.rgba.data());
    mjv_makeConnector(g, mjGEOM_LINE, grid.width_px, x0, y0, z, x1, y1, z);
    g->category = mjCAT_DECOR;
    ++scene_.ngeom;
  };
  // at most 1000 lines a direction: a coarser spacing than asked for over a huge region
  const Eigen::Vector2d extent = grid.max - grid.min;
  const double spacing = std::max(grid.spacing, std::max(extent.x(), extent.y()) / 1000);
  for (double x = std::ceil(grid.min.x() / spacing) * spacing; x <= grid.max.x(); x += spacing)
    line(x, grid.min.y(), x, grid.max.y());
  for (double y = std::ceil(grid.min.y() / spacing) * spacing; y <= grid.max.y(); y += spacing)
    line(grid.min.x(), y, grid.max.x(), y);
}

void SceneRenderer::render(mjData* data, const View& view, const std::vector<Polyline>& overlays,
                           int x, int y, int w, int h, const std::vector<Box>& boxes,
                           const std::vector<Marker>& markers) {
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
    top_metres_per_pixel_ = 2 * camera_.distance * std::tan(fovy / 2) / h;
  }
  mjv_updateScene(model_, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  if (view.plain_planes)
    for (int i = 0; i < scene_.ngeom; ++i)
      if (scene_.geoms[i].type == mjGEOM_PLANE) {
        scene_.geoms[i].texid = -1;
        std::copy(view.plain_planes->begin(), view.plain_planes->end(), scene_.geoms[i].rgba);
      }
  if (view.see_through_to) {
    // the world's geoms between the camera's eye and the point: drawn translucent
    const Eigen::Vector3d eye((scene_.camera[0].pos[0] + scene_.camera[1].pos[0]) / 2,
                              (scene_.camera[0].pos[1] + scene_.camera[1].pos[1]) / 2,
                              (scene_.camera[0].pos[2] + scene_.camera[1].pos[2]) / 2);
    const Eigen::Vector3d& target = *view.see_through_to;
    for (int i = 0; i < scene_.ngeom; ++i) {
      mjvGeom& g = scene_.geoms[i];
      if (g.category != mjCAT_STATIC) continue;
      const std::optional<Eigen::Vector3d> half = geomHalfBox(g);
      if (!half) continue;
      // into the geom's frame: mat is row-major with the geom's axes as columns
      Eigen::Matrix3d r;
      for (int k = 0; k < 9; ++k) r(k / 3, k % 3) = g.mat[k];
      const Eigen::Vector3d pos(g.pos[0], g.pos[1], g.pos[2]);
      if (segmentHitsBox(r.transpose() * (eye - pos), r.transpose() * (target - pos), *half))
        g.rgba[3] = std::min(g.rgba[3], 0.25f);
    }
  }

  if (view.ground_grid) addGroundGrid(*view.ground_grid);

  // start and goal marks
  for (const Marker& m : markers) {
    if (scene_.ngeom >= scene_.maxgeom) break;
    mjvGeom* g = scene_.geoms + scene_.ngeom;
    const mjtNum size[3] = {m.radius, m.radius, m.radius};
    const mjtNum pos[3] = {m.center.x(), m.center.y(), m.center.z()};
    mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, m.rgba.data());
    g->category = mjCAT_DECOR;
    g->emission = 0.5f;
    ++scene_.ngeom;
  }

  // voxel boxes first (half the overlay budget at most), then the polylines
  const int box_budget =
      std::min<int>(boxes.size(), std::min(max_overlay_geoms_ / 2, scene_.maxgeom - scene_.ngeom));
  for (int b = 0; b < box_budget; ++b) {
    mjvGeom* g = scene_.geoms + scene_.ngeom;
    const mjtNum size[3] = {boxes[b].half_size.x(), boxes[b].half_size.y(), boxes[b].half_size.z()};
    const mjtNum pos[3] = {boxes[b].center.x(), boxes[b].center.y(), boxes[b].center.z()};
    mjv_initGeom(g, mjGEOM_BOX, size, pos, nullptr, kBoxRgba.data());
    g->category = mjCAT_DECOR;
    ++scene_.ngeom;
  }

  // overlays as capsule connectors, simplified to within a fifth of their width (a 50 Hz
  // track has hundreds of nearly collinear points), then subsampled to fit the geom budget
  std::vector<std::vector<Eigen::Vector3d>> lines;
  lines.reserve(overlays.size());
  for (const Polyline& p : overlays) lines.push_back(simplifyPolyline(p.points, p.width / 5));
  int budget = std::min(max_overlay_geoms_, scene_.maxgeom - scene_.ngeom);
  size_t total_segments = 0;
  for (const auto& l : lines) total_segments += l.size() > 1 ? l.size() - 1 : 0;
  const size_t stride = std::max<size_t>(1, (total_segments + budget - 1) / std::max(budget, 1));
  for (size_t k = 0; k < overlays.size(); ++k) {
    const std::vector<Eigen::Vector3d>& points = lines[k];
    for (size_t i = 0; i + 1 < points.size() && budget > 0; i += stride) {
      const Eigen::Vector3d& a = points[i];
      const Eigen::Vector3d& b = points[std::min(i + stride, points.size() - 1)];
      if ((b - a).norm() < 1e-6) continue;
      mjvGeom* g = scene_.geoms + scene_.ngeom;
      mjv_initGeom(g, mjGEOM_CAPSULE, nullptr, nullptr, nullptr, overlays[k].rgba.data());
      mjv_makeConnector(g, mjGEOM_CAPSULE, overlays[k].width, a.x(), a.y(), a.z(), b.x(), b.y(),
                        b.z());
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
  const float saved_znear = model_->vis.map.znear;
  if (view.kind == View::Kind::kTop) {
    model_->vis.global.fovy = static_cast<float>(kTopViewFovyDeg);
    // the clip planes round the region, for the depth buffer's precision at this distance
    const double depth = view.region_max.z() - view.region_min.z();
    model_->vis.map.zfar = static_cast<float>((camera_.distance + 10.0) / model_->stat.extent);
    model_->vis.map.znear = static_cast<float>(
        std::max<double>(saved_znear, (camera_.distance - depth - 10.0) / model_->stat.extent));
    mjv_updateCamera(model_, data, &camera_, &scene_);
    scene_.flags[mjRND_SKYBOX] = 0;  // the sky box would sit between the far camera and the world
  }
  mjr_render(mjrRect{x, y, w, h}, &scene_, &context_);
  scene_.flags[mjRND_SKYBOX] = 1;
  model_->vis.global.fovy = saved_fovy;
  model_->vis.map.zfar = saved_zfar;
  model_->vis.map.znear = saved_znear;
}

void SceneRenderer::rectangle(int x, int y, int w, int h, const std::array<float, 4>& rgba) {
  mjr_rectangle(mjrRect{x, y, w, h}, rgba[0], rgba[1], rgba[2], rgba[3]);
}

int SceneRenderer::textWidth(const std::string& line, bool big) const {
  int w = 0;
  for (unsigned char c : line)
    if (c < 127) w += big ? context_.charWidthBig[c] : context_.charWidth[c];
  return w;
}

int SceneRenderer::textHeight(bool big) const {
  return big ? context_.charHeightBig : context_.charHeight;
}

void SceneRenderer::text(int x, int y, const std::string& line, const std::array<float, 3>& rgb,
                         bool big) {
  // a label exactly the text's size centres the text on its own box: the box is transparent
  mjr_label(mjrRect{x, y, textWidth(line, big), textHeight(big)}, big ? mjFONT_BIG : mjFONT_NORMAL,
            line.c_str(), 0, 0, 0, 0, rgb[0], rgb[1], rgb[2], &context_);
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
