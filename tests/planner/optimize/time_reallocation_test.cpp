#include "planner/optimize/time_reallocation.hpp"

#include <gtest/gtest.h>

namespace quadsim::planner::optimize {
namespace {

TEST(TimeReallocation, TooFastSplineBecomesFeasibleAndKeepsItsEnds) {
  // a slalom flown far too fast: 0.1 s knots over points 0.4 m apart
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 25; ++k) pts.emplace_back(0.4 * k, 0.6 * std::sin(0.8 * k), 1.0);
  const trajectory::BoundaryState start{pts.front(), Eigen::Vector3d(1.0, 0, 0),
                                        Eigen::Vector3d::Zero()};
  const trajectory::BoundaryState end{pts.back(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const trajectory::UniformBspline fast = trajectory::fitBspline(pts, 0.1, start, end);
  const FeasibilityCheck before = checkFeasibility(fast, 2.0, 3.0);
  ASSERT_FALSE(before.feasible);
  EXPECT_GT(before.stretch, 1.5);
  FeasibilityCheck after;
  const trajectory::UniformBspline s = makeFeasible(fast, 2.0, 3.0, start, end, 10, &after);
  EXPECT_TRUE(after.feasible) << after.max_velocity << " " << after.max_acceleration;
  // sampled every 0.01 s: within the limits (the control points bound the curve)
  for (double t = 0; t <= s.duration(); t += 0.01) {
    EXPECT_LE(s.velocity(t).cwiseAbs().maxCoeff(), 2.0 * 1.05) << t;
    EXPECT_LE(s.acceleration(t).cwiseAbs().maxCoeff(), 3.0 * 1.05) << t;
  }
  // the boundary states are kept exactly, and the spline takes longer
  EXPECT_NEAR((s.position(0) - start.position).norm(), 0, 1e-9);
  EXPECT_NEAR((s.velocity(0) - start.velocity).norm(), 0, 1e-9);
  EXPECT_NEAR((s.acceleration(0) - start.acceleration).norm(), 0, 1e-9);
  EXPECT_NEAR((s.position(s.duration()) - end.position).norm(), 0, 1e-9);
  EXPECT_NEAR((s.velocity(s.duration()) - end.velocity).norm(), 0, 1e-9);
  EXPECT_GT(s.duration(), fast.duration() * before.stretch * 0.99);
}

TEST(TimeReallocation, FeasibleSplineIsLeftAlone) {
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 10; ++k) pts.emplace_back(0.1 * k, 0, 1);
  const trajectory::BoundaryState start{pts.front(), Eigen::Vector3d(0.3, 0, 0),
                                        Eigen::Vector3d::Zero()};
  const trajectory::BoundaryState end{pts.back(), Eigen::Vector3d(0.3, 0, 0),
                                      Eigen::Vector3d::Zero()};
  const trajectory::UniformBspline s = trajectory::fitBspline(pts, 0.3, start, end);
  FeasibilityCheck c;
  const trajectory::UniformBspline same = makeFeasible(s, 2.0, 3.0, start, end, 5, &c);
  EXPECT_TRUE(c.feasible);
  EXPECT_DOUBLE_EQ(same.knotSpan(), s.knotSpan());
  EXPECT_THROW(reallocateTime(s, 0.0, start, end), std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::planner::optimize
