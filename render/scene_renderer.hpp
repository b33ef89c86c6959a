#pragma once
// MuJoCo scene rendering offscreen: chase and top views, overlays (polylines, boxes), and
// pixel readback. Needs a current GL context (render/gl_context.hpp).

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace quadsim::render {

/// A polyline drawn into the scene as thin capsules (simplified to within a fifth of its width).
struct Polyline {
  std::vector<Eigen::Vector3d> points;  ///< m, world frame
  std::array<float, 4> rgba{1, 1, 1, 1};
  double width = 0.02;  ///< m, capsule radius
};

/// The colour of Box overlays (mapped voxels).
inline constexpr std::array<float, 4> kBoxRgba{0.85f, 0.2f, 0.2f, 0.55f};

/// An axis-aligned box drawn into the scene (voxels, or a column of them).
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();             ///< m, world frame
  Eigen::Vector3d half_size = Eigen::Vector3d::Constant(0.05);  ///< m, per axis
};

/// The polyline with the points dropped that lie within `tolerance` (m) of the line through
/// the points kept round them (Douglas-Peucker); the ends are always kept.
std::vector<Eigen::Vector3d> simplifyPolyline(const std::vector<Eigen::Vector3d>& points,
                                              double tolerance);

/// A sphere drawn into the scene (start and goal marks).
struct Marker {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m, world frame
  double radius = 0.2;                               ///< m
  std::array<float, 4> rgba{1, 1, 1, 1};
};

/// A camera.
struct View {
  enum class Kind { kModelCamera, kTop };
  Kind kind = Kind::kModelCamera;
  int camera_id = 0;  ///< for kModelCamera: index of a camera in the model
  /// for kTop: the region to frame, m
  Eigen::Vector3d region_min = Eigen::Vector3d(-5, -5, 0);
  Eigen::Vector3d region_max = Eigen::Vector3d(5, 5, 3);
  /// when set: the world's static geoms between the camera and this point (m, world frame) are
  /// drawn translucent, so that the point (the vehicle) stays in sight
  std::optional<Eigen::Vector3d> see_through_to;
  /// when set: planes drawn in this colour without their texture (a plain ground: llvmpipe's
  /// texturing is much of a frame's cost)
  std::optional<std::array<float, 4>> plain_planes;
  /// when set (and the scene has a plane): lines on the plane every `spacing` metres over this
  /// region, a motion cue that costs llvmpipe far less than a texture
  struct Grid {
    Eigen::Vector2d min = Eigen::Vector2d(-5, -5);  ///< m, world x-y
    Eigen::Vector2d max = Eigen::Vector2d(5, 5);    ///< m
    double spacing = 1.0;                           ///< m
    std::array<float, 4> rgba{1, 1, 1, 0.25f};
    double width_px = 1.0;  ///< line width, pixels
  };
  std::optional<Grid> ground_grid;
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
              int w, int h, const std::vector<Box>& boxes = {},
              const std::vector<Marker>& markers = {});

  /// m per pixel on the ground of the last kTop view rendered (0 before any)
  double topViewMetresPerPixel() const { return top_metres_per_pixel_; }

  // 2D drawing over what was rendered, in pixels of the buffer (origin bottom-left)
  /// a filled rectangle, blended by its alpha
  void rectangle(int x, int y, int w, int h, const std::array<float, 4>& rgba);
  /// one line of text with its lower-left corner at (x, y); `big`: the large font
  void text(int x, int y, const std::string& line, const std::array<float, 3>& rgb,
            bool big = false);
  /// px: the width and height of a line of text in the font
  int textWidth(const std::string& line, bool big = false) const;
  int textHeight(bool big = false) const;

  /// Reads the whole buffer as an image (flipped to top-to-bottom rows).
  Image read();

  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void addGroundGrid(const View::Grid& grid);

  mjModel* model_;
  int width_, height_, max_overlay_geoms_;
  double top_metres_per_pixel_ = 0;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<std::uint8_t> buffer_;
};

}  // namespace quadsim::render
