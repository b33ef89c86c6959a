#include "planner/map/raycast.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace quadsim::planner::map {
namespace {

// brute force: every voxel of the bounding box whose cube the segment passes through with a
// positive length (slab test)
std::set<std::tuple<int, int, int>> bruteForce(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                               double res) {
  std::set<std::tuple<int, int, int>> out;
  const Eigen::Vector3d lo = a.cwiseMin(b) / res, hi = a.cwiseMax(b) / res;
  for (int x = int(std::floor(lo.x())); x <= int(std::floor(hi.x())); ++x)
    for (int y = int(std::floor(lo.y())); y <= int(std::floor(hi.y())); ++y)
      for (int z = int(std::floor(lo.z())); z <= int(std::floor(hi.z())); ++z) {
        double t0 = 0, t1 = 1;
        const Eigen::Vector3d bmin = Eigen::Vector3d(x, y, z) * res,
                              bmax = bmin + Eigen::Vector3d::Constant(res);
        for (int i = 0; i < 3; ++i) {
          const double d = b[i] - a[i];
          if (std::abs(d) < 1e-15) {
            if (a[i] < bmin[i] || a[i] >= bmax[i]) t1 = -1;
            continue;
          }
          double ta = (bmin[i] - a[i]) / d, tb = (bmax[i] - a[i]) / d;
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        if (t1 - t0 > 1e-12) out.insert({x, y, z});
      }
  return out;
}

TEST(VoxelRay, VisitsExactlyTheVoxelsASegmentCrosses) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b = trial % 10 == 0
                                  ? Eigen::Vector3d(a.x() + u(rng), a.y(), a.z())  // axis-aligned
                                  : Eigen::Vector3d(u(rng), u(rng), u(rng));
    const double res = trial % 2 ? 0.1 : 0.25;
    std::set<std::tuple<int, int, int>> visited;
    std::vector<Index> order;
    VoxelRay ray(a, b, res);
    while (true) {
      order.push_back(ray.voxel());
      visited.insert({ray.voxel().x(), ray.voxel().y(), ray.voxel().z()});
      if (ray.atEnd()) break;
      ray.next();
    }
    ASSERT_EQ(visited, bruteForce(a, b, res)) << "trial " << trial;
    ASSERT_EQ(visited.size(), order.size()) << "a voxel was visited twice, trial " << trial;
    // consecutive voxels share a face
    for (size_t i = 1; i < order.size(); ++i)
      ASSERT_EQ((order[i] - order[i - 1]).cwiseAbs().sum(), 1);
  }
}

TEST(VoxelRay, ZeroLengthSegment) {
  VoxelRay ray(Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector3d(0.05, 0.05, 0.05), 0.1);
  EXPECT_TRUE(ray.atEnd());
  EXPECT_EQ(ray.voxel(), Index(0, 0, 0));
}

}  // namespace
}  // namespace quadsim::planner::map
