#include "planner/optimize/esdf_optimizer.hpp"

#include <chrono>
#include <stdexcept>

#include "planner/optimize/lbfgs_restarts.hpp"

namespace quadsim::planner::optimize {

void validate(const EsdfOptimizerParams& p) {
  if (!(p.lambda_smoothness >= 0 && p.lambda_distance > 0 && p.lambda_feasibility >= 0))
    throw std::invalid_argument(
        "esdf: need lambda_smoothness >= 0, lambda_distance > 0 and "
        "lambda_feasibility >= 0");
  if (!(p.dist0 > 0)) throw std::invalid_argument("esdf: dist0 must be > 0");
  if (p.max_restarts < 0 || p.max_iterations < 1 || p.lbfgs_memory < 1)
    throw std::invalid_argument(
        "esdf: need max_restarts >= 0 and max_iterations, lbfgs_memory >= 1");
  if (!(p.gradient_tolerance > 0))
    throw std::invalid_argument("esdf: gradient_tolerance must be > 0");
}

double esdfFeasibilityCost(const ControlPoints& q, double ts, double vmax, double amax,
                           ControlPoints* gradient) {
  double cost = 0;
  const double inv2 = 1.0 / (ts * ts);
  // velocity control points: (v² - vmax²)² beyond the limit
  for (size_t i = 0; i + 1 < q.size(); ++i) {
    const Eigen::Vector3d v = (q[i + 1] - q[i]) / ts;
    for (int k = 0; k < 3; ++k) {
      const double excess = v[k] * v[k] - vmax * vmax;
      if (excess <= 0) continue;
      cost += excess * excess;
      if (gradient) {
        const double g = 4 * excess * v[k] / ts;
        (*gradient)[i + 1][k] += g;
        (*gradient)[i][k] -= g;
      }
    }
  }
  // acceleration control points: (a² - amax²)² beyond the limit
  for (size_t i = 0; i + 2 < q.size(); ++i) {
    const Eigen::Vector3d a = (q[i + 2] - 2 * q[i + 1] + q[i]) * inv2;
    for (int k = 0; k < 3; ++k) {
      const double excess = a[k] * a[k] - amax * amax;
      if (excess <= 0) continue;
      cost += excess * excess;
      if (gradient) {
        const double g = 4 * excess * a[k] * inv2;
        (*gradient)[i][k] += g;
        (*gradient)[i + 1][k] -= 2 * g;
        (*gradient)[i + 2][k] += g;
      }
    }
  }
  return cost;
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

namespace {

// J over the free control points, packed as a vector
struct EsdfObjective {
  const EsdfOptimizerParams& params;
  const DistanceFn& distance;
  ControlPoints q;
  double ts, vmax, amax;
  double lambda_distance;
  double js = 0, jd = 0, jf = 0;
  ControlPoints gs = {}, gd = {}, gf = {};

  int dims() const { return 3 * (static_cast<int>(q.size()) - 6); }
  void unpack(const Eigen::VectorXd& x) {
    for (int i = 3; i + 3 < static_cast<int>(q.size()); ++i) q[i] = x.segment<3>(3 * (i - 3));
  }
  Eigen::VectorXd pack() const {
    Eigen::VectorXd x(dims());
    for (int i = 3; i + 3 < static_cast<int>(q.size()); ++i) x.segment<3>(3 * (i - 3)) = q[i];
    return x;
  }
  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    unpack(x);
    gs.assign(q.size(), Eigen::Vector3d::Zero());
    gd.assign(q.size(), Eigen::Vector3d::Zero());
    gf.assign(q.size(), Eigen::Vector3d::Zero());
    js = controlJerkCost(q, &gs);
    jd = esdfDistanceCost(q, distance, params.dist0, &gd);
    jf = esdfFeasibilityCost(q, ts, vmax, amax, &gf);
    grad.resize(x.size());
    for (int i = 3; i + 3 < static_cast<int>(q.size()); ++i)
      grad.segment<3>(3 * (i - 3)) = params.lambda_smoothness * gs[i] + lambda_distance * gd[i] +
                                     params.lambda_feasibility * gf[i];
    return params.lambda_smoothness * js + lambda_distance * jd + params.lambda_feasibility * jf;
  }
};

}  // namespace

OptimizerResult optimizeEsdf(const trajectory::UniformBspline& initial, const DistanceFn& distance,
                             const OccupiedFn& occupied, const EsdfOptimizerParams& p, double vmax,
                             double amax, double step) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimizerResult result{OptimizerStatus::kSolverFailure, initial};
  EsdfObjective f{p,    distance, initial.controlPoints(), initial.knotSpan(),
                  vmax, amax,     p.lambda_distance};
  bool failed = false, clear = f.dims() <= 0 && !collides(f.q, occupied, step) &&
                               !curveBlocked(f.q, occupied, kCurveStep * step);
  LBFGSpp::LBFGSParam<double> param;
  param.m = p.lbfgs_memory;
  param.epsilon = p.gradient_tolerance;
  param.epsilon_rel = 0;
  param.max_iterations = p.max_iterations;
  // solve; restart with the distance weight doubled while the result collides
  for (int solve = 0; f.dims() > 0 && solve <= p.max_restarts; ++solve) {
    if (solve > 0) {
      ++result.escalations;
      f.lambda_distance *= 2;
    }
    Eigen::VectorXd x = f.pack();
    result.iterations += minimizeWithRestarts(f, x, param);
    Eigen::VectorXd g;
    f(x, g);  // leave the terms at the final point
    result.rounds = solve + 1;
    for (const auto& c : f.q) failed = failed || !c.allFinite();
    if (failed) break;
    clear = !collides(f.q, occupied, step) && !curveBlocked(f.q, occupied, kCurveStep * step);
    if (clear) break;
  }
  result.spline = trajectory::UniformBspline(f.q, f.ts);
  result.smoothness = f.js;
  result.collision = f.jd;
  result.feasibility = f.jf;
  result.status = failed  ? OptimizerStatus::kSolverFailure
                  : clear ? OptimizerStatus::kSuccess
                          : OptimizerStatus::kCollision;
  result.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace quadsim::planner::optimize
