// The simulated depth camera against MuJoCo's own ray casting.

#include "sim/depth_camera.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <random>

#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

void place(MujocoWorld& w, const Eigen::Vector3d& p, double yaw) {
  w.setPose(p, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
}

TEST(DepthCamera, RenderedDepthAgreesWithMjRay) {
  const worlds::World world =
      worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  MujocoWorld mw(world, defaultModelPath(), 1000);
  DepthCameraConfig config;
  config.max_range_m = 8.0;
  DepthCamera camera(mw, config, 1);
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> pu(0, config.width - 1), pv(0, config.height - 1);
  int compared = 0, returns = 0;
  for (const auto& [p, yaw] :
       std::vector<std::pair<Eigen::Vector3d, double>>{{{4.0, 0.0, 1.2}, 0.0},
                                                       {{12.0, 0.5, 1.0}, 0.3},
                                                       {{15.0, -3.2, 1.5}, -0.5},
                                                       {{8.0, 3.0, 0.8}, 2.0}}) {
    place(mw, p, yaw);
    const DepthFrame frame = camera.capture();
    const auto& k = frame.intrinsics;
    for (int s = 0; s < 300; ++s) {
      const int u = pu(rng), v = pv(rng);
      // the pixel's ray in the world, scaled so that its optical-axis component is 1: mj_ray's
      // distance along it is then the planar depth
      const Eigen::Vector3d dir = frame.world_from_optical.linear() *
                                  Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1);
      const Eigen::Vector3d origin = frame.world_from_optical.translation();
      int geom = -1;
      const mjtNum t = mj_ray(mw.model(), mw.data(), origin.data(), dir.data(), nullptr, 1,
                              mw.vehicleBody(), &geom);
      const float z = frame.image.at(u, v);
      const bool ray_hit = t >= 0 && t <= config.max_range_m;
      if (!ray_hit) {
        // no return, or a return within a few centimetres of the range limit
        EXPECT_TRUE(z == 0 || z > config.max_range_m - 0.1)
            << "u " << u << " v " << v << " z " << z;
        continue;
      }
      ++returns;
      if (z == 0 && t > config.max_range_m - 0.1) continue;
      // round shapes are drawn as 16-sided prisms: up to 2 % of the radius inside the true surface,
      // and pixels at silhouette edges may see the object behind
      if (std::abs(z - t) < 0.03 + 0.01 * t) ++compared;
    }
  }
  EXPECT_GT(returns, 600);
  EXPECT_GE(compared, returns * 97 / 100) << compared << " of " << returns;
}

// a wall across x = 4 m (face at 3.9 m), 5 m high
worlds::World wallAhead() {
  worlds::World world;
  world.bounds_min = Eigen::Vector3d(-5, -5, 0);
  world.bounds_max = Eigen::Vector3d(10, 5, 5);
  world.walls.push_back(
      worlds::Wall{Eigen::Vector2d(4.0, -5), Eigen::Vector2d(4.0, 5), 5.0, 0.2, 0.0});
  return world;
}

TEST(DepthCamera, NoiseGrowsWithTheSquareOfDepthAndIsSeeded) {
  MujocoWorld mw(wallAhead(), defaultModelPath(), 1000);
  DepthCameraConfig config;
  config.noise = true;
  config.max_range_m = 10.0;
  place(mw, Eigen::Vector3d(0, 0, 2.0), 0.0);
  auto stddev = [&](std::uint64_t seed, std::vector<float>* out) {
    DepthCamera camera(mw, config, seed);
    const DepthFrame f = camera.capture();
    if (out) *out = f.image.depth;
    // the wall's face is at x = 3.9, the camera at 0.09 in front of the body origin
    double sum = 0, sq = 0;
    int n = 0;
    for (int v = 200; v < 280; ++v)
      for (int u = 280; u < 360; ++u) {
        const double e = f.image.at(u, v) - 3.81;
        sum += e;
        sq += e * e;
        ++n;
      }
    return std::sqrt(sq / n - (sum / n) * (sum / n));
  };
  std::vector<float> a, b, c;
  const double sigma = stddev(1, &a);
  stddev(1, &b);
  stddev(2, &c);
  const double expected = 3.81 * 3.81 * config.noise_subpixel / (433.0 * config.noise_baseline_m);
  EXPECT_NEAR(sigma, expected, 0.15 * expected);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// dropout works without the noise model: about that share of the wall's pixels become NaN (no
// measurement, which the map skips), and the others keep their depth
TEST(DepthCamera, DropoutMarksPixelsUnmeasuredWithoutNoise) {
  MujocoWorld mw(wallAhead(), defaultModelPath(), 1000);
  DepthCameraConfig config;
  config.dropout = 0.2;
  config.max_range_m = 10.0;
  place(mw, Eigen::Vector3d(0, 0, 2.0), 0.0);
  DepthCamera camera(mw, config, 1);
  const DepthFrame f = camera.capture();
  int nan = 0, kept = 0, n = 0;
  for (int v = 200; v < 280; ++v)
    for (int u = 280; u < 360; ++u, ++n) {
      const float z = f.image.at(u, v);
      if (std::isnan(z))
        ++nan;
      else if (std::abs(z - 3.81f) < 0.02f)
        ++kept;
    }
  EXPECT_NEAR(double(nan) / n, 0.2, 0.03);
  EXPECT_EQ(nan + kept, n);
}

TEST(DepthCamera, CaptureIntoAReusedFrameEqualsAFreshCapture) {
  // the flight loop renders every frame into the one before's storage: nothing of the earlier
  // frame may survive (pose, image), and the result is the fresh capture's
  const worlds::World world =
      worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  MujocoWorld mw(world, defaultModelPath(), 1000);
  DepthCamera camera(mw, DepthCameraConfig{}, 1);
  DepthFrame reused;
  place(mw, Eigen::Vector3d(4.0, 0.0, 1.2), 0.0);
  camera.capture(reused);
  const std::vector<float> first = reused.image.depth;
  place(mw, Eigen::Vector3d(12.0, 0.5, 1.0), 0.3);
  camera.capture(reused);
  const DepthFrame fresh = camera.capture();
  EXPECT_EQ(reused.image.width, fresh.image.width);
  EXPECT_EQ(reused.image.height, fresh.image.height);
  EXPECT_EQ(reused.image.depth, fresh.image.depth);
  EXPECT_TRUE(reused.world_from_optical.isApprox(fresh.world_from_optical));
  EXPECT_NE(reused.image.depth, first);  // the second pose sees another scene
}

}  // namespace
}  // namespace quadsim::sim
