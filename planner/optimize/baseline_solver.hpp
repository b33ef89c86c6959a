#pragma once
// The baselines' solver: their objective over the free control points, and L-BFGS (LBFGSpp)
// with restarts for it. Their objectives are piecewise smooth: their
// gradients jump (the ESDF's trilinear interpolant between voxel cells, the penalties' pieces),
// so curvature pairs can mislead the line search, which then gives up, possibly at a trial point
// worse than where it started. Here every evaluated point is watched, and when the line search
// gives up the solver starts again from the best point seen with a fresh memory.

#include <LBFGS.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>

#include "planner/optimize/cost_terms.hpp"
#include "planner/optimize/safety_zero_points.hpp"

namespace quadsim::planner::optimize {

/// The baselines' collision test: a collision witness (collides()) or the curve blocked when
/// sampled at most kCurveStep * step apart (curveBlocked()).
inline bool baselineCollides(const ControlPoints& q, const OccupiedFn& occupied, double step) {
  return collides(q, occupied, step) || curveBlocked(q, occupied, kCurveStep * step);
}

/// J = Σ_k weights[k] terms[k](q) over the free control points [3, N - 3) of `q` (the first and
/// last three hold the boundary states), packed as a vector (x, y, z of each point). Each term
/// returns its value and adds its gradient to the buffer it is given. After an evaluation,
/// `q` holds the evaluated points and `values` the unweighted terms.
struct FreePointObjective {
  using Term = std::function<double(const ControlPoints& q, ControlPoints* gradient)>;
  ControlPoints q;
  std::array<Term, 3> terms;
  std::array<double, 3> weights;
  std::array<double, 3> values = {0, 0, 0};
  std::array<ControlPoints, 3> gradients = {};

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
    double j = 0;
    for (size_t k = 0; k < terms.size(); ++k) {
      gradients[k].assign(q.size(), Eigen::Vector3d::Zero());
      values[k] = terms[k](q, &gradients[k]);
      j += weights[k] * values[k];
    }
    grad.setZero(x.size());
    for (int i = 3; i + 3 < static_cast<int>(q.size()); ++i)
      for (size_t k = 0; k < terms.size(); ++k)
        grad.segment<3>(3 * (i - 3)) += weights[k] * gradients[k][i];
    return j;
  }
};

/// LBFGSpp's parameters for the baselines: `memory` corrections, stop when |∇J|∞ < `tolerance`
/// (absolute) or after `iterations`.
inline LBFGSpp::LBFGSParam<double> lbfgsParam(int memory, double tolerance, int iterations) {
  LBFGSpp::LBFGSParam<double> param;
  param.m = memory;
  param.epsilon = tolerance;
  param.epsilon_rel = 0;
  param.max_iterations = iterations;
  return param;
}

/// Minimizes `f` (double f(const VectorXd& x, VectorXd& grad)) from `x` by L-BFGS with `param`,
/// restarting at most `max_restarts` times from the best point evaluated when the line search
/// gives up, within param.max_iterations in all. Leaves the best point in `x` (f is evaluated
/// there last only when the run ended normally: callers evaluate again). Returns the
/// iterations: the solver's for runs that end normally, the evaluations for runs that give up.
template <class F>
int minimizeWithRestarts(F& f, Eigen::VectorXd& x, const LBFGSpp::LBFGSParam<double>& param,
                         int max_restarts = 5) {
  struct Watched {
    F& f;
    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_x;
    int evaluations = 0;
    double operator()(const Eigen::VectorXd& y, Eigen::VectorXd& g) {
      const double v = f(y, g);
      ++evaluations;
      if (std::isfinite(v) && v < best && g.allFinite()) {
        best = v;
        best_x = y;
      }
      return v;
    }
  } watched{f, std::numeric_limits<double>::infinity(), Eigen::VectorXd(), 0};
  int iterations = 0;
  for (int run = 0; run <= max_restarts && iterations < param.max_iterations; ++run) {
    LBFGSpp::LBFGSParam<double> p = param;
    p.max_iterations = param.max_iterations - iterations;
    LBFGSpp::LBFGSSolver<double> solver(p);
    double fx = 0;
    const int before = watched.evaluations;
    try {
      iterations += solver.minimize(watched, x, fx);
      return iterations;
    } catch (const std::exception&) {
      // the line search gave up: start again from the best point seen
      iterations += watched.evaluations - before;
      if (watched.best_x.size() == x.size()) x = watched.best_x;
    }
  }
  return iterations;
}

}  // namespace quadsim::planner::optimize
