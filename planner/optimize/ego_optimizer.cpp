#include "planner/optimize/ego_optimizer.hpp"

#include <cmath>
#include <stdexcept>

#include "planner/optimize/lbfgs_restarts.hpp"

namespace quadsim::planner::optimize {

void validate(const EgoParams& p) {
  if (!(p.lambda_smoothness >= 0 && p.lambda_collision > 0 && p.lambda_feasibility >= 0))
    throw std::invalid_argument(
        "ego: need lambda_smoothness >= 0, lambda_collision > 0 and "
        "lambda_feasibility >= 0");
  if (!(p.dist0 > 0)) throw std::invalid_argument("ego: dist0 must be > 0");
  if (p.max_restarts < 0 || p.max_rebounds < 0 || p.max_iterations < 1 || p.lbfgs_memory < 1)
    throw std::invalid_argument(
        "ego: need max_restarts, max_rebounds >= 0 and max_iterations, lbfgs_memory >= 1");
  if (!(p.gradient_tolerance > 0))
    throw std::invalid_argument("ego: gradient_tolerance must be > 0");
}

double egoFeasibilityCost(const ControlPoints& q, double ts, double vmax, double amax,
                          ControlPoints* gradient) {
  double cost = 0;
  const double inv2 = 1.0 / (ts * ts);
  // velocity control points: (|v| - vmax)² / t_s² beyond the limit
  for (size_t i = 0; i + 1 < q.size(); ++i) {
    const Eigen::Vector3d v = (q[i + 1] - q[i]) / ts;
    for (int k = 0; k < 3; ++k) {
      const double excess = std::abs(v[k]) - vmax;
      if (excess <= 0) continue;
      cost += excess * excess * inv2;
      if (gradient) {
        const double g = 2 * excess * (v[k] < 0 ? -1.0 : 1.0) * inv2 / ts;
        (*gradient)[i + 1][k] += g;
        (*gradient)[i][k] -= g;
      }
    }
  }
  // acceleration control points: (|a| - amax)² beyond the limit
  for (size_t i = 0; i + 2 < q.size(); ++i) {
    const Eigen::Vector3d a = (q[i + 2] - 2 * q[i + 1] + q[i]) * inv2;
    for (int k = 0; k < 3; ++k) {
      const double excess = std::abs(a[k]) - amax;
      if (excess <= 0) continue;
      cost += excess * excess;
      if (gradient) {
        const double g = 2 * excess * (a[k] < 0 ? -1.0 : 1.0) * inv2;
        (*gradient)[i][k] += g;
        (*gradient)[i + 1][k] -= 2 * g;
        (*gradient)[i + 2][k] += g;
      }
    }
  }
  return cost;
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

// J over the free control points, packed as a vector
struct EgoObjective {
  const EgoParams& params;
  ControlPoints q;
  double ts, vmax, amax;
  const std::vector<std::vector<GuidePair>>& pairs;
  double lambda_collision;
  double js = 0, jc = 0, jf = 0;
  ControlPoints gs = {}, gc = {}, gf = {};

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
    gc.assign(q.size(), Eigen::Vector3d::Zero());
    gf.assign(q.size(), Eigen::Vector3d::Zero());
    js = controlJerkCost(q, &gs);
    jc = collisionCost(q, pairs, params.dist0, &gc);
    jf = egoFeasibilityCost(q, ts, vmax, amax, &gf);
    grad.resize(x.size());
    for (int i = 3; i + 3 < static_cast<int>(q.size()); ++i)
      grad.segment<3>(3 * (i - 3)) = params.lambda_smoothness * gs[i] + lambda_collision * gc[i] +
                                     params.lambda_feasibility * gf[i];
    return params.lambda_smoothness * js + lambda_collision * jc + params.lambda_feasibility * jf;
  }
};

}  // namespace

EgoResult optimizeEgo(const trajectory::UniformBspline& initial, const OccupiedFn& occupied,
                      const PathFinder& find_path, const EgoParams& p, double vmax, double amax,
                      double step) {
  EgoResult result{OptimizerStatus::kSolverFailure, initial, 0, 0, 0, {}, 0, 0, 0};
  std::vector<std::vector<GuidePair>> pairs(initial.controlPoints().size());
  EgoObjective f{p,     initial.controlPoints(), initial.knotSpan(), vmax, amax,
                 pairs, p.lambda_collision};
  if (f.dims() <= 0) {
    result.status = collides(f.q, occupied, step) || curveBlocked(f.q, occupied, kCurveStep * step)
                        ? OptimizerStatus::kCollision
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

  LBFGSpp::LBFGSParam<double> param;
  param.m = p.lbfgs_memory;
  param.epsilon = p.gradient_tolerance;
  param.epsilon_rel = 0;
  param.max_iterations = p.max_iterations;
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
    clear = !collides(f.q, occupied, step) && !curveBlocked(f.q, occupied, kCurveStep * step);
    if (clear || result.restarts >= p.max_restarts) break;
    // still in collision with nothing new to guide: restart with the collision weight doubled
    ++result.restarts;
    f.lambda_collision *= 2;
  }
  result.spline = trajectory::UniformBspline(f.q, f.ts);
  result.smoothness = f.js;
  result.collision = f.jc;
  result.feasibility = f.jf;
  result.status = failed  ? OptimizerStatus::kSolverFailure
                  : clear ? OptimizerStatus::kSuccess
                          : OptimizerStatus::kCollision;
  return result;
}

}  // namespace quadsim::planner::optimize
