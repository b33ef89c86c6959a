#include "planner/optimize/safety_zero_points.hpp"

#include <gtest/gtest.h>

#include <random>

namespace quadsim::planner::optimize {
namespace {

// a vertical cylinder of radius 0.5 at the origin; a straight initial trajectory through it and
// a front-end path around it
const double kRadius = 0.5;
bool inCylinder(const Eigen::Vector3d& p) { return p.head<2>().norm() < kRadius; }

ControlPoints straightThrough() {
  ControlPoints q;
  for (int i = 0; i <= 20; ++i) q.emplace_back(-2.0 + 0.2 * i, 0.05, 1.0);
  return q;
}
const std::vector<Eigen::Vector3d> kGuide{{-2, 0, 1}, {-0.6, 0.9, 1}, {0.6, 0.9, 1}, {2, 0, 1}};

// dJc/dQ equals central finite differences (relative error <= 1e-5) at every coordinate
void expectGradientMatchesFiniteDifferences(const ControlPoints& q,
                                            const std::vector<std::vector<GuidePair>>& pairs,
                                            double d_safe) {
  ControlPoints g(q.size(), Eigen::Vector3d::Zero());
  collisionCost(q, pairs, d_safe, &g);
  for (size_t i = 0; i < q.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      ControlPoints a = q, b = q;
      a[i][k] += 1e-6;
      b[i][k] -= 1e-6;
      const double fd =
          (collisionCost(a, pairs, d_safe, nullptr) - collisionCost(b, pairs, d_safe, nullptr)) /
          2e-6;
      ASSERT_NEAR(g[i][k], fd, 1e-5 * std::max(1.0, std::abs(fd))) << i << " " << k;
    }
}

TEST(SafetyZeroPoints, PairsForControlPointsInsideWithNegativeDistance) {
  const ControlPoints q = straightThrough();
  std::vector<std::vector<GuidePair>> pairs;
  updateGuidePairs(q, kGuide, inCylinder, 0.01, pairs);
  ASSERT_EQ(pairs.size(), q.size());
  int inside = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    if (!inCylinder(q[i])) {
      EXPECT_TRUE(pairs[i].empty()) << i;
      continue;
    }
    ++inside;
    ASSERT_EQ(pairs[i].size(), 1u) << i;
    const GuidePair& p = pairs[i][0];
    EXPECT_NEAR(p.direction.norm(), 1.0, 1e-12);
    EXPECT_NEAR(p.point.head<2>().norm(), kRadius, 0.011) << i;  // on the surface, to the step
    EXPECT_LT((q[i] - p.point).dot(p.direction), 0.0) << i;      // negative inside (eq. 12)
    EXPECT_GT(p.direction.y(), 0.0);                             // towards the guide path
  }
  EXPECT_GE(inside, 4);
  // updating again adds nothing while the pairs still see their points inside
  updateGuidePairs(q, kGuide, inCylinder, 0.01, pairs);
  for (size_t i = 0; i < q.size(); ++i) EXPECT_LE(pairs[i].size(), 1u);
}

TEST(SafetyZeroPoints, CollisionGradientEqualsFiniteDifferences) {
  const ControlPoints q0 = straightThrough();
  std::vector<std::vector<GuidePair>> pairs;
  updateGuidePairs(q0, kGuide, inCylinder, 0.01, pairs);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.2);
  for (int t = 0; t < 20; ++t) {
    ControlPoints q = q0;
    for (auto& p : q) p += Eigen::Vector3d(n(rng), n(rng), n(rng));  // inside, near and far
    expectGradientMatchesFiniteDifferences(q, pairs, 0.3);
  }
}

// the curve between two free control points crosses a thin wall: no control point is inside,
// the witness is a curve point, and its pair guides that curve point
TEST(SafetyZeroPoints, CurveCollisionBetweenFreeControlPointsGetsACurvePair) {
  const auto wall = [](const Eigen::Vector3d& p) { return std::abs(p.x()) < 0.05 && p.y() < 0.5; };
  ControlPoints q;
  for (int i = 0; i <= 8; ++i) q.emplace_back(-0.9 + 0.2 * i, 0.0, 1.0);  // -0.1 and 0.1 miss
  for (const auto& p : q) ASSERT_FALSE(wall(p));
  const std::vector<Eigen::Vector3d> guide{{-1, 0, 1}, {0, 0.8, 1}, {1, 0, 1}};
  const auto witnesses = collisionWitnesses(q, wall, 0.01);
  int curve_witnesses = 0;
  for (const auto& w : witnesses)
    if (w) {
      EXPECT_GE(w->segment, 0);
      EXPECT_TRUE(wall(w->point));
      ++curve_witnesses;
    }
  EXPECT_GE(curve_witnesses, 1);
  std::vector<std::vector<GuidePair>> pairs;
  EXPECT_EQ(updateGuidePairs(q, guide, wall, 0.01, pairs), curve_witnesses);
  // the pairs' cost is positive and its gradient equals finite differences, over all four
  // control points of each guided curve point
  EXPECT_GT(collisionCost(q, pairs, 0.2, nullptr), 0.0);
  expectGradientMatchesFiniteDifferences(q, pairs, 0.2);
}

TEST(SafetyZeroPoints, DescentOnTheCollisionCostLeavesTheObstacle) {
  ControlPoints q = straightThrough();
  std::vector<std::vector<GuidePair>> pairs;
  updateGuidePairs(q, kGuide, inCylinder, 0.01, pairs);
  for (int it = 0; it < 500; ++it) {
    ControlPoints g(q.size(), Eigen::Vector3d::Zero());
    if (collisionCost(q, pairs, 0.2, &g) < 1e-12) break;
    for (size_t i = 0; i < q.size(); ++i) q[i] -= 0.5 * g[i];
  }
  for (size_t i = 0; i < q.size(); ++i) {
    EXPECT_FALSE(inCylinder(q[i])) << i;
    for (const GuidePair& p : pairs[i])
      EXPECT_GE((q[i] - p.point).dot(p.direction), 0.19) << i;  // d reaches d_safe
  }
}

}  // namespace
}  // namespace quadsim::planner::optimize
