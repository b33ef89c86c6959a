#pragma once
// One local plan, front end + back end (Alg. 1, Fig. 3 of the paper): M-JPS finds the guide
// path, the B-spline optimizer takes the initial trajectory out of the obstacles along it, the
// feasibility check and time reallocation bring it within the limits, and a back-end failure
// is fed back to M-JPS (λ raised, the segment re-partitioned) before the next attempt.

#include <optional>
#include <string>
#include <vector>

#include "planner/optimize/bspline_optimizer.hpp"
#include "planner/search/mjps.hpp"
#include "planner/trajectory/uniform_bspline.hpp"

namespace quadsim::planner::manager {

/// Where a search grid sits in the world: voxel (0, 0, 0) spans [origin, origin + resolution).
struct GridFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< m
  double resolution = 0.1;                           ///< m per voxel, > 0

  search::Index toIndex(const Eigen::Vector3d& p) const;
  Eigen::Vector3d centre(const search::Index& i) const;
};

/// Parameters of the local planner. The optimizer's max_velocity / max_acceleration are the
/// limits of the whole plan.
struct LocalPlannerParams {
  search::MJpsParams frontend;
  search::SearchParams search;
  optimize::OptimizerParams optimizer;
  double knot_span = 0.2;         ///< s, t_s of trajectories fitted to a guide path, > 0
  double reference_speed = 0.75;  ///< fraction of max_velocity for fitted guesses, (0, 1];
                                  ///< each attempt after the second 0.7 times slower
  int max_attempts = 4;           ///< back-end attempts, each after the first with λ raised
  /// time reallocations per attempt. Each first tries optimize::rescaleTime(): the optimized
  /// trajectory flown slower, its interior control points kept. That is the result when it is
  /// collision-free, within the limits, and its shape moved by at most reallocation_tolerance
  /// (optimize::shapeChange(); only the first and last three knot spans can move, not at all
  /// between states at rest). Otherwise the spline is refitted through its knots
  /// (optimize::reallocateTime()) and optimized again
  int max_reallocations = 3;
  /// m, >= 0. The shape change a reallocation may make without a re-optimization (plus 1 nm
  /// for rounding). 0: only rescales that keep the shape exactly, between states at rest (a
  /// plan from hover to hover); flights, whose ends move, re-optimize as before session 11. In
  /// forest sweeps 0.02 m, or any change, let more trajectories pass close to pillars
  /// (README.md)
  double reallocation_tolerance = 0.0;
};

enum class LocalPlanStatus {
  kSuccess,
  kStartOccupied,  ///< the start is inside the inflated map
  kGoalOccupied,   ///< the goal is inside the inflated map
  kNoPath,         ///< the front end found no path (or ran out of budget)
  kCollision,      ///< every attempt left the trajectory in collision
  kInfeasible,     ///< collision-free, but not within the limits after reallocation
};
const char* toString(LocalPlanStatus s);

/// Outcome of one plan, with the statistics of Table I.
struct LocalPlanResult {
  LocalPlanStatus status = LocalPlanStatus::kNoPath;
  std::optional<trajectory::UniformBspline> spline;  ///< on success; on kCollision / kInfeasible
                                                     ///< the last attempt's (not to be flown)
  std::vector<Eigen::Vector3d> guide;                ///< the last front-end path, m
  int attempts = 0;                                  ///< back-end attempts made
  int reallocations = 0;                             ///< time reallocations made
  int reoptimizations = 0;  ///< of those, the ones followed by a re-optimization
  int iterations = 0;       ///< solver iterations, all attempts
  int escalations = 0;      ///< times the optimizer raised λ2 (OptimizerResult), all attempts
  double lambda = 0;        ///< λ of the last front-end search
  double frontend_ms = 0, optimizer_ms = 0, total_ms = 0;
  /// the last optimization (terms, status); its spline is `spline` before the time
  /// reallocations that followed it without a re-optimization
  std::optional<optimize::OptimizerResult> last;
};

/// The front end and back end of one vehicle. Keeps its M-JPS (and with it the obstacle and
/// jump point tables) across plans on the same grid: tell it about map changes with
/// frontend().mapChanged(). Not thread-safe.
class LocalPlanner {
 public:
  /// Throws std::invalid_argument for out-of-range parameters.
  explicit LocalPlanner(const LocalPlannerParams& params = {});

  /// Plans from `start` to `end` (both states held exactly) on the inflated grid. `initial` is
  /// the trajectory to optimize on the first attempt (for example the colliding part of the
  /// global trajectory, or a straight line); without it, and on later attempts, the initial
  /// trajectory is fitted to the front-end path at reference_speed.
  LocalPlanResult plan(const search::Grid3& grid, const GridFrame& frame,
                       const trajectory::BoundaryState& start, const trajectory::BoundaryState& end,
                       const std::optional<trajectory::UniformBspline>& initial = std::nullopt);

  search::MJps& frontend() { return mjps_; }
  const LocalPlannerParams& params() const { return params_; }

 private:
  double guessSpeed(int attempt) const;  // fraction of max_velocity of a fitted guess

  LocalPlannerParams params_;
  search::MJps mjps_;
};

/// A spline through `path` (polyline, m) at `speed` m/s with knot span `knot_span`, from state
/// `start` to state `end`: the path resampled by arc length, then fitBspline().
trajectory::UniformBspline splineAlongPath(const std::vector<Eigen::Vector3d>& path, double speed,
                                           double knot_span, const trajectory::BoundaryState& start,
                                           const trajectory::BoundaryState& end);

}  // namespace quadsim::planner::manager
