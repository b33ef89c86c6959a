#pragma once
// Renders a flight to MP4: the chase view with a top-view inset, the reference (global) path in
// blue, the flown path in orange and, for autonomous missions, the replaced local parts in red
// and their guide paths in green (the paper's Fig. 16, each guide fading out after its replan),
// with the occupied voxels, start and goal marks, and a display of time, speed, flight state and
// the planner's last outcome. Obstacles between the chase camera and the vehicle are drawn
// translucent.

#include <array>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/scene_renderer.hpp"
#include "sim/config.hpp"
#include "sim/flight.hpp"

namespace quadsim::render {
class GlContext;
class VideoEncoder;
}  // namespace quadsim::render

namespace quadsim::sim {

class FlightVideo {
 public:
  /// Opens `path` for writing. Throws std::runtime_error when rendering or encoding can't start.
  FlightVideo(const std::string& path, const VideoConfig& config, const worlds::World& world);
  ~FlightVideo();

  /// Renders and encodes one frame; use as FlightSetup::on_frame.
  void onFrame(const FrameContext& frame);

  /// Flushes the file; throws std::runtime_error on encoding failure.
  void finish();
  FlightVideo(const FlightVideo&) = delete;
  FlightVideo& operator=(const FlightVideo&) = delete;

  long frames() const;
  /// wall time the flight spent on video: in onFrame, and in finish() for the last frames
  double renderSeconds() const { return render_seconds_; }
  /// where onFrame's wall time went, s: collecting the map's voxels to draw, drawing the views,
  /// finishing them and reading the pixels back, handing the frame to the encoding thread
  /// (waiting while it is still busy with the frame before last) and, in finish(), waiting for
  /// it to end
  struct Split {
    double voxels_s = 0, draw_s = 0, read_s = 0, encode_s = 0;
  };
  const Split& split() const { return split_; }
  /// frames whose top-view inset was drawn (the others repeat the last one drawn)
  long topViewDraws() const { return top_view_draws_; }

 private:
  // makes the renderer for `model` (the flight's, on its first frame)
  void bind(mjModel* model);
  // hands a frame to the encoder thread (waiting while two are queued)
  void submit(render::Image image);

  VideoConfig config_;
  worlds::World world_;
  std::unique_ptr<render::GlContext> gl_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  std::unique_ptr<render::VideoEncoder> encoder_;
  const mjModel* model_ = nullptr;
  int chase_camera_ = -1;
  double render_seconds_ = 0;
  Split split_;
  // the display's pixels as last drawn, where, and when it is drawn again
  render::Image hud_;
  std::array<int, 4> hud_rect_{0, 0, 0, 0};
  double next_hud_ = 0;
  render::Image top_;  // the top-view inset as last drawn
  double next_top_ = 0;
  long top_view_draws_ = 0;
  // the map's occupied voxels above draw_map_min_z_m, sorted, as of the map's version
  const planner::map::VoxelMap* voxels_map_ = nullptr;
  std::uint64_t voxels_version_ = 0;
  std::vector<planner::map::Index> voxels_;
  // frames are encoded on a thread of their own while the next one is drawn (at most two
  // waiting); its first error is thrown by the next onFrame or finish
  void encodeLoop();
  void rethrowEncodingError();
  std::thread encoding_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<render::Image> queue_;
  bool closing_ = false;
  std::exception_ptr error_;
  long submitted_ = 0;
};

/// The occupied cells `sorted` (by x, then y, then z) within `radius` (m) of `here` (any
/// distance when radius <= 0) as few boxes, at most `limit`: vertical runs, merged side by side
/// along y and then along x where their extents match. Their union is exactly those cells; a
/// pillar's side is a few boxes instead of hundreds of voxels (fewer geoms and faces to draw).
std::vector<render::Box> mapBoxes(const std::vector<planner::map::Index>& sorted,
                                  const planner::map::VoxelMap& map, const Eigen::Vector3d& here,
                                  double radius, size_t limit);

/// The paths of a frame as overlays, `scale` times thicker than in the chase view (a top view is
/// zoomed out): the reference path, the local parts, the guide paths and the flown path. With
/// guide_fade_s > 0 a guide path fades out over that long after its local part was spliced in
/// (FrameContext::local_path_times) and is then left out; with 0 every guide is drawn.
std::vector<render::Polyline> pathOverlays(const FrameContext& frame, double scale,
                                           double guide_fade_s);

/// A top view of the whole world at the frame's moment, looking straight down from far away
/// (near-orthographic: MuJoCo 2.2.2 has no orthographic camera): world, occupied voxels of the
/// map, paths as in the video (every guide path), the bounds, start and goal marks, a legend
/// and a metre scale bar. Makes its own GL context; throws std::runtime_error on failure.
render::Image renderTopView(const worlds::World& world, const FrameContext& frame, int width,
                            int height);

}  // namespace quadsim::sim
