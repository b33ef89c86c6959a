// One local plan with the planning library alone: a map (a grid with a pillar across the way),
// a start and a goal in, a collision-free trajectory within the limits out. Built in this
// project and, by scripts/test-install.sh, against the installed package (find_package(quadsim)).

#include <cstdio>

#include "planner/manager/planner.hpp"

namespace pm = quadsim::planner::manager;
using quadsim::planner::search::Grid3;
using quadsim::planner::search::Index;

int main() {
  // 8 x 6 x 2.5 m at 0.1 m, its corner at (-1, -3, 0); a pillar of radius 0.5 m at (3, 0),
  // inflated as the planner expects (the map's inflation is the vehicle's clearance)
  const pm::GridFrame frame{Eigen::Vector3d(-1, -3, 0), 0.1};
  Grid3 grid(Index(80, 60, 25));
  for (int x = 0; x < 80; ++x)
    for (int y = 0; y < 60; ++y)
      if ((frame.centre(Index(x, y, 0)).head<2>() - Eigen::Vector2d(3, 0)).norm() <= 0.5)
        for (int z = 0; z < 25; ++z) grid.setBlocked(Index(x, y, z), true);

  pm::LocalPlannerParams params;
  params.optimizer.max_velocity = 2.0;      // m/s, per axis
  params.optimizer.max_acceleration = 3.0;  // m/s², per axis
  const std::unique_ptr<pm::Planner> planner = pm::makePlanner("mjps", params);

  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const quadsim::planner::trajectory::BoundaryState start{Eigen::Vector3d(0, 0, 1), zero, zero};
  const quadsim::planner::trajectory::BoundaryState goal{Eigen::Vector3d(6, 0, 1), zero, zero};
  const pm::LocalPlanResult r = planner->plan(grid, frame, start, goal, std::nullopt);
  if (r.status != pm::LocalPlanStatus::kSuccess) {
    std::fprintf(stderr, "plan_once: no plan (%s)\n", pm::toString(r.status));
    return 1;
  }
  const auto& s = *r.spline;
  for (double t = 0; t <= s.duration(); t += 0.01)
    if (grid.blocked(frame.toIndex(s.position(t)))) {
      std::fprintf(stderr, "plan_once: the trajectory collides at t = %.2f s\n", t);
      return 1;
    }
  std::printf(
      "plan_once: %s planned %.2f s from (0, 0, 1) to (6, 0, 1) round the pillar in %.2f ms\n",
      planner->name().c_str(), s.duration(), r.total_ms);
  for (double t = 0; t <= s.duration() + 1e-9; t += s.duration() / 4) {
    const Eigen::Vector3d p = s.position(t), v = s.velocity(t);
    std::printf(
        "  t %5.2f s  position (%5.2f, %5.2f, %5.2f) m  velocity (%5.2f, %5.2f, %5.2f) m/s\n", t,
        p.x(), p.y(), p.z(), v.x(), v.y(), v.z());
  }
  return 0;
}
