#include "planner/manager/mjps_planner.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "planner/manager/planner_tools.hpp"
#include "planner/optimize/time_reallocation.hpp"
#include "planner/search/path_postprocess.hpp"

namespace quadsim::planner::manager {

using search::Index;

namespace {
// the stretch of a time reallocation beyond what checkFeasibility() asks: rescaleTime() scales
// the interior velocity control points by exactly 1 / stretch, so this only keeps rounding from
// leaving one a hair above the limit
constexpr double kStretchMargin = 1.001;
// m: a rescale between states at rest keeps the shape exactly; evaluating the two curves at the
// same fractions of different durations differs by rounding only
constexpr double kShapeRounding = 1e-9;

}  // namespace

MJpsPlanner::MJpsPlanner(const LocalPlannerParams& p) : params_(p), mjps_(p.frontend) {
  validateShared(p, "local planner");
}

double MJpsPlanner::guessSpeed(int attempt) const {
  // later attempts slow down: more time to get round what the faster guess could not
  const int slower = std::max(0, attempt - 1);
  return std::max(0.25, params_.reference_speed * std::pow(0.7, slower));
}

LocalPlanResult MJpsPlanner::plan(const search::Grid3& grid, const GridFrame& frame,
                                  const trajectory::BoundaryState& start,
                                  const trajectory::BoundaryState& end,
                                  const std::optional<trajectory::UniformBspline>& initial) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const auto ms = [](Clock::time_point a) {
    return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
  };
  LocalPlanResult r;
  const long runs_before = mjps_.jps().runsComputed();
  const Index s = frame.toIndex(start.position), g = frame.toIndex(end.position);
  const optimize::OccupiedFn occupied = [&](const Eigen::Vector3d& p) {
    return grid.blocked(frame.toIndex(p));
  };
  const optimize::OptimizerParams& op = params_.optimizer;
  const double vmax = op.max_velocity, amax = op.max_acceleration;
  // every problem starts from the configured λ; each failed attempt raises it (feedback)
  mjps_.resetLambda();
  // the straight segment between the ends is free: that segment is the guide every search
  // would give (the line-of-sight shortcut of any path between them keeps its two ends only),
  // so no search runs, on any attempt
  auto tf = Clock::now();
  const bool straight = search::lineOfSight(grid, s, g);
  r.frontend_ms += ms(tf);
  for (int attempt = 0; attempt < params_.max_attempts; ++attempt) {
    // front end: the first search with the current λ, later ones fed back a raised λ
    tf = Clock::now();
    if (attempt > 0) mjps_.raiseLambda();
    if (straight) {
      r.lambda = mjps_.lambda();
      r.guide = {start.position, end.position};
    } else {
      const search::SearchResult sr = mjps_.search(grid, s, g, params_.search);
      r.lambda = mjps_.lastLambdaUsed();
      if (sr.status != search::SearchStatus::kFound) {
        r.frontend_ms += ms(tf);
        r.status =
            sr.status == search::SearchStatus::kStartOccupied  ? LocalPlanStatus::kStartOccupied
            : sr.status == search::SearchStatus::kGoalOccupied ? LocalPlanStatus::kGoalOccupied
                                                               : LocalPlanStatus::kNoPath;
        break;
      }
      r.guide.clear();
      for (const Index& i : search::shortcutPath(grid, sr.path)) r.guide.push_back(frame.centre(i));
      r.guide.front() = start.position;
      r.guide.back() = end.position;
    }
    r.frontend_ms += ms(tf);

    // back end: optimize, then reallocate time and re-optimize while beyond the limits
    auto tb = Clock::now();
    ++r.attempts;
    trajectory::UniformBspline spline =
        attempt == 0 && initial
            ? *initial
            : splineAlongPath(r.guide, guessSpeed(attempt) * vmax, params_.knot_span, start, end);
    optimize::OptimizerResult o = optimize::optimizeBspline(spline, r.guide, occupied, op);
    r.iterations += o.iterations;
    r.escalations += o.escalations;
    trajectory::UniformBspline result = o.spline;
    optimize::FeasibilityCheck check = optimize::checkFeasibility(result, vmax, amax);
    for (int k = 0; k < params_.max_reallocations &&
                    o.status == optimize::OptimizerStatus::kSuccess && !check.feasible;
         ++k) {
      // time reallocation: the optimized curve flown slower (its interior kept, its ends solved
      // again for the boundary states), taken as it is when its shape moved by at most the
      // tolerance and it is collision-free and within the limits; otherwise refitted through
      // its knots and optimized again
      ++r.reallocations;
      const trajectory::UniformBspline slower =
          optimize::rescaleTime(result, check.stretch * kStretchMargin, start, end);
      const optimize::FeasibilityCheck slower_check =
          optimize::checkFeasibility(slower, vmax, amax);
      if (slower_check.feasible &&
          optimize::shapeChange(result, slower) <=
              params_.reallocation_tolerance + kShapeRounding &&
          !optimize::collides(slower.controlPoints(), occupied, op.guide_step)) {
        result = slower;
        check = slower_check;
        break;
      }
      ++r.reoptimizations;
      spline = optimize::reallocateTime(result, check.stretch * 1.02, start, end);
      o = optimize::optimizeBspline(spline, r.guide, occupied, op);
      r.iterations += o.iterations;
      r.escalations += o.escalations;
      result = o.spline;
      check = optimize::checkFeasibility(result, vmax, amax);
    }
    r.optimizer_ms += ms(tb);
    r.last = o;
    r.spline = result;
    if (o.status == optimize::OptimizerStatus::kSuccess) {
      r.status = check.feasible ? LocalPlanStatus::kSuccess : LocalPlanStatus::kInfeasible;
      if (check.feasible) break;
    } else {
      r.status = LocalPlanStatus::kCollision;
    }
  }
  r.runs_computed = mjps_.jps().runsComputed() - runs_before;
  r.total_ms = ms(t0);
  return r;
}

}  // namespace quadsim::planner::manager
