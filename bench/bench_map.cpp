// quadsim bench map: depth rendering and voxel-map integration on 640x480 frames in a
// 200-pillar forest, and on the frames of an autonomous flight through a forest of the sweeps'
// density.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <vector>

#include "bench/bench.hpp"
#include "planner/map/voxel_map.hpp"
#include "sim/config.hpp"
#include "sim/depth_camera.hpp"
#include "sim/flight.hpp"
#include "sim/mujoco_world.hpp"
#include "sim/outputs.hpp"
#include "worlds/forest.hpp"

namespace quadsim::bench {
namespace {

double ms(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
}

// Frames as a flight delivers them: forest seed 1 at the sweeps' density (0.28 pillars/m²)
// flown by the autonomous mission; its own integration times per frame (in flight: rendering
// and physics between frames), then depth frames rendered again at its poses at the camera's
// rate and integrated back to back into one map that follows the vehicle.
void flightFrames(nlohmann::json& j) {
  worlds::ForestParams forest;
  forest.seed = 1;
  sim::FlightSetup s;
  s.world = worlds::randomForest(forest);
  s.reference = sim::ReferenceKind::kPlanner;
  s.measure_clearance = false;
  std::fprintf(stderr, "[bench map] an autonomous flight through forest seed 1 (0.28 pillars/m2)\n");
  const sim::FlightResult flight = sim::fly(s);
  // the poses of the Mission phase at the camera's rate (nearest timeline rows)
  const double rate = s.config.perception.camera.rate_hz;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Quaterniond>> poses;
  long last_frame = -1;
  for (const sim::TimelineRow& row : flight.timeline) {
    if (row.state != controllers::FlightState::kMission) continue;
    const long frame = static_cast<long>(std::floor(row.time * rate));
    if (frame == last_frame) continue;
    last_frame = frame;
    const Eigen::Vector3d rpy = row.rpy_deg * (std::numbers::pi / 180.0);
    poses.push_back({row.position, Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX())});
  }
  sim::MujocoWorld mw(s.world, sim::defaultModelPath(), 1000);
  sim::DepthCamera camera(mw, s.config.perception.camera, 1);
  std::vector<sim::DepthFrame> frames;
  for (const auto& [p, q] : poses) {
    mw.setPose(p, q);
    frames.push_back(camera.capture());
  }
  const planner::map::VoxelMapParams params = sim::mapParams(s.config.perception);
  std::vector<double> back_to_back_ms;
  long frees = 0;
  for (int pass = 0; pass < 3; ++pass) {
    planner::map::VoxelMap map(params, poses.front().first);
    for (const sim::DepthFrame& f : frames) {
      map.recenter(f.world_from_optical.translation());
      const auto t = std::chrono::steady_clock::now();
      const auto& u = map.integrate(f.image, f.intrinsics, f.world_from_optical);
      if (pass > 0) {
        back_to_back_ms.push_back(ms(t));
        frees += u.free_voxels;
      }
    }
  }
  j["flight_world"] = "random forest, seed 1, 0.28 pillars/m² (quadsim world random --seed 1)";
  j["flight_frames"] = flight.map_integrate_ms.size();
  j["flight_integrate_ms_median"] = sim::median(flight.map_integrate_ms);
  j["flight_frames_back_to_back_ms_median"] = sim::median(back_to_back_ms);
  j["flight_free_voxels_per_frame"] =
      frames.empty() ? 0.0 : double(frees) / (2.0 * static_cast<double>(frames.size()));
}

}  // namespace

int runMapBenchmark(const std::string& json_path) {
  nlohmann::json flight_figures;
  flightFrames(flight_figures);
  // the forest: 200 pillars on 30 m x 16 m
  worlds::ForestParams forest;
  forest.seed = 1;
  forest.density = 200.0 / (forest.length * forest.width);
  const worlds::World world = worlds::randomForest(forest);
  sim::MujocoWorld mw(world, sim::defaultModelPath(), 1000);
  const sim::Config config;  // defaults: 640x480, 58 deg, 5 m range, 0.1 m voxels

  // poses along the forest, looking ahead
  std::vector<std::pair<Eigen::Vector3d, double>> poses;
  for (int i = 0; i < 40; ++i)
    poses.push_back(
        {Eigen::Vector3d(1.0 + 0.6 * i, 0.3 * std::sin(i), 1.2), 0.2 * std::sin(0.7 * i)});

  // depth rendering: the project's settings, then MuJoCo's defaults (no culling, 4x multisampling
  // in the model's context is not used for depth; 'default' here: the whole scene drawn with the
  // model's tessellation and shadows, reflections and sky box on)
  std::fprintf(stderr, "[bench map] depth rendering, %zu poses\n", poses.size());
  sim::DepthCamera camera(mw, config.perception.camera, 1);
  std::vector<sim::DepthFrame> frames;
  std::vector<double> render_ms;
  sim::DepthFrame latest;  // passes 1 and 2 render into one frame, as a flight does
  for (int pass = 0; pass < 3; ++pass)
    for (const auto& [p, yaw] : poses) {
      mw.setPose(p, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
      if (pass == 0) {  // warms up, and keeps the frames for the map
        frames.push_back(camera.capture());
      } else {
        camera.capture(latest);
        render_ms.push_back(latest.render_ms);
      }
    }

  // map integration of the same frames: into a fresh map (first frame of a region) and into a
  // map that has seen the previous frames (steady flight), the latter also on two threads
  std::fprintf(stderr, "[bench map] map integration\n");
  const planner::map::VoxelMapParams params = sim::mapParams(config.perception);
  planner::map::VoxelMapParams two_threads = params;
  two_threads.threads = 2;
  std::vector<double> cold_ms, warm_ms, recenter_ms, two_threads_ms;
  long hits = 0, frees = 0, hits_2 = 0, frees_2 = 0;
  for (int pass = 0; pass < 4; ++pass) {
    planner::map::VoxelMap warm(params, poses.front().first);
    planner::map::VoxelMap warm_2(two_threads, poses.front().first);
    for (const sim::DepthFrame& f : frames) {
      planner::map::VoxelMap cold(params, f.world_from_optical.translation());
      auto t = std::chrono::steady_clock::now();
      const auto& u = cold.integrate(f.image, f.intrinsics, f.world_from_optical);
      if (pass > 0) cold_ms.push_back(ms(t));
      hits += u.hit_voxels;
      frees += u.free_voxels;
      t = std::chrono::steady_clock::now();
      if (warm.recenter(f.world_from_optical.translation()) && pass > 0)
        recenter_ms.push_back(ms(t));
      t = std::chrono::steady_clock::now();
      warm.integrate(f.image, f.intrinsics, f.world_from_optical);
      if (pass > 0) warm_ms.push_back(ms(t));
      warm_2.recenter(f.world_from_optical.translation());
      t = std::chrono::steady_clock::now();
      const auto& u2 = warm_2.integrate(f.image, f.intrinsics, f.world_from_optical);
      if (pass > 0) two_threads_ms.push_back(ms(t));
      hits_2 += u2.hit_voxels;
      frees_2 += u2.free_voxels;
    }
  }

  nlohmann::json j = preamble("map");
  j["world"] = "random forest, seed 1, 200 pillars on 30 m x 16 m";
  j.update(flight_figures);
  j["frames"] = frames.size();
  j["image"] = {config.perception.camera.width, config.perception.camera.height};
  j["pixel_stride"] = params.pixel_stride;
  j["resolution_m"] = params.resolution;
  j["depth_render_ms_median"] = sim::median(render_ms);
  j["integrate_ms_median"] = sim::median(warm_ms);
  j["integrate_cold_ms_median"] = sim::median(cold_ms);
  j["threads"] = params.threads;
  j["integrate_2threads_ms_median"] = sim::median(two_threads_ms);
  j["recenter_ms_median"] = sim::median(recenter_ms);
  j["recenters"] = recenter_ms.size();
  j["hit_voxels_per_frame"] = double(hits) / (4.0 * frames.size());
  j["free_voxels_per_frame"] = double(frees) / (4.0 * frames.size());
  j["hit_voxels_per_frame_2threads"] = double(hits_2) / (4.0 * frames.size());
  j["free_voxels_per_frame_2threads"] = double(frees_2) / (4.0 * frames.size());
  j["notes"] =
      "integrate: ray casting + log-odds + inflation of one frame into a map that saw the "
      "previous frames (steady flight), on `threads` threads (2threads: the same on two); cold: "
      "into an empty map. recenter: a move of the window "
      "that follows the vehicle (0.6 m between frames, recentring beyond 1 m). depth render: "
      "culling, offscreen render and readback, conversion to metres. flight_*: an autonomous "
      "flight through flight_world; flight_integrate_ms_median its own integration time per "
      "frame in flight, flight_frames_back_to_back_ms_median the frames rendered again at its "
      "poses at the camera's rate and integrated one after another";
  return writeReport(json_path, j);
}

}  // namespace quadsim::bench
