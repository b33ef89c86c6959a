#pragma once
// Renders a flight to MP4: the chase view with a top-view inset, the reference (global) path in
// blue, the flown path in orange and, for autonomous missions, the replaced local parts in red
// and their guide paths in green (the paper's Fig. 16, each guide fading out after its replan),
// with the occupied voxels, start and goal marks, and a display of time, speed, flight state and
// the planner's last outcome. Obstacles between the chase camera and the vehicle are drawn
// translucent.

#include <memory>
#include <string>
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

  long frames() const;
  double renderSeconds() const { return render_seconds_; }  ///< wall time spent in onFrame
  /// where onFrame's wall time went, s: drawing the views, reading the pixels back, encoding
  struct Split {
    double draw_s = 0, read_s = 0, encode_s = 0;
  };
  const Split& split() const { return split_; }

 private:
  VideoConfig config_;
  worlds::World world_;
  std::unique_ptr<render::GlContext> gl_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  std::unique_ptr<render::VideoEncoder> encoder_;
  const mjModel* model_ = nullptr;
  int chase_camera_ = -1;
  double render_seconds_ = 0;
  Split split_;
};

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
