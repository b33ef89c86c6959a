#include "planner/manager/esdf_planner.hpp"

#include <chrono>
#include <cmath>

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
  // the caller's field holds the map alone; what the plan's grid blocks beyond it (the
  // manager's unknown space near the vehicle) gets a field of its own, over a box round it
  const bool near = shared_ && buildNearField(grid, frame, field);

  // optimization on the field(s), then time stretching
  const optimize::DistanceFn distance = [&](const Eigen::Vector3d& p, Eigen::Vector3d* g) {
    double d = map::Esdf::kFar;
    if (clip && !known.contains(p)) {
      if (g) g->setZero();
    } else {
      d = field.distance(p, g);
    }
    if (near && near_box_.contains(p)) {
      Eigen::Vector3d gn;
      const double dn = near_.distance(p, g ? &gn : nullptr);
      if (dn < d) {
        d = dn;
        if (g) *g = gn;
      }
    }
    return d;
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

bool EsdfPlanner::buildNearField(const search::Grid3& grid, const GridFrame& frame,
                                 const map::Esdf& field) {
  // the blocked voxels of the grid that are free in the field (voxels outside the field have no
  // distance cost anyway): their bounding box. Grid and field lie on the map's voxels, so a grid
  // voxel is a field voxel at a whole offset (else the field voxel holding its centre)
  const double res = frame.resolution;
  const search::Index size = grid.size();
  const Eigen::Vector3d shift = (frame.origin - field.origin()) / field.resolution();
  const bool aligned = field.resolution() == res &&
                       (shift - shift.array().round().matrix()).cwiseAbs().maxCoeff() < 1e-6;
  const search::Index offset = shift.array().round().matrix().cast<int>();
  const auto fieldVoxel = [&](const search::Index& i) -> search::Index {
    if (aligned) return i + offset;
    const Eigen::Vector3d f = (frame.centre(i) - field.origin()) / field.resolution();
    return f.array().floor().matrix().cast<int>();
  };
  search::Index lo = size, hi = search::Index::Constant(-1);
  const std::uint8_t* cells = grid.data();
  long k = 0;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x, ++k) {
        if (!cells[k]) continue;
        const search::Index i(x, y, z), f = fieldVoxel(i);
        if ((f.array() < 0).any() || (f.array() >= field.size().array()).any() ||
            field.voxelDistance(f) <= 0)
          continue;
        lo = lo.cwiseMin(i);
        hi = hi.cwiseMax(i);
      }
  if ((hi.array() < lo.array()).any()) return false;
  // grown by the clearance the cost looks for, and a voxel for the interpolation
  const int grow = static_cast<int>(std::ceil(params_.esdf.dist0 / res)) + 2;
  lo = (lo - search::Index::Constant(grow)).cwiseMax(search::Index::Zero());
  hi = (hi + search::Index::Constant(grow)).cwiseMin(size - search::Index::Ones());
  const search::Index n = hi - lo + search::Index::Ones();
  near_cells_.resize(static_cast<size_t>(n.prod()));
  size_t j = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        near_cells_[j++] = grid.blocked(search::Index(x, y, z)) ? 1 : 0;
  const Eigen::Vector3d origin = frame.origin + lo.cast<double>() * res;
  near_.build(near_cells_.data(), n, origin, res);
  // queried only between the outermost voxel centres, where its values are its own
  near_box_ =
      Eigen::AlignedBox3d(origin + Eigen::Vector3d::Constant(0.5 * res),
                          origin + (n.cast<double>() - Eigen::Vector3d::Constant(0.5)) * res);
  return true;
}

}  // namespace quadsim::planner::manager
