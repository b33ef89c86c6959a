#pragma once
// Building blocks shared by the local planners (and free to use in one's own): the initial
// trajectories, a grid path as a polyline, the success test, and the baselines' time stretching.

#include <functional>
#include <optional>
#include <vector>

#include "planner/manager/planner.hpp"
#include "planner/search/astar.hpp"

namespace quadsim::planner::manager {

/// Checks every field of `params` against its declared range (describeFields) and the velocity
/// and acceleration limits > 0; throws InputError naming `who` and the field otherwise.
void validateShared(const LocalPlannerParams& params, const std::string& who);

/// A spline through `path` (polyline, m) at `speed` m/s with knot span `knot_span`, from state
/// `start` to state `end`: the path resampled by arc length, then fitBspline().
trajectory::UniformBspline splineAlongPath(const std::vector<Eigen::Vector3d>& path, double speed,
                                           double knot_span, const trajectory::BoundaryState& start,
                                           const trajectory::BoundaryState& end);

/// Occupancy at a point (m) as `grid` in `frame` holds it (outside the grid: blocked).
optimize::OccupiedFn occupiedOn(const search::Grid3& grid, const GridFrame& frame);

/// kStartOccupied / kGoalOccupied when the start's or the end's voxel is blocked on `grid`.
std::optional<LocalPlanStatus> endsBlocked(const search::Grid3& grid, const GridFrame& frame,
                                           const trajectory::BoundaryState& start,
                                           const trajectory::BoundaryState& end);

/// The A* path from a's voxel to b's on `grid`, shortcut by line of sight
/// (search::shortcutPath()), as voxel centres with the first and last replaced by a and b;
/// empty when there is none. Adds the search's wall time to `*ms` when not null.
std::vector<Eigen::Vector3d> gridPath(search::AStar& astar, const search::Grid3& grid,
                                      const GridFrame& frame, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const search::SearchParams& params,
                                      double* ms);

/// Whether `spline` is collision-free on `grid` by the baselines' success test: no collision
/// witness (optimize::collides()) and the curve sampled at most `step` m apart clear
/// (optimize::curveBlocked()).
bool splineClear(const trajectory::UniformBspline& spline, const search::Grid3& grid,
                 const GridFrame& frame, double step);

/// The baselines' time stretching: while `spline` is beyond the limits of `params.optimizer`
/// (optimize::checkFeasibility()), at most params.max_reallocations times, it is flown slower
/// (optimize::rescaleTime() by the check's stretch plus 0.1 %), and where the slower one is not
/// `clear`, `reoptimize` optimizes it again in place (false: that failed, stop). Counts
/// r.reallocations and r.reoptimizations. Returns whether `spline` ends within the limits.
bool stretchUntilFeasible(trajectory::UniformBspline& spline,
                          const trajectory::BoundaryState& start,
                          const trajectory::BoundaryState& end, const LocalPlannerParams& params,
                          const std::function<bool(const trajectory::UniformBspline&)>& clear,
                          const std::function<bool(trajectory::UniformBspline&)>& reoptimize,
                          LocalPlanResult& r);

/// The baselines' back end after their initialization: `optimize` the spline in place (false:
/// it still collides); when clear, stretchUntilFeasible() with `optimize` for the
/// re-optimizations (splineClear() at params.optimizer.guide_step). Sets r.spline; returns
/// kSuccess, kInfeasible or kCollision.
LocalPlanStatus optimizeAndStretch(trajectory::UniformBspline& spline,
                                   const trajectory::BoundaryState& start,
                                   const trajectory::BoundaryState& end,
                                   const LocalPlannerParams& params, const search::Grid3& grid,
                                   const GridFrame& frame,
                                   const std::function<bool(trajectory::UniformBspline&)>& optimize,
                                   LocalPlanResult& r);

}  // namespace quadsim::planner::manager
