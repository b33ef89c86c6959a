#include "planner/manager/esdf_planner.hpp"

#include <chrono>

#include "planner/manager/planner_tools.hpp"

namespace quadsim::planner::manager {

EsdfPlanner::EsdfPlanner(EsdfInit init, const LocalPlannerParams& p) : init_(init), params_(p) {
  validateShared(p, "esdf");
}

LocalPlanResult EsdfPlanner::plan(const search::Grid3& grid, const GridFrame& frame,
                                  const trajectory::BoundaryState& start,
                                  const trajectory::BoundaryState& end,
                                  const std::optional<trajectory::UniformBspline>& initial) {
  using Clock = std::chrono::steady_clock;
  const auto ms = [](Clock::time_point a) {
    return std::chrono::duration<double, std::milli>(Clock::now() - a).count();
  };
  const auto t0 = Clock::now();
  LocalPlanResult r;
  const auto finish = [&] {
    r.total_ms = ms(t0);
    r.optimizer_ms = r.total_ms - r.frontend_ms - r.esdf_ms;
    return r;
  };
  if (const auto blocked = endsBlocked(grid, frame, start, end)) {
    r.status = *blocked;
    return finish();
  }
  const double vmax = params_.optimizer.max_velocity, amax = params_.optimizer.max_acceleration;
  const double step = params_.optimizer.guide_step;
  const double speed = params_.reference_speed * vmax;

  // the initial trajectory
  std::optional<trajectory::UniformBspline> spline;
  if (init_ == EsdfInit::kCollisionFree) {
    r.guide =
        gridPath(astar_, grid, frame, start.position, end.position, params_.search, &r.frontend_ms);
    if (r.guide.empty()) {
      r.status = LocalPlanStatus::kNoPath;
      return finish();
    }
    spline = splineAlongPath(r.guide, speed, params_.knot_span, start, end);
  } else {
    spline = initial ? *initial
                     : splineAlongPath({start.position, end.position}, speed, params_.knot_span,
                                       start, end);
  }

  // the distance field: the caller's, or one over the plan's grid (after the initialization: a
  // plan without a path needs none)
  if (!shared_) {
    const auto te = Clock::now();
    esdf_.build(grid.data(), grid.size(), frame.origin, frame.resolution);
    r.esdf_ms = ms(te);
  }
  const map::Esdf& field = esdf();
  // beyond the caller's field nothing is known: no distance cost there (Fast-Planner's local
  // range). A field over the plan's grid extends its border outward (map::Esdf::distance()),
  // where the grid counts as blocked anyway
  const bool clip = static_cast<bool>(shared_);
  const Eigen::AlignedBox3d known(
      field.origin(), field.origin() + field.size().cast<double>() * field.resolution());

  // optimization on the field, then time stretching
  const optimize::DistanceFn distance = [&field, &known, clip](const Eigen::Vector3d& p,
                                                               Eigen::Vector3d* g) {
    if (clip && !known.contains(p)) {
      if (g) g->setZero();
      return map::Esdf::kFar;
    }
    return field.distance(p, g);
  };
  const optimize::OccupiedFn occupied = occupiedOn(grid, frame);
  const auto optimize = [&](trajectory::UniformBspline& s) {
    ++r.attempts;
    const optimize::OptimizerResult o =
        optimize::optimizeEsdf(s, distance, occupied, params_.esdf, vmax, amax, step);
    r.iterations += o.iterations;
    r.escalations += o.escalations;
    s = o.spline;
    return o.status == optimize::OptimizerStatus::kSuccess;
  };
  r.status = optimizeAndStretch(*spline, start, end, params_, grid, frame, optimize, r);
  return finish();
}

}  // namespace quadsim::planner::manager
