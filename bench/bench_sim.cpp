// quadsim bench sim: speed of the physics + control loop and of video rendering + encoding.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "bench/bench.hpp"
#include "sim/flight.hpp"
#include "sim/flight_video.hpp"
#include "sim/outputs.hpp"
#include "worlds/loader.hpp"

#ifndef QUADSIM_SOURCE_DIR
#define QUADSIM_SOURCE_DIR "."
#endif

namespace quadsim::bench {
namespace {}  // namespace

int runSimBenchmark(const std::string& json_path) {
  const std::string world_file = std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml";
  sim::FlightSetup setup;
  setup.world = worlds::loadWorld(world_file);
  setup.reference = sim::ReferenceKind::kFigure8;

  // warm-up, then repeated figure-8 flights: physics + control only, and with clearance sampling
  auto rtf = [&](bool clearance, int runs, double* sim_time) {
    std::vector<double> factors;
    for (int i = 0; i < runs; ++i) {
      setup.measure_clearance = clearance;
      const sim::FlightResult r = sim::fly(setup);
      factors.push_back(r.sim_time_s / r.wall_time_s);
      *sim_time = r.sim_time_s;
    }
    return sim::median(factors);
  };
  double sim_time = 0;
  std::fprintf(stderr, "[bench sim] warm-up\n");
  rtf(false, 1, &sim_time);
  std::fprintf(
      stderr,
      "[bench sim] flight loop as flown (FCL clearance, gated obstacle contacts), 5 flights\n");
  const double rtf_default = rtf(true, 5, &sim_time);
  std::fprintf(stderr, "[bench sim] without clearance (obstacle contacts always on), 3 flights\n");
  const double rtf_no_clearance = rtf(false, 3, &sim_time);

  // video: the demo's autonomous flight (camera, map, replans round the pillars it discovers)
  // rendered and encoded at the configured size, as `scripts/demo.sh` films it
  std::fprintf(stderr, "[bench sim] video of the demo flight (worlds/demo.yaml, mjps)\n");
  const std::string demo_file = std::string(QUADSIM_SOURCE_DIR) + "/worlds/demo.yaml";
  const std::string video_path =
      (std::filesystem::temp_directory_path() / "quadsim_bench_video.mp4").string();
  sim::FlightSetup video_setup;
  video_setup.world = worlds::loadWorld(demo_file);
  video_setup.reference = sim::ReferenceKind::kPlanner;
  video_setup.config.perception.enabled = true;
  video_setup.measure_clearance = false;
  sim::FlightVideo video(video_path, video_setup.config.video, video_setup.world);
  video_setup.frame_rate_hz = video_setup.config.video.fps;
  video_setup.on_frame = [&](const sim::FrameContext& f) { video.onFrame(f); };
  const auto demo_start = std::chrono::steady_clock::now();
  const sim::FlightResult demo = sim::fly(video_setup);
  video.finish();
  const double demo_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - demo_start).count();
  // the same flight without video
  sim::FlightSetup plain = video_setup;
  plain.frame_rate_hz = 0;
  plain.on_frame = nullptr;
  const sim::FlightResult no_video = sim::fly(plain);
  const double fps = video.frames() / video.renderSeconds();
  std::filesystem::remove(video_path);

  nlohmann::json j = preamble("sim");
  j["world"] = world_file;
  j["flight"] = "figure8 (take-off, 2 loops at up to 2 m/s, landing)";
  j["sim_time_s_per_flight"] = sim_time;
  j["physics_rate_hz"] = setup.config.loop.physics_rate_hz;
  j["control_rate_hz"] = setup.config.loop.control_rate_hz;
  j["real_time_factor"] = rtf_default;
  j["real_time_factor_without_clearance"] = rtf_no_clearance;
  j["notes"] =
      "real_time_factor: simulated / wall seconds of the whole flight loop (physics 1 kHz, cascade "
      "500 Hz, state machine, metrics, FCL clearance, contacts switched on near obstacles), median "
      "of 5 flights on one core; without_clearance: no FCL, every obstacle geom tested each step";
  j["video_width"] = setup.config.video.width;
  j["video_height"] = setup.config.video.height;
  j["video_frames"] = video.frames();
  j["video_flight"] = demo_file + " (autonomous, mjps, camera and map on)";
  j["video_flight_success"] = demo.success;
  j["video_flight_replans"] = demo.replans;
  j["video_frames_per_wall_second"] = fps;
  j["video_flight_sim_s"] = demo.sim_time_s;
  j["video_flight_wall_s"] = demo_wall_s;
  j["video_flight_wall_s_without_video"] = no_video.wall_time_s;
  j["video_voxels_ms_per_frame"] = 1e3 * video.split().voxels_s / video.frames();
  j["video_draw_ms_per_frame"] = 1e3 * video.split().draw_s / video.frames();
  j["video_finish_read_ms_per_frame"] = 1e3 * video.split().read_s / video.frames();
  j["video_encode_ms_per_frame"] = 1e3 * video.split().encode_s / video.frames();
  j["video_notes"] =
      "frames / wall seconds spent rendering and encoding them (chase view with the top-view "
      "inset, map voxels, paths and the display); voxels: the map's occupied voxels collected "
      "into boxes; draw: the scene built and drawn (MuJoCo and "
      "Mesa's vertex work, main thread), finish_read: llvmpipe finishing the frame and the pixels "
      "read back, encode: colour conversion and H.264";
  return writeReport(json_path, j);
}

}  // namespace quadsim::bench
