#include "planner/optimize/esdf_optimizer.hpp"

#include <chrono>
#include <stdexcept>

#include "planner/optimize/baseline_solver.hpp"

namespace quadsim::planner::optimize {

void describeFields(EsdfOptimizerParams& p, FieldList& f) {
  f.number("lambda_smoothness", p.lambda_smoothness, 0, 1e9,
           "eni/ei: weight of the raw-jerk smoothness");
  f.number("lambda_distance", p.lambda_distance, 1e-9, 1e9,
           "eni/ei: weight of the ESDF distance penalty (doubled per restart)");
  f.number("lambda_feasibility", p.lambda_feasibility, 0, 1e9,
           "eni/ei: weight of the feasibility penalty");
  f.number("dist0_m", p.dist0, 1e-3, 2, "eni/ei: m of clearance beyond the inflated map");
  f.integer("max_restarts", p.max_restarts, 0, 20,
            "eni/ei: restarts with the distance weight doubled");
  f.integer("max_iterations", p.max_iterations, 1, 100000, "eni/ei: L-BFGS iterations per solve");
  f.integer("lbfgs_memory", p.lbfgs_memory, 1, 100, "eni/ei: L-BFGS corrections kept");
  f.number("gradient_tolerance", p.gradient_tolerance, 1e-12, 1e6,
           "eni/ei: a solve stops when |grad J| (max norm) is below this");
}

void validate(const EsdfOptimizerParams& p) { checkFields(p, "esdf"); }

double esdfFeasibilityCost(const ControlPoints& q, double ts, double vmax, double amax,
                           ControlPoints* gradient) {
  // (x² - limit²)² beyond the limit
  const auto beyond = [](double limit) {
    return [limit](double x, double* derivative) {
      const double excess = x * x - limit * limit;
      if (excess <= 0) {
        *derivative = 0;
        return 0.0;
      }
      *derivative = 4 * excess * x;
      return excess * excess;
    };
  };
  return axisLimitCost(q, ts, beyond(vmax), beyond(amax), gradient);
}

double esdfDistanceCost(const ControlPoints& q, const DistanceFn& distance, double dist0,
                        ControlPoints* gradient) {
  double cost = 0;
  // (d - dist0)² below the clearance at point p, its gradient spread by `weights` over the
  // control points from `first`
  const auto penalize = [&](const Eigen::Vector3d& p, size_t first, const double* weights,
                            int count) {
    Eigen::Vector3d g;
    const double d = distance(p, gradient ? &g : nullptr);
    if (d >= dist0) return;
    cost += (d - dist0) * (d - dist0);
    if (!gradient) return;
    for (int k = 0; k < count; ++k)
      if (first + k >= 3 && first + k + 3 < q.size())
        (*gradient)[first + k] += weights[k] * 2 * (d - dist0) * g;
  };
  const double one = 1.0;
  for (size_t i = 3; i + 3 < q.size(); ++i) penalize(q[i], i, &one, 1);
  // the middle of each knot span, where the curve is (Q_s + 23 Q_{s+1} + 23 Q_{s+2} + Q_{s+3}) /
  // 48: control points on either side of an obstacle leave it unguarded otherwise
  const double mid[4] = {1.0 / 48, 23.0 / 48, 23.0 / 48, 1.0 / 48};
  for (size_t s = 0; s + 3 < q.size(); ++s) {
    const Eigen::Vector3d p =
        mid[0] * q[s] + mid[1] * q[s + 1] + mid[2] * q[s + 2] + mid[3] * q[s + 3];
    penalize(p, s, mid, 4);
  }
  return cost;
}

OptimizerResult optimizeEsdf(const trajectory::UniformBspline& initial, const DistanceFn& distance,
                             const OccupiedFn& occupied, const EsdfOptimizerParams& p, double vmax,
                             double amax, double step) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimizerResult result{OptimizerStatus::kSolverFailure, initial};
  FreePointObjective f{
      initial.controlPoints(),
      {[](const ControlPoints& q, ControlPoints* g) { return controlJerkCost(q, g); },
       [&](const ControlPoints& q, ControlPoints* g) {
         return esdfDistanceCost(q, distance, p.dist0, g);
       },
       [&](const ControlPoints& q, ControlPoints* g) {
         return esdfFeasibilityCost(q, initial.knotSpan(), vmax, amax, g);
       }},
      {p.lambda_smoothness, p.lambda_distance, p.lambda_feasibility}};
  bool failed = false, clear = f.dims() <= 0 && !baselineCollides(f.q, occupied, step);
  const LBFGSpp::LBFGSParam<double> param =
      lbfgsParam(p.lbfgs_memory, p.gradient_tolerance, p.max_iterations);
  // solve; restart with the distance weight doubled while the result collides
  for (int solve = 0; f.dims() > 0 && solve <= p.max_restarts; ++solve) {
    if (solve > 0) {
      ++result.escalations;
      f.weights[1] *= 2;
    }
    Eigen::VectorXd x = f.pack();
    result.iterations += minimizeWithRestarts(f, x, param);
    Eigen::VectorXd g;
    f(x, g);  // leave the terms at the final point
    result.rounds = solve + 1;
    for (const auto& c : f.q) failed = failed || !c.allFinite();
    if (failed) break;
    clear = !baselineCollides(f.q, occupied, step);
    if (clear) break;
  }
  result.spline = trajectory::UniformBspline(f.q, initial.knotSpan());
  result.smoothness = f.values[0];
  result.collision = f.values[1];
  result.feasibility = f.values[2];
  result.status = failed  ? OptimizerStatus::kSolverFailure
                  : clear ? OptimizerStatus::kSuccess
                          : OptimizerStatus::kCollision;
  result.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace quadsim::planner::optimize
