#include "sim/flight_video.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tests/render/decode.hpp"
#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

TEST(FlightVideo, DecodesToTheExpectedNumberOfFrames) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "quadsim_flight_video_test.mp4").string();
  FlightSetup s;
  s.world = worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  s.reference = ReferenceKind::kHover;
  s.duration_s = 0.5;
  s.config.video.width = 320;
  s.config.video.height = 180;
  FlightVideo video(path, s.config.video, s.world);
  s.frame_rate_hz = s.config.video.fps;
  s.on_frame = [&](const FrameContext& f) { video.onFrame(f); };
  const FlightResult r = fly(s);
  video.finish();
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  // one frame at t = 0 and every 1/30 s of simulated time after it
  const long expected = static_cast<long>(std::floor(r.sim_time_s * 30.0 + 1e-6)) + 1;
  EXPECT_NEAR(video.frames(), expected, 1);
  const render::testing::DecodedVideo v = render::testing::decodeVideo(path);
  EXPECT_EQ(v.frames, video.frames());
  EXPECT_EQ(v.width, 320);
  EXPECT_EQ(v.height, 180);
  EXPECT_EQ(v.codec, "h264");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace quadsim::sim
