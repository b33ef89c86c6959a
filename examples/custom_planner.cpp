// A local planner of one's own behind the planner interface, registered by name (the example of
// planner/manager/README.md, built and run by the test suite).

#include <cstdio>

#include "planner/manager/planner.hpp"
#include "planner/manager/planner_tools.hpp"

namespace pm = quadsim::planner::manager;

// A* path, fitted spline, stretched in time until within the limits
class AStarFit final : public pm::Planner {
 public:
  explicit AStarFit(const pm::LocalPlannerParams& p) : params_(p) {}
  std::string name() const override { return "astar_fit"; }
  pm::LocalPlanResult plan(
      const quadsim::planner::search::Grid3& grid, const pm::GridFrame& frame,
      const quadsim::planner::trajectory::BoundaryState& start,
      const quadsim::planner::trajectory::BoundaryState& end,
      const std::optional<quadsim::planner::trajectory::UniformBspline>&) override {
    pm::LocalPlanResult r;
    if (auto blocked = pm::endsBlocked(grid, frame, start, end)) {
      r.status = *blocked;
      return r;
    }
    r.guide = pm::gridPath(astar_, grid, frame, start.position, end.position, params_.search,
                           &r.frontend_ms);
    if (r.guide.empty()) return r;  // kNoPath
    auto spline = pm::splineAlongPath(r.guide, 1.0, params_.knot_span, start, end);
    const auto clear = [&](const auto& s) { return pm::splineClear(s, grid, frame, 0.02); };
    const bool feasible = pm::stretchUntilFeasible(
        spline, start, end, params_, clear, [](auto&) { return false; }, r);
    r.status = !clear(spline) ? pm::LocalPlanStatus::kCollision
               : feasible     ? pm::LocalPlanStatus::kSuccess
                              : pm::LocalPlanStatus::kInfeasible;
    r.spline = spline;
    return r;
  }

 private:
  pm::LocalPlannerParams params_;
  quadsim::planner::search::AStar astar_;
};

int main() {
  // once, before the planners are listed or made
  pm::registerPlanner(
      {"astar_fit", "A* path, fitted and slowed down",
       [](const pm::LocalPlannerParams& p) { return std::make_unique<AStarFit>(p); }});

  // made by name like the built-in planners: a plan past a wall 6 m ahead
  quadsim::planner::search::Grid3 grid(quadsim::planner::search::Index(80, 40, 20));
  for (int y = 0; y < 30; ++y)
    for (int z = 0; z < 20; ++z) grid.setBlocked({40, y, z}, true);
  const pm::GridFrame frame{Eigen::Vector3d(-1, -2, 0), 0.1};
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const quadsim::planner::trajectory::BoundaryState a{{0, 0, 1}, zero, zero},
      b{{6, 0, 1}, zero, zero};
  const auto r = pm::makePlanner("astar_fit", {})->plan(grid, frame, a, b, std::nullopt);
  std::printf("astar_fit: %s, %.1f s, registered planners: %s\n", pm::toString(r.status),
              r.spline ? r.spline->duration() : 0.0, pm::plannerNameList().c_str());
  return r.status == pm::LocalPlanStatus::kSuccess ? 0 : 1;
}
