#pragma once
// Renders a flight to MP4: the chase view with a top-view inset, the reference (global) path in
// blue, the flown path in orange and, for autonomous missions, the replaced local parts in red
// and their guide paths in green (the paper's Fig. 16), with the occupied voxels.

#include <memory>
#include <string>

#include "sim/config.hpp"
#include "sim/flight.hpp"

namespace quadsim::render {
struct Image;
class GlContext;
class SceneRenderer;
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

 private:
  VideoConfig config_;
  worlds::World world_;
  std::unique_ptr<render::GlContext> gl_;
  std::unique_ptr<render::SceneRenderer> renderer_;
  std::unique_ptr<render::VideoEncoder> encoder_;
  const mjModel* model_ = nullptr;
  int chase_camera_ = -1;
  double render_seconds_ = 0;
};

/// A top view of the whole world at the frame's moment: world, occupied voxels of the map,
/// paths as in the video. Makes its own GL context; throws std::runtime_error on failure.
render::Image renderTopView(const worlds::World& world, const FrameContext& frame, int width,
                            int height);

}  // namespace quadsim::sim
