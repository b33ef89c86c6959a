#include "planner/manager/ego_planner.hpp"

#include <chrono>
#include <random>

#include "planner/manager/planner_tools.hpp"

namespace quadsim::planner::manager {

EgoPlanner::EgoPlanner(const LocalPlannerParams& p) : params_(p) {
  validateShared(p, "ego");
}

LocalPlanResult EgoPlanner::plan(const search::Grid3& grid, const GridFrame& frame,
                                 const trajectory::BoundaryState& start,
                                 const trajectory::BoundaryState& end,
                                 const std::optional<trajectory::UniformBspline>& initial) {
  const auto t0 = std::chrono::steady_clock::now();
  LocalPlanResult r;
  const auto finish = [&] {
    r.total_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    r.optimizer_ms = r.total_ms - r.frontend_ms;
    return r;
  };
  if (const auto blocked = endsBlocked(grid, frame, start, end)) {
    r.status = *blocked;
    return finish();
  }
  const double vmax = params_.optimizer.max_velocity, amax = params_.optimizer.max_acceleration;
  const double step = params_.optimizer.guide_step;
  const optimize::OccupiedFn occupied = occupiedOn(grid, frame);
  // the front end: A* between the free control points around each colliding segment
  const optimize::PathFinder find_path = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return gridPath(astar_, grid, frame, a, b, params_.search, &r.frontend_ms);
  };
  // one optimization (rebounds and restarts inside), then time stretching
  const auto optimize = [&](trajectory::UniformBspline& s) {
    ++r.attempts;
    const optimize::EgoResult e =
        optimize::optimizeEgo(s, occupied, find_path, params_.ego, vmax, amax, step);
    r.iterations += e.iterations;
    r.escalations += e.restarts;
    if (!e.paths.empty()) {
      r.guide.clear();
      for (const auto& path : e.paths) r.guide.insert(r.guide.end(), path.begin(), path.end());
    }
    s = e.spline;
    return e.status == optimize::OptimizerStatus::kSuccess;
  };
  // the initial trajectories EGO-Planner's replanning tries in turn: the current trajectory,
  // a straight one, then ones through a random point near the middle, farther out with each
  // failure (its replan FSM: planFromCurrentTraj, then polynomial and random polynomial
  // initializations)
  const double speed = params_.reference_speed * vmax;
  const Eigen::Vector3d along = end.position - start.position;
  const double length = along.norm();
  const Eigen::Vector3d horizontal = along.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d vertical = along.cross(horizontal).normalized();
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  int failures = 0;
  for (int attempt = 0; attempt < params_.max_attempts; ++attempt) {
    const bool from_initial = attempt == 0 && initial;
    const bool straight = (attempt == 0 && !initial) || (attempt == 1 && initial);
    std::vector<Eigen::Vector3d> poly{start.position, end.position};
    if (!from_initial && !straight && length > 0 && horizontal.allFinite()) {
      const double spread = -0.978 / (failures + 0.989) + 0.989;
      poly.insert(poly.begin() + 1, 0.5 * (start.position + end.position) +
                                        unit(rng_) * length * 0.8 * spread * horizontal +
                                        unit(rng_) * length * 0.4 * spread * vertical);
    }
    trajectory::UniformBspline spline =
        from_initial ? *initial : splineAlongPath(poly, speed, params_.knot_span, start, end);
    r.status = optimizeAndStretch(spline, start, end, params_, grid, frame, optimize, r);
    if (r.status == LocalPlanStatus::kSuccess) break;
    ++failures;
  }
  return finish();
}

}  // namespace quadsim::planner::manager
