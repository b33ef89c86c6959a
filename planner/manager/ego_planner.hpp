#pragma once
// The EGO-Planner baseline ("ego") of the paper's Tables I-II: no global front-end search and no
// distance field. The initial trajectory is optimized by optimize::optimizeEgo(): A* on the
// inflated grid around each colliding segment gives its control points {p, v} guide pairs
// (rebound), L-BFGS on EGO's smoothness, collision and feasibility terms with EGO's weights,
// restarts that double the collision weight; when the result is beyond the limits, it is flown
// slower (time stretching, optimize::rescaleTime()) and optimized again where that collides.
// A failed plan is tried again from other initial trajectories, as EGO-Planner's replanning does.

#include <random>

#include "planner/manager/planner.hpp"
#include "planner/search/astar.hpp"

namespace quadsim::planner::manager {

/// EGO-Planner as a local planner. It tries, in turn and at most max_attempts times, the
/// initial trajectories of EGO-Planner's replanning: `initial` (the trajectory it flies), a
/// straight line from start to end at reference_speed, then lines through a random point near
/// the middle, spread farther with each failure (horizontally up to 0.4, vertically up to 0.2 of
/// the distance; EGO's random polynomial initialization, from a seeded generator).
/// frontend_ms is the A* time, optimizer_ms the rest.
class EgoPlanner final : public Planner {
 public:
  /// Throws std::invalid_argument for out-of-range parameters (LocalPlannerParams::ego and the
  /// shared ones).
  explicit EgoPlanner(const LocalPlannerParams& params = {});
  std::string name() const override { return "ego"; }
  LocalPlanResult plan(const search::Grid3& grid, const GridFrame& frame,
                       const trajectory::BoundaryState& start, const trajectory::BoundaryState& end,
                       const std::optional<trajectory::UniformBspline>& initial) override;

 private:
  LocalPlannerParams params_;
  search::AStar astar_;
  std::mt19937_64 rng_{1};  // the random initializations: same plans in the same order, same result
};

}  // namespace quadsim::planner::manager
