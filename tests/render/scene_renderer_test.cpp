#include "render/scene_renderer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace quadsim::render {
namespace {

// distance of p from the segment a-b
double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0;
  return (p - a - t * d).norm();
}

TEST(SimplifyPolyline, KeepsTheEndsAndTheCornersOfAStraightTrack) {
  // 50 Hz samples along an L: 1 m along x, then 1 m along y
  std::vector<Eigen::Vector3d> track;
  for (int i = 0; i <= 50; ++i) track.emplace_back(i / 50.0, 0, 1);
  for (int i = 1; i <= 50; ++i) track.emplace_back(1, i / 50.0, 1);
  const std::vector<Eigen::Vector3d> s = simplifyPolyline(track, 0.001);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[0].isApprox(track.front()));
  EXPECT_TRUE(s[1].isApprox(Eigen::Vector3d(1, 0, 1)));
  EXPECT_TRUE(s[2].isApprox(track.back()));
}

TEST(SimplifyPolyline, EveryDroppedPointLiesWithinTheToleranceOfTheLineKept) {
  std::mt19937 rng(7);
  std::normal_distribution<double> step(0, 0.05);
  for (double tolerance : {0.002, 0.01, 0.05}) {
    std::vector<Eigen::Vector3d> walk{Eigen::Vector3d::Zero()};
    for (int i = 0; i < 400; ++i)
      walk.push_back(walk.back() + Eigen::Vector3d(0.02, step(rng), step(rng) / 4));
    const std::vector<Eigen::Vector3d> s = simplifyPolyline(walk, tolerance);
    EXPECT_LT(s.size(), walk.size());
    // the kept points are a subsequence; each point between two kept ones is near their segment
    size_t k = 0;
    for (const Eigen::Vector3d& p : walk) {
      if (k + 1 < s.size() && p.isApprox(s[k + 1])) ++k;
      if (k + 1 < s.size()) {
        EXPECT_LE(segmentDistance(p, s[k], s[k + 1]), tolerance + 1e-12);
      }
    }
    EXPECT_EQ(k + 1, s.size());
  }
}

TEST(SimplifyPolyline, ShortLinesAreLeftAsTheyAre) {
  const std::vector<Eigen::Vector3d> two{{0, 0, 0}, {1, 0, 0}};
  EXPECT_EQ(simplifyPolyline(two, 0.1).size(), 2u);
  EXPECT_TRUE(simplifyPolyline({}, 0.1).empty());
}

}  // namespace
}  // namespace quadsim::render
