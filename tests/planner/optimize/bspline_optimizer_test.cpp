#include "planner/optimize/bspline_optimizer.hpp"

#include <gtest/gtest.h>

namespace quadsim::planner::optimize {
namespace {

// two vertical cylinders (inflated obstacles) across a straight line from (0, 0, 1) to (6, 0, 1)
bool occupied(const Eigen::Vector3d& p) {
  return (p.head<2>() - Eigen::Vector2d(2.0, 0.1)).norm() < 0.5 ||
         (p.head<2>() - Eigen::Vector2d(4.2, -0.1)).norm() < 0.5;
}

class Optimizer : public ::testing::TestWithParam<Solver> {};

TEST_P(Optimizer, TakesAStraightSplineOutOfTheObstaclesAndKeepsItsEnds) {
  // initial guess: the straight line, at 1.5 m/s, fitted with rest at both ends
  const double ts = 0.2;
  std::vector<Eigen::Vector3d> line;
  for (int k = 0; k <= 20; ++k) line.emplace_back(0.3 * k, 0.0, 1.0);
  trajectory::BoundaryState start{line.front(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  trajectory::BoundaryState end{line.back(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const trajectory::UniformBspline initial = trajectory::fitBspline(line, ts, start, end);
  // the front end's path around both cylinders
  const std::vector<Eigen::Vector3d> guide{{0, 0, 1},      {1.4, 0.8, 1},  {2.6, 0.8, 1},
                                           {3.6, -0.8, 1}, {4.8, -0.8, 1}, {6, 0, 1}};
  OptimizerParams p;
  p.solver = GetParam();
  const OptimizerResult r = optimizeBspline(initial, guide, occupied, p);
  EXPECT_EQ(r.status, OptimizerStatus::kSuccess) << toString(r.status);
  EXPECT_GT(r.iterations, 0);
  // the sampled trajectory is clear of the (inflated) obstacles
  for (double t = 0; t <= r.spline.duration(); t += 0.01)
    ASSERT_FALSE(occupied(r.spline.position(t))) << t;
  // the ends are kept exactly
  for (double t : {0.0, r.spline.duration()}) {
    EXPECT_NEAR((r.spline.position(t) - initial.position(t)).norm(), 0, 1e-9);
    EXPECT_NEAR((r.spline.velocity(t) - initial.velocity(t)).norm(), 0, 1e-9);
    EXPECT_NEAR((r.spline.acceleration(t) - initial.acceleration(t)).norm(), 0, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Solvers, Optimizer,
                         ::testing::Values(Solver::kGradientDescent, Solver::kLbfgs),
                         [](const auto& info) { return std::string(toString(info.param)); });

}  // namespace
}  // namespace quadsim::planner::optimize
