#pragma once
// L-BFGS (LBFGSpp) with restarts, for the baselines' piecewise-smooth objectives: their
// gradients jump (the ESDF's trilinear interpolant between voxel cells, the penalties' pieces),
// so curvature pairs can mislead the line search, which then gives up, possibly at a trial point
// worse than where it started. Here every evaluated point is watched, and when the line search
// gives up the solver starts again from the best point seen with a fresh memory.

#include <LBFGS.h>

#include <Eigen/Dense>
#include <cmath>
#include <exception>
#include <limits>

namespace quadsim::planner::optimize {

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
