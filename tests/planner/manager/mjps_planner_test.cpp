#include "planner/manager/mjps_planner.hpp"
#include "planner/manager/planner_tools.hpp"
#include "planner/search/path_postprocess.hpp"
#include "tests/planner/manager/planner_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace quadsim::planner::manager {
namespace {

using search::Grid3;
using search::Index;
using test::expectSampledSafe;
using test::forest;
using test::kFrame;
using test::limits;
using test::straightSpline;
using test::Z;

// on forest problems, the plans sampled every 0.01 s are collision-free on the inflated grid,
// within 1.05x the limits, and keep both boundary states. The start moves: a rescale would
// change the shape, so every time reallocation is optimized again (reallocation_tolerance 0)
TEST(MJpsPlanner, ForestPlansAreCollisionFreeWithinLimitsAndKeepTheirEnds) {
  const trajectory::BoundaryState start{{0, 0, 1}, {1.0, 0.2, 0}, {0.5, 0, 0}};
  const trajectory::BoundaryState end{Eigen::Vector3d(6, 0, 1.2), Z, Z};
  int successes = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Grid3 grid = forest(12, seed);
    MJpsPlanner planner(limits(2.0, 3.0));
    const LocalPlanResult r = planner.plan(grid, kFrame, start, end, std::nullopt);
    if (r.status != LocalPlanStatus::kSuccess) {
      ADD_FAILURE() << "seed " << seed << ": " << toString(r.status);
      continue;
    }
    ++successes;
    ASSERT_TRUE(r.spline);
    const trajectory::UniformBspline& s = *r.spline;
    EXPECT_GT(r.attempts, 0);
    EXPECT_GE(r.guide.size(), 2u);
    EXPECT_EQ(r.reoptimizations, r.reallocations);
    expectSampledSafe(grid, s, seed);
    const double T = s.duration();
    EXPECT_NEAR((s.position(0) - start.position).norm(), 0, 1e-6);
    EXPECT_NEAR((s.velocity(0) - start.velocity).norm(), 0, 1e-6);
    EXPECT_NEAR((s.acceleration(0) - start.acceleration).norm(), 0, 1e-6);
    EXPECT_NEAR((s.position(T) - end.position).norm(), 0, 1e-6);
    EXPECT_NEAR((s.velocity(T) - end.velocity).norm(), 0, 1e-6);
    EXPECT_NEAR((s.acceleration(T) - end.acceleration).norm(), 0, 1e-6);
  }
  EXPECT_EQ(successes, 10);
}

// from rest to rest a time reallocation keeps the optimized shape exactly: some plans take it
// without a re-optimization, and they are collision-free and within the limits
TEST(MJpsPlanner, RestToRestReallocationsKeepTheOptimizedShape) {
  const trajectory::BoundaryState start{{0, 0, 1}, Z, Z}, end{Eigen::Vector3d(6, 0, 1), Z, Z};
  const trajectory::UniformBspline straight = straightSpline(start, end);
  int kept = 0;
  MJpsPlanner planner(limits(2.0, 3.0));
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Grid3 grid = forest(20, seed);
    const LocalPlanResult r = planner.plan(grid, kFrame, start, end, straight);
    EXPECT_LE(r.reoptimizations, r.reallocations);
    if (r.status != LocalPlanStatus::kSuccess || r.reoptimizations == r.reallocations) continue;
    ++kept;
    const trajectory::UniformBspline& s = *r.spline;
    expectSampledSafe(grid, s, seed);
    EXPECT_NEAR((s.position(s.duration()) - end.position).norm(), 0, 1e-6);
  }
  EXPECT_GT(kept, 0);
}

// dense patches, one attempt from the straight line: raising λ2 when a round ends in a
// collision that no new guide pair addresses turns failed first attempts into collision-free
// ones (OptimizerParams::collision_escalation)
TEST(MJpsPlanner, RaisingTheCollisionWeightSavesFirstAttemptsInDensePatches) {
  const trajectory::BoundaryState start{{0, 0, 1}, Z, Z}, end{Eigen::Vector3d(6, 0, 1), Z, Z};
  const trajectory::UniformBspline straight = straightSpline(start, end);
  int without = 0, with = 0, escalated = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const Grid3 grid = forest(20, seed);
    for (const int escalations : {0, 1}) {
      LocalPlannerParams p = limits(2.0, 3.0);
      p.max_attempts = 1;
      p.optimizer.max_escalations = escalations;
      MJpsPlanner planner(p);
      const LocalPlanResult r = planner.plan(grid, kFrame, start, end, straight);
      ASSERT_TRUE(r.last);
      if (!escalations) {
        EXPECT_EQ(r.escalations, 0);
      }
      if (r.status != LocalPlanStatus::kSuccess) continue;
      for (double t = 0; t <= r.spline->duration(); t += 0.01)
        ASSERT_FALSE(grid.blocked(kFrame.toIndex(r.spline->position(t)))) << "seed " << seed;
      (escalations ? with : without)++;
      if (escalations && r.escalations > 0) ++escalated;
    }
  }
  EXPECT_GT(escalated, 0);
  EXPECT_GT(with, without);
  RecordProperty("first_attempt_successes_without", without);
  RecordProperty("first_attempt_successes_with", with);
}

// the voxel of a point is std::floor of its grid coordinates, on both sides of the origin and
// on voxel faces
TEST(GridFrame, ToIndexIsTheFloorOfTheGridCoordinates) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 10000; ++k) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (k % 4 == 0) p = (p * 10).array().round() / 10;  // on faces (up to rounding)
    const Eigen::Vector3d v = (p - kFrame.origin) / kFrame.resolution;
    const Index expected(static_cast<int>(std::floor(v.x())), static_cast<int>(std::floor(v.y())),
                         static_cast<int>(std::floor(v.z())));
    ASSERT_EQ(kFrame.toIndex(p), expected) << p.transpose();
  }
  EXPECT_EQ(kFrame.toIndex(Eigen::Vector3d(-1.0, -3.0, 0.0)), Index(0, 0, 0));
  EXPECT_EQ(kFrame.toIndex(Eigen::Vector3d(-1.05, -3.05, -0.05)), Index(-1, -1, -1));
}

TEST(MJpsPlanner, OccupiedEndsAndUnreachableGoalsAreReported) {
  Grid3 grid(Index(80, 60, 25));
  const trajectory::BoundaryState a{Eigen::Vector3d(0, 0, 1), Z, Z},
      b{Eigen::Vector3d(6, 0, 1), Z, Z};
  // a block around the goal
  for (int x = 62; x <= 74; ++x)
    for (int y = 24; y <= 36; ++y)
      for (int z = 0; z < 25; ++z) grid.setBlocked(Index(x, y, z), true);
  MJpsPlanner planner(limits(2.0, 3.0));
  EXPECT_EQ(planner.plan(grid, kFrame, a, b, std::nullopt).status, LocalPlanStatus::kGoalOccupied);
  EXPECT_EQ(planner.plan(grid, kFrame, b, a, std::nullopt).status, LocalPlanStatus::kStartOccupied);
  // hollow the block: the goal is free but walled in
  for (int x = 63; x <= 73; ++x)
    for (int y = 25; y <= 35; ++y)
      for (int z = 1; z < 24; ++z) grid.setBlocked(Index(x, y, z), false);
  const LocalPlanResult r = planner.plan(grid, kFrame, a, b, std::nullopt);
  EXPECT_EQ(r.status, LocalPlanStatus::kNoPath);
  EXPECT_FALSE(r.spline);
}

// the guide is the line-of-sight shortcut of the M-JPS path, whether the planner searched or
// saw the straight segment free and skipped the search: over forests with the ends in the
// open, some seen straight and some not, the first attempt's guide equals the shortcut of a
// fresh M-JPS search on the same grid
TEST(MJpsPlanner, TheGuideIsTheShortcutMJpsPathWithOrWithoutASearch) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uy(-2.5, 2.5), uz(0.3, 2.2);
  LocalPlannerParams p = limits(2.0, 3.0);
  p.max_attempts = 1;
  int straight = 0, searched = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const Grid3 grid = forest(static_cast<int>(seed % 8), seed);
    const trajectory::BoundaryState a{Eigen::Vector3d(-0.5, uy(rng), uz(rng)), Z, Z},
        b{Eigen::Vector3d(6.5, uy(rng), uz(rng)), Z, Z};
    const Index s = kFrame.toIndex(a.position), g = kFrame.toIndex(b.position);
    if (grid.blocked(s) || grid.blocked(g)) continue;
    search::MJps fresh(p.frontend);
    const search::SearchResult sr = fresh.search(grid, s, g, p.search);
    ASSERT_EQ(sr.status, search::SearchStatus::kFound) << "seed " << seed;
    std::vector<Eigen::Vector3d> expected;
    for (const Index& i : search::shortcutPath(grid, sr.path)) expected.push_back(kFrame.centre(i));
    expected.front() = a.position;
    expected.back() = b.position;
    (expected.size() == 2 ? straight : searched) += 1;
    MJpsPlanner planner(p);
    const LocalPlanResult r = planner.plan(grid, kFrame, a, b, std::nullopt);
    ASSERT_EQ(r.guide.size(), expected.size()) << "seed " << seed;
    for (size_t k = 0; k < expected.size(); ++k)
      EXPECT_EQ(r.guide[k], expected[k]) << "seed " << seed << " point " << k;
  }
  EXPECT_GE(straight, 5);
  EXPECT_GE(searched, 5);
}

TEST(MJpsPlanner, RejectsBadParameters) {
  LocalPlannerParams p;
  p.knot_span = 0;
  EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument);
  p = {};
  p.max_attempts = 0;
  EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument);
  p = {};
  p.optimizer.max_velocity = -1;
  EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument);
  p = {};
  p.optimizer.collision_escalation = 0.5;
  EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument);
  p = {};
  p.optimizer.max_escalations = -1;
  EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument);
  p = {};
  p.optimizer.lbfgs_memory = 0;
  EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    p = {};
    p.optimizer.gradient_tolerance = bad;
    EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument) << bad;
  }
  for (double bad : {-0.01, 1.0, std::nan("")}) {
    p = {};
    p.optimizer.objective_tolerance = bad;
    EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument) << bad;
  }
  for (double bad : {-0.01, std::nan("")}) {
    p = {};
    p.reallocation_tolerance = bad;
    EXPECT_THROW(MJpsPlanner{p}, std::invalid_argument) << bad;
  }
}

TEST(PlannerTools, SplineAlongPathFollowsThePathAtTheGivenSpeed) {
  const std::vector<Eigen::Vector3d> path{{0, 0, 1}, {2, 0, 1}, {2, 2, 1}};
  const trajectory::BoundaryState a{path.front(), Z, Z}, b{path.back(), Z, Z};
  const auto s = splineAlongPath(path, 1.0, 0.2, a, b);
  EXPECT_NEAR(s.duration(), 4.0, 0.2 + 1e-9);  // 4 m at 1 m/s, whole knots
  EXPECT_NEAR((s.position(0) - path.front()).norm(), 0, 1e-9);
  EXPECT_NEAR((s.position(s.duration()) - path.back()).norm(), 0, 1e-9);
  EXPECT_LT((s.position(s.duration() / 2) - Eigen::Vector3d(2, 0, 1)).norm(), 0.3);
}

}  // namespace
}  // namespace quadsim::planner::manager
