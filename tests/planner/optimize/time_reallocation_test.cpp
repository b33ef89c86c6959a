#include "planner/optimize/time_reallocation.hpp"

#include <gtest/gtest.h>

namespace quadsim::planner::optimize {
namespace {

// the spline starts and ends in exactly the given states
void expectEnds(const trajectory::UniformBspline& s, const trajectory::BoundaryState& start,
                const trajectory::BoundaryState& end) {
  const double T = s.duration();
  EXPECT_NEAR((s.position(0) - start.position).norm(), 0, 1e-9);
  EXPECT_NEAR((s.velocity(0) - start.velocity).norm(), 0, 1e-9);
  EXPECT_NEAR((s.acceleration(0) - start.acceleration).norm(), 0, 1e-9);
  EXPECT_NEAR((s.position(T) - end.position).norm(), 0, 1e-9);
  EXPECT_NEAR((s.velocity(T) - end.velocity).norm(), 0, 1e-9);
  EXPECT_NEAR((s.acceleration(T) - end.acceleration).norm(), 0, 1e-9);
}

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
  expectEnds(s, start, end);
  EXPECT_GT(s.duration(), fast.duration() * before.stretch * 0.99);
}

TEST(TimeReallocation, RescaleKeepsTheInteriorAndTheEndsAndSlowsByTheStretch) {
  // the slalom again, moving at both ends: the boundary control points depend on the span
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 25; ++k) pts.emplace_back(0.4 * k, 0.6 * std::sin(0.8 * k), 1.0);
  const trajectory::BoundaryState start{pts.front(), Eigen::Vector3d(1.0, 0.5, 0),
                                        Eigen::Vector3d(0.5, 0, -0.4)};
  const trajectory::BoundaryState end{pts.back(), Eigen::Vector3d(0.8, 0, 0),
                                      Eigen::Vector3d(0, 0.3, 0)};
  const trajectory::UniformBspline fast = trajectory::fitBspline(pts, 0.1, start, end);
  const double stretch = 2.5;
  const trajectory::UniformBspline s = rescaleTime(fast, stretch, start, end);
  ASSERT_EQ(s.controlPoints().size(), fast.controlPoints().size());
  EXPECT_DOUBLE_EQ(s.knotSpan(), 0.1 * stretch);
  // the interior control points are the same: the same curve between the first and last three
  // knot spans, its velocity and acceleration control points there scaled by 1/s and 1/s²
  const size_t n = s.controlPoints().size();
  for (size_t i = 3; i + 3 < n; ++i) EXPECT_EQ(s.controlPoints()[i], fast.controlPoints()[i]) << i;
  for (size_t i = 3; i + 4 < n; ++i)  // from Q_i and Q_i+1
    EXPECT_NEAR((s.velocityControlPoints()[i] - fast.velocityControlPoints()[i] / stretch).norm(),
                0, 1e-12);
  for (size_t i = 3; i + 5 < n; ++i)  // from Q_i .. Q_i+2
    EXPECT_NEAR((s.accelerationControlPoints()[i] -
                 fast.accelerationControlPoints()[i] / (stretch * stretch))
                    .norm(),
                0, 1e-12);
  EXPECT_NEAR((s.position(3 * s.knotSpan()) - fast.position(3 * fast.knotSpan())).norm(), 0, 1e-12);
  // the boundary states are kept exactly
  expectEnds(s, start, end);
  EXPECT_NEAR(s.duration(), fast.duration() * stretch, 1e-9);
  EXPECT_THROW(rescaleTime(fast, 0.0, start, end), std::invalid_argument);
  EXPECT_THROW(rescaleTime(fast, std::nan(""), start, end), std::invalid_argument);
}

// the shape change of a retimed spline: none for the same control points at another knot span,
// |d| for a shift by d, and none for rescaleTime() between states at rest
TEST(TimeReallocation, ShapeChangeComparesTheCurvesAtTheSameFractionOfTheirDurations) {
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k <= 12; ++k) pts.emplace_back(0.3 * k, 0.5 * std::sin(0.9 * k), 1.0);
  const trajectory::BoundaryState rest0{pts.front(), Eigen::Vector3d::Zero(),
                                        Eigen::Vector3d::Zero()};
  const trajectory::BoundaryState rest1{pts.back(), Eigen::Vector3d::Zero(),
                                        Eigen::Vector3d::Zero()};
  const trajectory::UniformBspline s = trajectory::fitBspline(pts, 0.2, rest0, rest1);
  EXPECT_NEAR(shapeChange(s, s.withKnotSpan(0.5)), 0, 1e-12);
  std::vector<Eigen::Vector3d> shifted = s.controlPoints();
  for (auto& q : shifted) q += Eigen::Vector3d(0.03, -0.04, 0);
  EXPECT_NEAR(shapeChange(s, trajectory::UniformBspline(shifted, 0.2)), 0.05, 1e-12);
  EXPECT_NEAR(shapeChange(s, rescaleTime(s, 1.7, rest0, rest1)), 0, 1e-12);
  // moving ends: the first and last spans bend
  trajectory::BoundaryState moving0 = rest0, moving1 = rest1;
  moving0.velocity = Eigen::Vector3d(1.5, 0, 0);
  moving1.velocity = Eigen::Vector3d(1.5, 0, 0);
  const trajectory::UniformBspline m = trajectory::fitBspline(pts, 0.2, moving0, moving1);
  EXPECT_GT(shapeChange(m, rescaleTime(m, 1.7, moving0, moving1)), 0.05);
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
