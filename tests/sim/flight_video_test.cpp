#include "sim/flight_video.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <tuple>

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

// the mean absolute difference of two frames' pixels in the rectangle [x0, x1) x [y0, y1)
double meanDifference(const render::testing::DecodedFrame& a,
                      const render::testing::DecodedFrame& b, int x0, int y0, int x1, int y1) {
  double sum = 0;
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c, ++n) {
        const size_t i = (static_cast<size_t>(y) * a.width + x) * 3 + c;
        sum += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
      }
  return n ? sum / n : 0;
}

// a hover of 0.5 s in `world` filmed at 320x180 without the top view, `set` applied to the
// config; `inspect` sees the video and its file before the file is removed
void filmHover(const worlds::World& world, const std::string& name,
               const std::function<void(VideoConfig&)>& set,
               const std::function<void(const FlightVideo&, const std::string&)>& inspect) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  FlightSetup s;
  s.world = world;
  s.reference = ReferenceKind::kHover;
  s.duration_s = 0.5;
  s.config.video.width = 320;
  s.config.video.height = 180;
  s.config.video.top_view = false;
  set(s.config.video);
  FlightVideo video(path, s.config.video, s.world);
  s.frame_rate_hz = s.config.video.fps;
  s.on_frame = [&](const FrameContext& f) { video.onFrame(f); };
  fly(s);
  video.finish();
  inspect(video, path);
  std::filesystem::remove(path);
}

// frame `index` of that hover
render::testing::DecodedFrame hoverFrame(const worlds::World& world, const std::string& name,
                                         const std::function<void(VideoConfig&)>& set, long index) {
  render::testing::DecodedFrame frame;
  filmHover(world, name, set, [&](const FlightVideo&, const std::string& path) {
    frame = render::testing::decodeFrame(path, index);
  });
  return frame;
}

TEST(FlightVideo, TheDisplayOfTimeSpeedAndStateSitsTopLeftOnly) {
  const worlds::World world =
      worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  const auto with = hoverFrame(
      world, "quadsim_hud_on.mp4", [](VideoConfig&) {}, 10);
  const auto without = hoverFrame(
      world, "quadsim_hud_off.mp4", [](VideoConfig& v) { v.hud = false; }, 10);
  // the panel's corner is darkened and written on; the rest of the frame is the same picture
  EXPECT_GT(meanDifference(with, without, 12, 12, 80, 40), 10.0);
  EXPECT_LT(meanDifference(with, without, 0, 100, 320, 180), 1.0);
}

TEST(FlightVideo, AnObstacleBetweenTheChaseCameraAndTheVehicleIsSeenThrough) {
  // a pillar 1 m behind the vehicle, between it and the chase camera (1.8 m behind)
  const worlds::World world = worlds::parseWorld(R"(
name: pillar_behind
ground: true
bounds: {min: [-5, -5, 0], max: [5, 5, 3]}
start: {position: [0, 0, 0], yaw_deg: 0}
cylinders:
  - {center: [-1.0, 0], radius: 0.25, z_max: 3}
)",
                                                 "pillar_behind.yaml");
  const auto through = hoverFrame(
      world, "quadsim_see_through.mp4", [](VideoConfig&) {}, 10);
  const auto solid = hoverFrame(
      world, "quadsim_solid.mp4", [](VideoConfig& v) { v.see_through = false; }, 10);
  // the middle of the image, where the pillar hides the vehicle unless it is translucent
  EXPECT_GT(meanDifference(through, solid, 130, 60, 190, 120), 10.0);
}

TEST(FlightVideo, TheGroundIsPlainWithGridLinesOrTheCheckerTexture) {
  const worlds::World world =
      worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  const auto grid = hoverFrame(
      world, "quadsim_grid.mp4", [](VideoConfig&) {}, 10);
  const auto plain = hoverFrame(
      world, "quadsim_plain.mp4", [](VideoConfig& v) { v.ground_grid_m = 0; }, 10);
  const auto checker = hoverFrame(
      world, "quadsim_checker.mp4", [](VideoConfig& v) { v.ground_texture = true; }, 10);
  // the lower third of the image is ground: the grid lines and the checker each change it
  EXPECT_GT(meanDifference(grid, plain, 0, 120, 320, 180), 1.0);
  EXPECT_GT(meanDifference(checker, plain, 0, 120, 320, 180), 2.0);
  // a plain ground without lines is nearly uniform along a row near the bottom
  double lo = 255, hi = 0;
  for (int x = 0; x < 320; ++x) {
    const double v = plain.rgb[(static_cast<size_t>(170) * plain.width + x) * 3 + 1];
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_LT(hi - lo, 12.0);
}

TEST(FlightVideo, TheTopViewIsRedrawnAtItsOwnRate) {
  const worlds::World world =
      worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  auto draws = [&](double hz) {
    std::pair<long, long> counts;
    filmHover(
        world, "quadsim_top.mp4",
        [hz](VideoConfig& v) {
          v.top_view = true;
          v.top_view_hz = hz;
        },
        [&](const FlightVideo& video, const std::string&) {
          counts = {video.frames(), video.topViewDraws()};
        });
    return counts;
  };
  const auto [frames, every] = draws(0);
  EXPECT_EQ(every, frames);
  const auto [frames15, half] = draws(15);  // every other frame of 30 per second
  EXPECT_EQ(frames15, frames);
  EXPECT_EQ(half, (frames + 1) / 2);
}

TEST(FlightVideo, MapBoxesCoverExactlyTheCellsWithFewBoxes) {
  planner::map::VoxelMapParams params;
  const planner::map::VoxelMap map(params);
  // a wall 10 x 1 x 8 cells, a 3 x 3 x 5 block beside it, and scattered single cells
  std::vector<planner::map::Index> cells;
  for (int x = 0; x < 10; ++x)
    for (int z = 0; z < 8; ++z) cells.emplace_back(x, 0, z);
  for (int x = 12; x < 15; ++x)
    for (int y = 3; y < 6; ++y)
      for (int z = 2; z < 7; ++z) cells.emplace_back(x, y, z);
  cells.emplace_back(-4, 7, 1);
  cells.emplace_back(-4, 7, 3);
  cells.emplace_back(20, -3, 0);
  std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) {
    return std::tie(a.x(), a.y(), a.z()) < std::tie(b.x(), b.y(), b.z());
  });
  const std::vector<render::Box> boxes = mapBoxes(cells, map, Eigen::Vector3d::Zero(), 0, 1000);
  EXPECT_EQ(boxes.size(), 5u);  // the wall, the block, three single cells
  const double cell = std::pow(map.resolution(), 3);
  double volume = 0;
  for (const render::Box& b : boxes) volume += 8 * b.half_size.prod();
  EXPECT_NEAR(volume, cells.size() * cell, 1e-9);
  // every cell's centre lies in exactly one box
  for (const planner::map::Index& i : cells) {
    int inside = 0;
    for (const render::Box& b : boxes)
      inside += ((map.centerOf(i) - b.center).cwiseAbs().array() < b.half_size.array()).all();
    EXPECT_EQ(inside, 1) << i.transpose();
  }
  // the radius keeps the cells near `here` only, the limit caps the count
  const auto near = mapBoxes(cells, map, map.centerOf(planner::map::Index(20, -3, 0)), 0.01, 1000);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_EQ(mapBoxes(cells, map, Eigen::Vector3d::Zero(), 0, 2).size(), 2u);
}

TEST(FlightVideo, GuidePathsFadeOutAfterTheirReplan) {
  const std::vector<Eigen::Vector3d> reference{{0, 0, 1}, {1, 0, 1}}, flown{{0, 0, 1}};
  const std::vector<std::vector<Eigen::Vector3d>> local{{{0, 0, 1}, {1, 1, 1}},
                                                        {{1, 1, 1}, {2, 0, 1}}};
  const std::vector<std::vector<Eigen::Vector3d>> guides = local;
  const std::vector<double> times{1.0, 3.5};
  FrameContext f;
  f.time = 4.0;
  f.reference_path = &reference;
  f.flown_path = &flown;
  f.local_paths = &local;
  f.guide_paths = &guides;
  f.local_path_times = &times;
  // fading over 3 s: the guide of 1.0 s is gone at 4.0 s, the one of 3.5 s at 5/6 of its alpha
  const std::vector<render::Polyline> faded = pathOverlays(f, 1.0, 3.0);
  ASSERT_EQ(faded.size(), 5u);  // reference, two local parts, one guide, flown
  EXPECT_TRUE(faded[3].points == guides[1]);
  const std::vector<render::Polyline> all = pathOverlays(f, 1.0, 0.0);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_NEAR(faded[3].rgba[3], all[4].rgba[3] * (1 - 0.5 / 3.0), 1e-6);
  // the local parts themselves stay
  EXPECT_EQ(faded[1].rgba, all[1].rgba);
}

}  // namespace
}  // namespace quadsim::sim
