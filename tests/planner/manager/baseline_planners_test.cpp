// The contract every registered local planner keeps (mjps and the baselines ego, eni, ei), and
// the registry.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "planner/manager/esdf_planner.hpp"
#include "planner/manager/planner.hpp"
#include "planner/manager/planner_tools.hpp"
#include "planner/manager/trajectory_manager.hpp"
#include "tests/planner/manager/planner_test_util.hpp"

namespace quadsim::planner::manager {
namespace {

using test::expectSampledSafe;
using test::forest;
using test::kFrame;
using test::limits;
using test::straightSpline;
using test::Z;

class PlannerContract : public ::testing::TestWithParam<std::string> {};

// through patches of 8 cylinders, from a moving start given the colliding straight line as
// initial trajectory: at least 9 of 10 plans succeed, and every success is collision-free on the
// inflated grid sampled every 0.01 s, within 1.05x the limits, and keeps both boundary states
TEST_P(PlannerContract, PlansCollisionFreeThroughCylinderPatches) {
  const trajectory::BoundaryState start{{0, 0, 1}, {1.0, 0.2, 0}, {0.5, 0, 0}};
  const trajectory::BoundaryState end{Eigen::Vector3d(6, 0, 1.2), Z, Z};
  int successes = 0;
  std::string failed;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const search::Grid3 grid = forest(8, seed);
    const std::unique_ptr<Planner> planner = makePlanner(GetParam(), limits(2.0, 3.0));
    EXPECT_EQ(planner->name(), GetParam());
    const LocalPlanResult r = planner->plan(grid, kFrame, start, end, straightSpline(start, end));
    if (r.status != LocalPlanStatus::kSuccess) {
      failed += " seed " + std::to_string(seed) + ": " + toString(r.status) + " (" +
                std::to_string(r.iterations) + " iterations, " + std::to_string(r.escalations) +
                " escalations, " + std::to_string(r.reallocations) + " reallocations);";
      continue;
    }
    ++successes;
    ASSERT_TRUE(r.spline);
    const trajectory::UniformBspline& s = *r.spline;
    expectSampledSafe(grid, s, seed);
    EXPECT_LT((s.position(0) - start.position).norm(), 1e-6);
    EXPECT_LT((s.velocity(0) - start.velocity).norm(), 1e-6);
    EXPECT_LT((s.position(s.duration()) - end.position).norm(), 1e-6);
    EXPECT_LT(s.velocity(s.duration()).norm(), 1e-6);
    EXPECT_GT(r.attempts, 0);
    EXPECT_GE(r.total_ms, r.frontend_ms);
  }
  EXPECT_GE(successes, 9) << GetParam() << failed;
}

TEST_P(PlannerContract, OccupiedEndsAreReported) {
  search::Grid3 grid(search::Index(40, 40, 20));
  for (int z = 0; z < 20; ++z) grid.setBlocked(search::Index(30, 10, z), true);
  const trajectory::BoundaryState a{kFrame.centre({5, 10, 10}), Z, Z};
  const trajectory::BoundaryState b{kFrame.centre({30, 10, 10}), Z, Z};
  const std::unique_ptr<Planner> planner = makePlanner(GetParam(), limits(2.0, 3.0));
  EXPECT_EQ(planner->plan(grid, kFrame, a, b, std::nullopt).status, LocalPlanStatus::kGoalOccupied);
  EXPECT_EQ(planner->plan(grid, kFrame, b, a, std::nullopt).status,
            LocalPlanStatus::kStartOccupied);
}

TEST_P(PlannerContract, RejectsBadParameters) {
  LocalPlannerParams p = limits(2.0, 3.0);
  p.optimizer.max_velocity = 0;
  EXPECT_THROW(makePlanner(GetParam(), p), std::invalid_argument);
  p = limits(2.0, 3.0);
  p.knot_span = -1;
  EXPECT_THROW(makePlanner(GetParam(), p), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Registered, PlannerContract, ::testing::Values("mjps", "ego", "eni", "ei"),
                         [](const auto& info) { return info.param; });

// the baselines' own parameters are checked too
TEST(Baselines, RejectBadParameters) {
  LocalPlannerParams p = limits(2.0, 3.0);
  p.ego.dist0 = 0;
  EXPECT_THROW(makePlanner("ego", p), std::invalid_argument);
  p = limits(2.0, 3.0);
  p.esdf.lambda_distance = 0;
  EXPECT_THROW(makePlanner("eni", p), std::invalid_argument);
  EXPECT_THROW(makePlanner("ei", p), std::invalid_argument);
}

// the ESDF planners build their field over the plan's grid and report its time; the others
// build none
TEST(Baselines, OnlyTheEsdfPlannersSpendTimeOnADistanceField) {
  const trajectory::BoundaryState start{{0, 0, 1}, Z, Z};
  const trajectory::BoundaryState end{Eigen::Vector3d(6, 0, 1.2), Z, Z};
  const search::Grid3 grid = forest(12, 3);
  for (const std::string name : {"mjps", "ego", "eni", "ei"}) {
    const LocalPlanResult r =
        makePlanner(name, limits(2.0, 3.0))->plan(grid, kFrame, start, end, std::nullopt);
    if (name == "eni" || name == "ei")
      EXPECT_GT(r.esdf_ms, 0) << name;
    else
      EXPECT_EQ(r.esdf_ms, 0) << name;
  }
  EsdfPlanner eni(EsdfInit::kCollisionFree, limits(2.0, 3.0));
  eni.plan(grid, kFrame, start, end, std::nullopt);
  EXPECT_EQ(eni.esdf().size(), grid.size());
}

// in flight the ESDF planners share the manager's field, built from the map alone; the plan's
// grid blocks more near the vehicle (unknown space, TrajectoryManager's unknown-space rule). Here
// a shell 0.5-1.5 m round the start, open only in the camera's view ahead (87 x 58 degrees) and
// narrowed by two voxels, as it is at take-off: at least 17 of the 20 plans succeed and keep off
// it though the shared field does not hold it (13 when the planners see the shared field only)
TEST(Baselines, TheEsdfPlannersKeepOffWhatThePlansGridBlocksBeyondTheSharedField) {
  const trajectory::BoundaryState start{{0, 0, 1}, Z, Z};
  const trajectory::BoundaryState end{Eigen::Vector3d(6, 0, 1.2), Z, Z};
  int successes = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const search::Grid3 trees = forest(8, seed);
    search::Grid3 grid = trees;
    const double half_w = 43.5 * M_PI / 180, half_h = 29 * M_PI / 180;
    const search::Index size = grid.size();
    for (int z = 0; z < size.z(); ++z)
      for (int y = 0; y < size.y(); ++y)
        for (int x = 0; x < size.x(); ++x) {
          const Eigen::Vector3d d = kFrame.centre(search::Index(x, y, z)) - start.position;
          const double r = d.norm();
          if (r <= 0.5 || r > 1.5) continue;
          // seen: within the view less two voxels (0.2 m) on every side
          const bool seen = d.x() > 0 && std::atan2(std::abs(d.y()), d.x()) < half_w &&
                            std::atan2(std::abs(d.z()), d.x()) < half_h &&
                            d.x() * std::tan(half_w) - std::abs(d.y()) > 0.2 &&
                            d.x() * std::tan(half_h) - std::abs(d.z()) > 0.2;
          if (!seen) grid.setBlocked(search::Index(x, y, z), true);
        }
    auto field = std::make_shared<map::Esdf>();
    field->build(trees.data(), trees.size(), kFrame.origin, kFrame.resolution);
    for (const EsdfInit init : {EsdfInit::kCollisionFree, EsdfInit::kCollisionBased}) {
      EsdfPlanner planner(init, limits(2.0, 3.0));
      planner.useDistanceField(field);
      const LocalPlanResult r = planner.plan(grid, kFrame, start, end, straightSpline(start, end));
      if (r.status != LocalPlanStatus::kSuccess) continue;
      ++successes;
      expectSampledSafe(grid, *r.spline, seed);
    }
  }
  EXPECT_GE(successes, 17);
}

// a planner of one's own: registered by name, made by the registry, flown by the manager
class StraightLinePlanner final : public Planner {
 public:
  std::string name() const override { return "straight_test"; }
  LocalPlanResult plan(const search::Grid3&, const GridFrame&,
                       const trajectory::BoundaryState& start, const trajectory::BoundaryState& end,
                       const std::optional<trajectory::UniformBspline>&) override {
    LocalPlanResult r;
    r.status = LocalPlanStatus::kSuccess;
    r.spline = straightSpline(start, end);
    ++calls;
    return r;
  }
  static inline int calls = 0;
};

TEST(PlannerRegistry, NamesUnknownPlannersAndTakesOnesOwn) {
  EXPECT_EQ(plannerNameList().rfind("mjps, ego, eni, ei", 0), 0u);
  try {
    makePlanner("nope", {});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mjps, ego, eni, ei"), std::string::npos) << e.what();
  }
  EXPECT_THROW(registerPlanner({"mjps", "again",
                                [](const LocalPlannerParams&) {
                                  return std::make_unique<StraightLinePlanner>();
                                }}),
               std::invalid_argument);
  EXPECT_THROW(registerPlanner({"Bad Name", "",
                                [](const LocalPlannerParams&) {
                                  return std::make_unique<StraightLinePlanner>();
                                }}),
               std::invalid_argument);
  registerPlanner(
      {"straight_test", "a straight line, for this test",
       [](const LocalPlannerParams&) { return std::make_unique<StraightLinePlanner>(); }});
  EXPECT_TRUE(isRegisteredPlanner("straight_test"));
  ManagerParams mp;
  mp.name = "straight_test";
  TrajectoryManager manager(mp);
  EXPECT_EQ(manager.planner().name(), "straight_test");
  mp.name = "nope";
  EXPECT_THROW(TrajectoryManager{mp}, std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::planner::manager
