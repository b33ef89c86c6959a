#include "planner/optimize/ego_optimizer.hpp"

#include <cmath>
#include <stdexcept>

#include "planner/optimize/baseline_solver.hpp"

namespace quadsim::planner::optimize {

void describeFields(EgoParams& p, FieldList& f) {
  f.number("lambda_smoothness", p.lambda_smoothness, 0, 1e9,
           "ego: weight of the raw-jerk smoothness");
  f.number("lambda_collision", p.lambda_collision, 1e-9, 1e9,
           "ego: weight of the clearance penalty (doubled per restart)");
  f.number("lambda_feasibility", p.lambda_feasibility, 0, 1e9,
           "ego: weight of the feasibility penalty");
  f.number("dist0_m", p.dist0, 1e-3, 2, "ego: m of clearance beyond the inflated map");
  f.integer("max_restarts", p.max_restarts, 0, 20,
            "ego: restarts with the collision weight doubled");
  f.integer("max_rebounds", p.max_rebounds, 0, 200, "ego: solves again after new collisions");
  f.integer("max_iterations", p.max_iterations, 1, 100000, "ego: L-BFGS iterations per solve");
  f.integer("lbfgs_memory", p.lbfgs_memory, 1, 100, "ego: L-BFGS corrections kept");
  f.number("gradient_tolerance", p.gradient_tolerance, 1e-12, 1e6,
           "ego: a solve stops when |grad J| (max norm) is below this");
}

void validate(const EgoParams& p) { checkFields(p, "ego"); }

double egoFeasibilityCost(const ControlPoints& q, double ts, double vmax, double amax,
                          ControlPoints* gradient) {
  // (|x| - limit)² beyond the limit, times 1 / t_s² for velocities (EGO's scaling)
  const auto beyond = [](double limit, double scale) {
    return [limit, scale](double x, double* derivative) {
      const double excess = std::abs(x) - limit;
      if (excess <= 0) {
        *derivative = 0;
        return 0.0;
      }
      *derivative = 2 * excess * (x < 0 ? -1.0 : 1.0) * scale;
      return excess * excess * scale;
    };
  };
  return axisLimitCost(q, ts, beyond(vmax, 1.0 / (ts * ts)), beyond(amax, 1.0), gradient);
}

namespace {

// runs of set witnesses among the free control points [3, N - 3)
std::vector<std::pair<int, int>> runsOf(const std::vector<std::optional<CollisionWitness>>& w) {
  std::vector<std::pair<int, int>> runs;
  const int n = static_cast<int>(w.size());
  for (int i = 3; i < n - 3; ++i) {
    if (!w[i]) continue;
    int j = i;
    while (j + 1 < n - 3 && w[j + 1]) ++j;
    runs.emplace_back(i, j);
    i = j;
  }
  return runs;
}

}  // namespace

EgoResult optimizeEgo(const trajectory::UniformBspline& initial, const OccupiedFn& occupied,
                      const PathFinder& find_path, const EgoParams& p, double vmax, double amax,
                      double step) {
  EgoResult result{OptimizerStatus::kSolverFailure, initial, 0, 0, 0, {}, 0, 0, 0};
  std::vector<std::vector<GuidePair>> pairs(initial.controlPoints().size());
  FreePointObjective f{
      initial.controlPoints(),
      {[](const ControlPoints& q, ControlPoints* g) { return controlJerkCost(q, g); },
       [&](const ControlPoints& q, ControlPoints* g) {
         return collisionCost(q, pairs, p.dist0, g);
       },
       [&](const ControlPoints& q, ControlPoints* g) {
         return egoFeasibilityCost(q, initial.knotSpan(), vmax, amax, g);
       }},
      {p.lambda_smoothness, p.lambda_collision, p.lambda_feasibility}};
  if (f.dims() <= 0) {
    result.status = baselineCollides(f.q, occupied, step) ? OptimizerStatus::kCollision
                                                          : OptimizerStatus::kSuccess;
    return result;
  }
  // rebound: A* from the control point before each colliding segment to the one after it, and
  // {p, v} pairs for the segment's points that have none seeing their collision yet. The
  // segments are the runs of control points answering for a collision (collisionWitnesses():
  // the point itself, or the curve near it, as EGO samples the control polygon)
  const auto rebound = [&](int& added) {
    added = 0;
    const auto witnesses = collisionWitnesses(f.q, occupied, step);
    const int n = static_cast<int>(f.q.size());
    for (const auto& [first, last] : runsOf(witnesses)) {
      const std::vector<Eigen::Vector3d> path =
          find_path(f.q[std::max(0, first - 1)], f.q[std::min(n - 1, last + 1)]);
      if (path.empty()) return false;
      result.paths.push_back(path);
      added += updateGuidePairs(f.q, witnesses, path, occupied, step, pairs, first, last + 1);
    }
    return true;
  };

  const LBFGSpp::LBFGSParam<double> param =
      lbfgsParam(p.lbfgs_memory, p.gradient_tolerance, p.max_iterations);
  bool failed = false, clear = false;
  int added = 0;
  if (!rebound(added)) {
    result.status = OptimizerStatus::kCollision;
    return result;
  }
  for (;;) {
    Eigen::VectorXd x = f.pack();
    result.iterations += minimizeWithRestarts(f, x, param);
    f.unpack(x);
    Eigen::VectorXd g;
    f(x, g);  // leave the terms at the final point
    for (const auto& c : f.q) failed = failed || !c.allFinite();
    if (failed) break;
    // new collisions since the last pairs: rebound and solve again
    if (!rebound(added)) break;
    if (added > 0 && result.rebounds < p.max_rebounds) {
      ++result.rebounds;
      continue;
    }
    clear = !baselineCollides(f.q, occupied, step);
    if (clear || result.restarts >= p.max_restarts) break;
    // still in collision with nothing new to guide: restart with the collision weight doubled
    ++result.restarts;
    f.weights[1] *= 2;
  }
  result.spline = trajectory::UniformBspline(f.q, initial.knotSpan());
  result.smoothness = f.values[0];
  result.collision = f.values[1];
  result.feasibility = f.values[2];
  result.status = failed  ? OptimizerStatus::kSolverFailure
                  : clear ? OptimizerStatus::kSuccess
                          : OptimizerStatus::kCollision;
  return result;
}

}  // namespace quadsim::planner::optimize
