#include "planner/map/esdf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace quadsim::planner::map {
namespace {

// the class comment's definition, by brute force over all voxel pairs
double bruteForce(const std::vector<std::uint8_t>& occ, const Eigen::Vector3i& size, double res,
                  const Eigen::Vector3i& i) {
  const auto at = [&](int x, int y, int z) { return occ[x + size.x() * (y + size.y() * z)]; };
  const bool inside = at(i.x(), i.y(), i.z()) != 0;
  double best = std::numeric_limits<double>::infinity();
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x)
        if ((at(x, y, z) != 0) != inside)
          best = std::min(best, (Eigen::Vector3i(x, y, z) - i).cast<double>().norm() * res);
  if (!std::isfinite(best)) return inside ? -Esdf::kFar : Esdf::kFar;
  return inside ? -(best - 0.5 * res) : best - 0.5 * res;
}

class EsdfRandomGrid : public ::testing::TestWithParam<int> {};

// on random grids of several sizes and densities the field equals brute force at every voxel
TEST_P(EsdfRandomGrid, EqualsBruteForce) {
  std::mt19937_64 rng(GetParam());
  std::uniform_int_distribution<int> side(1, 14);
  std::uniform_real_distribution<double> u(0, 1);
  const Eigen::Vector3i size(side(rng), side(rng), side(rng));
  const double density = u(rng) * 0.4;
  std::vector<std::uint8_t> occ(static_cast<size_t>(size.prod()));
  for (auto& c : occ) c = u(rng) < density ? 1 : 0;
  Esdf esdf;
  esdf.build(occ.data(), size, Eigen::Vector3d(-1, 2, 0.5), 0.2);
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const Eigen::Vector3i i(x, y, z);
        ASSERT_NEAR(esdf.voxelDistance(i), bruteForce(occ, size, 0.2, i), 1e-9)
            << "seed " << GetParam() << " size " << size.transpose() << " at " << i.transpose();
      }
}

INSTANTIATE_TEST_SUITE_P(Seeds, EsdfRandomGrid, ::testing::Range(1, 31));

// the interpolant: equal to the voxel values at the centres, its gradient equal to finite
// differences between them, and the gradient of a single obstacle voxel points away from it
TEST(Esdf, TrilinearDistanceAndGradient) {
  const Eigen::Vector3i size(21, 21, 21);
  std::vector<std::uint8_t> occ(static_cast<size_t>(size.prod()), 0);
  occ[10 + 21 * (10 + 21 * 10)] = 1;
  Esdf esdf;
  const Eigen::Vector3d origin(0, 0, 0);
  esdf.build(occ.data(), size, origin, 0.1);
  const auto centre = [&](const Eigen::Vector3i& i) {
    return origin + (i.cast<double>() + Eigen::Vector3d::Constant(0.5)) * 0.1;
  };
  EXPECT_NEAR(esdf.distance(centre({13, 10, 10})), 0.25, 1e-12);
  EXPECT_NEAR(esdf.distance(centre({10, 10, 10})), -0.05, 1e-12);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.3, 1.8);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    Eigen::Vector3d g;
    esdf.distance(p, &g);
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = 1e-6;
      const double fd = (esdf.distance(p + e) - esdf.distance(p - e)) / 2e-6;
      EXPECT_NEAR(g[a], fd, 1e-4) << p.transpose();
    }
    // away from the obstacle voxel's centre by at least two voxels: the field rises outward
    const Eigen::Vector3d out = p - centre({10, 10, 10});
    if (out.norm() > 0.25) {
      EXPECT_GT(g.dot(out), 0) << p.transpose();
    }
  }
}

TEST(Esdf, EmptyAndFullBoxesAndBadInput) {
  const Eigen::Vector3i size(4, 3, 2);
  std::vector<std::uint8_t> occ(24, 0);
  Esdf esdf;
  esdf.build(occ.data(), size, Eigen::Vector3d::Zero(), 0.1);
  EXPECT_EQ(esdf.voxelDistance({1, 1, 1}), Esdf::kFar);
  std::fill(occ.begin(), occ.end(), 1);
  esdf.build(occ.data(), size, Eigen::Vector3d::Zero(), 0.1);
  EXPECT_EQ(esdf.voxelDistance({1, 1, 1}), -Esdf::kFar);
  EXPECT_THROW(esdf.build(occ.data(), Eigen::Vector3i(0, 1, 1), Eigen::Vector3d::Zero(), 0.1),
               std::invalid_argument);
  EXPECT_THROW(esdf.build(occ.data(), size, Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::planner::map
