#include "planner/trajectory/uniform_bspline.hpp"

#include <gtest/gtest.h>

#include <random>

namespace quadsim::planner::trajectory {
namespace {

UniformBspline randomSpline(std::mt19937_64& rng, int n, double ts) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Eigen::Vector3d> q;
  for (int i = 0; i < n; ++i) q.emplace_back(g(rng), g(rng), g(rng));
  return UniformBspline(q, ts);
}

TEST(UniformBspline, DerivativesEqualFiniteDifferences) {
  std::mt19937_64 rng(1);
  const UniformBspline s = randomSpline(rng, 12, 0.3);
  const double h = 1e-6;
  for (double t = 0.01; t < s.duration() - 0.01; t += 0.037) {
    for (int order = 1; order <= 3; ++order) {
      const Eigen::Vector3d fd =
          (s.evaluate(t + h, order - 1) - s.evaluate(t - h, order - 1)) / (2 * h);
      EXPECT_NEAR((fd - s.evaluate(t, order)).norm(), 0.0, 1e-5 * (1 + fd.norm()))
          << "t " << t << " order " << order;
    }
  }
  EXPECT_NEAR(s.duration(), 9 * 0.3, 1e-12);
}

TEST(UniformBspline, ContinuousAcrossKnotsToSecondOrder) {
  std::mt19937_64 rng(2);
  const UniformBspline s = randomSpline(rng, 10, 0.5);
  for (int k = 1; k < 7; ++k) {
    const double t = k * 0.5;
    for (int order = 0; order <= 2; ++order)
      EXPECT_NEAR((s.evaluate(t - 1e-9, order) - s.evaluate(t + 1e-9, order)).norm(), 0.0, 1e-6)
          << k << " " << order;
  }
}

TEST(UniformBspline, BoundaryEquations6To8) {
  const BoundaryState b{Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0.5, -1, 0.2),
                        Eigen::Vector3d(-2, 0.3, 1)};
  const double ts = 0.25;
  const auto q = startControlPoints(b, ts);
  const UniformBspline s({q[0], q[1], q[2], Eigen::Vector3d(4, 4, 4), Eigen::Vector3d(5, 5, 5)},
                         ts);
  EXPECT_NEAR((s.position(0) - b.position).norm(), 0, 1e-12);
  EXPECT_NEAR((s.velocity(0) - b.velocity).norm(), 0, 1e-12);
  EXPECT_NEAR((s.acceleration(0) - b.acceleration).norm(), 0, 1e-12);
  // eq. (6)-(8) directly
  EXPECT_NEAR(((q[0] + 4 * q[1] + q[2]) / 6 - b.position).norm(), 0, 1e-12);
  EXPECT_NEAR(((q[2] - q[0]) / (2 * ts) - b.velocity).norm(), 0, 1e-12);
  EXPECT_NEAR(((q[0] - 2 * q[1] + q[2]) / (ts * ts) - b.acceleration).norm(), 0, 1e-12);
}

TEST(UniformBspline, FitKeepsBoundaryStatesAndFollowsThePath) {
  // points on a smooth curve, sampled at the knots
  const double ts = 0.2;
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 30; ++k) {
    const double t = k * ts;
    pts.emplace_back(t, std::sin(t), 0.2 * t * t);
  }
  const BoundaryState start{pts.front(), Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(0, 0, 0.4)};
  const BoundaryState end{pts.back(), Eigen::Vector3d(1, std::cos(6.0), 0.4 * 6.0),
                          Eigen::Vector3d(0, -std::sin(6.0), 0.4)};
  const UniformBspline s = fitBspline(pts, ts, start, end);
  EXPECT_NEAR(s.duration(), 30 * ts, 1e-12);
  EXPECT_NEAR((s.position(0) - start.position).norm(), 0, 1e-9);
  EXPECT_NEAR((s.velocity(0) - start.velocity).norm(), 0, 1e-9);
  EXPECT_NEAR((s.acceleration(0) - start.acceleration).norm(), 0, 1e-9);
  EXPECT_NEAR((s.position(s.duration()) - end.position).norm(), 0, 1e-9);
  EXPECT_NEAR((s.velocity(s.duration()) - end.velocity).norm(), 0, 1e-9);
  EXPECT_NEAR((s.acceleration(s.duration()) - end.acceleration).norm(), 0, 1e-9);
  for (int k = 1; k < 30; ++k) EXPECT_LT((s.position(k * ts) - pts[k]).norm(), 0.01) << k;
}

TEST(UniformBspline, ConvexHullOfDerivativeControlPointsAndTimeScaling) {
  std::mt19937_64 rng(3);
  const UniformBspline s = randomSpline(rng, 9, 0.4);
  // every velocity lies in the bounding box of the velocity control points (convex hull)
  const auto v = s.velocityControlPoints();
  Eigen::Vector3d lo = v[0], hi = v[0];
  for (const auto& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  for (double t = 0; t <= s.duration(); t += 0.01) {
    const Eigen::Vector3d x = s.velocity(t);
    EXPECT_TRUE((x.array() >= lo.array() - 1e-9).all() && (x.array() <= hi.array() + 1e-9).all());
  }
  EXPECT_EQ(s.accelerationControlPoints().size(), 7u);
  EXPECT_EQ(s.jerkControlPoints().size(), 6u);
  // twice the knot span: same path, half the velocity, a quarter of the acceleration
  const UniformBspline slow = s.withKnotSpan(0.8);
  EXPECT_NEAR((slow.position(2 * 1.3) - s.position(1.3)).norm(), 0, 1e-12);
  EXPECT_NEAR((slow.velocity(2 * 1.3) - 0.5 * s.velocity(1.3)).norm(), 0, 1e-12);
  EXPECT_NEAR((slow.acceleration(2 * 1.3) - 0.25 * s.acceleration(1.3)).norm(), 0, 1e-12);
}

TEST(UniformBspline, RejectsBadInput) {
  EXPECT_THROW(
      UniformBspline({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()},
                     0.1),
      std::invalid_argument);
  std::mt19937_64 rng(4);
  EXPECT_THROW(randomSpline(rng, 5, 0.0), std::invalid_argument);
  EXPECT_THROW(fitBspline({Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, 0.1, {}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::planner::trajectory
