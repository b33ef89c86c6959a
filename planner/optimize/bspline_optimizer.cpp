#include "planner/optimize/bspline_optimizer.hpp"

#include <LBFGS.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>

namespace quadsim::planner::optimize {

const char* toString(Solver s) { return s == Solver::kLbfgs ? "lbfgs" : "gradient_descent"; }

void describeFields(OptimizerParams& p, FieldList& f) {
  f.number("lambda_smoothness", p.lambda_smoothness, 0, 1e9, "λ1 of eq. 13 (jerk)");
  f.number("lambda_collision", p.lambda_collision, 1e-6, 1e12, "λ2 of eq. 13 (collision)");
  f.number("lambda_feasibility", p.lambda_feasibility, 0, 1e12,
           "λ3 of eq. 13 (velocity, acceleration)");
  f.number("velocity_weight", p.velocity_weight, 0, 1e6,
           "ϖ_v of eq. 18: the velocity share of the feasibility term");
  f.number("acceleration_weight", p.acceleration_weight, 0, 1e6,
           "ϖ_a of eq. 18: the acceleration share of the feasibility term");
  f.number("d_safe_m", p.d_safe, 0, 2, "m kept beyond the inflated obstacles, eq. 16");
  f.derived("max_velocity", "the plan's speed limit");
  f.derived("max_acceleration", "the plan's acceleration limit");
  f.number("elastic", p.elastic, 0.01, 0.99,
           "λ of eq. 20: the feasibility penalty starts at this share of the limit");
  f.choice("solver", p.solver,
           {{"lbfgs", Solver::kLbfgs}, {"gradient_descent", Solver::kGradientDescent}},
           "lbfgs or gradient_descent");
  f.integer("max_iterations", p.max_iterations, 1, 100000, "iterations per round");
  f.integer("lbfgs_memory", p.lbfgs_memory, 1, 100, "L-BFGS corrections kept (m)");
  f.integer("max_rounds", p.max_rounds, 1, 100, "rounds (new collisions get guide pairs)");
  f.number("gradient_tolerance", p.gradient_tolerance, 1e-12, 1e6,
           "a round stops when |grad J| (max norm) is below this");
  f.number("objective_tolerance", p.objective_tolerance, 0, 0.5,
           "a round stops when J fell by less than this fraction over 3 iterations (0: off)");
  f.number("collision_escalation", p.collision_escalation, 1, 1e6,
           "factor on λ2 when a round ends in a collision no new pair addresses");
  f.integer("max_escalations", p.max_escalations, 0, 10, "times λ2 may be raised per optimization");
  f.number("guide_step_m", p.guide_step, 1e-4, 1,
           "m, step of the walk from a control point to its guide point");
}

void validate(const OptimizerParams& p) {
  checkFields(p, "optimizer");
  if (!(p.max_velocity > 0 && p.max_acceleration > 0))
    throw InputError("optimizer: velocity and acceleration limits must be > 0");
}

const char* toString(OptimizerStatus s) {
  switch (s) {
    case OptimizerStatus::kSuccess:
      return "success";
    case OptimizerStatus::kCollision:
      return "collision";
    case OptimizerStatus::kSolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

namespace {

// the objective over the free (interior) control points, packed as a vector
struct Objective {
  const OptimizerParams& params;
  ControlPoints q;  // all control points; the free ones are overwritten from x
  double ts;
  const std::vector<std::vector<GuidePair>>& pairs;
  FeasibilityPenalty vel, acc;
  double lambda_collision;  // λ2, raised when a round ends in a collision (escalation)
  double js = 0, jc = 0, jf = 0;
  ControlPoints gs = {}, gc = {}, gf = {};

  int freeBegin() const { return 3; }
  int freeEnd() const { return static_cast<int>(q.size()) - 3; }
  int dims() const { return 3 * (freeEnd() - freeBegin()); }

  double operator()(const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    for (int i = freeBegin(); i < freeEnd(); ++i) q[i] = x.segment<3>(3 * (i - freeBegin()));
    // the gradient buffers live with the objective: no allocation per evaluation
    gs.assign(q.size(), Eigen::Vector3d::Zero());
    gc.assign(q.size(), Eigen::Vector3d::Zero());
    gf.assign(q.size(), Eigen::Vector3d::Zero());
    js = smoothnessCost(q, ts, &gs);
    jc = collisionCost(q, pairs, params.d_safe, &gc);
    jf = feasibilityCost(q, ts, vel, acc, params.velocity_weight, params.acceleration_weight, &gf);
    grad.resize(x.size());
    for (int i = freeBegin(); i < freeEnd(); ++i)
      grad.segment<3>(3 * (i - freeBegin())) = params.lambda_smoothness * gs[i] +
                                               lambda_collision * gc[i] +
                                               params.lambda_feasibility * gf[i];
    return params.lambda_smoothness * js + lambda_collision * jc + params.lambda_feasibility * jf;
  }
};

// gradient descent with Barzilai-Borwein steps and a non-monotone safeguard: a step that
// raises J above the largest of the last 10 values is halved until it does not
int gradientDescent(Objective& f, Eigen::VectorXd& x, const OptimizerParams& p) {
  Eigen::VectorXd g, g_new;
  double fx = f(x, g);
  double alpha = 1e-3 / std::max(1.0, g.lpNorm<Eigen::Infinity>());
  std::deque<double> recent{fx};
  int it = 0;
  for (; it < p.max_iterations && g.lpNorm<Eigen::Infinity>() > p.gradient_tolerance; ++it) {
    Eigen::VectorXd x_new;
    double f_new = 0;
    const double ceiling = *std::max_element(recent.begin(), recent.end());
    for (int halvings = 0; halvings < 40; ++halvings) {
      x_new = x - alpha * g;
      f_new = f(x_new, g_new);
      if (f_new <= ceiling - 1e-4 * alpha * g.squaredNorm()) break;
      alpha *= 0.5;
    }
    const Eigen::VectorXd s = x_new - x, y = g_new - g;
    const double sy = s.dot(y);
    alpha = sy > 1e-16 ? std::clamp(s.squaredNorm() / sy, 1e-8, 1e3) : alpha * 2;
    x = x_new;
    g = g_new;
    recent.push_back(f_new);
    if (recent.size() > 10) recent.pop_front();
    // objective test as LBFGSpp's: |f_{k-3} - f_k| < tol max(1, |f_k|, |f_{k-3}|)
    if (p.objective_tolerance > 0 && recent.size() > 3) {
      const double before = recent[recent.size() - 4];
      if (std::abs(before - f_new) <
          p.objective_tolerance * std::max({1.0, std::abs(f_new), std::abs(before)})) {
        ++it;
        break;
      }
    }
  }
  f(x, g);  // leave the terms at the final point
  return it;
}

int lbfgs(Objective& f, Eigen::VectorXd& x, const OptimizerParams& p, bool& failed) {
  LBFGSpp::LBFGSParam<double> param;
  param.m = p.lbfgs_memory;
  param.epsilon = p.gradient_tolerance;
  param.epsilon_rel = 0;
  param.max_iterations = p.max_iterations;
  param.past = p.objective_tolerance > 0 ? 3 : 0;
  param.delta = p.objective_tolerance;
  LBFGSpp::LBFGSSolver<double> solver(param);
  double fx = 0;
  int it = 0;
  try {
    it = solver.minimize(f, x, fx);
  } catch (const std::runtime_error&) {
    // the line search gave up near a minimum: x holds the last accepted point
  } catch (const std::logic_error&) {
    failed = true;  // invalid input to the solver (for example a non-finite gradient)
  }
  Eigen::VectorXd g;
  f(x, g);
  return it;
}

}  // namespace

OptimizerResult optimizeBspline(const trajectory::UniformBspline& initial,
                                const std::vector<Eigen::Vector3d>& guide_path,
                                const OccupiedFn& occupied, const OptimizerParams& p) {
  const auto t0 = std::chrono::steady_clock::now();
  OptimizerResult result{OptimizerStatus::kSolverFailure, initial};
  std::vector<std::vector<GuidePair>> pairs;
  Objective f{p,
              initial.controlPoints(),
              initial.knotSpan(),
              pairs,
              FeasibilityPenalty{p.max_velocity, p.elastic, 1.0},
              FeasibilityPenalty{p.max_acceleration, p.elastic, 1.0},
              p.lambda_collision};
  if (f.dims() <= 0) {
    result.status = OptimizerStatus::kSuccess;
    return result;
  }
  Eigen::VectorXd x(f.dims());
  for (int i = f.freeBegin(); i < f.freeEnd(); ++i) x.segment<3>(3 * (i - f.freeBegin())) = f.q[i];

  // rounds: pairs for the control points answering for a collision, descent, then pairs for
  // collisions that are new. A round that ends in a collision no new pair can address (the
  // pairs there already see the witness inside: the descent settled where the other terms
  // outweigh the collision term) raises λ2 and descends again, at most max_escalations times.
  // One witness scan per round serves the pairs and the collision test
  bool failed = false;
  std::optional<bool> inside;  // whether the current control points collide, once scanned
  for (int round = 0; round < p.max_rounds; ++round) {
    const auto witnesses = collisionWitnesses(f.q, occupied, p.guide_step);
    inside = anyWitness(witnesses);
    const int added = updateGuidePairs(f.q, witnesses, guide_path, occupied, p.guide_step, pairs,
                                       f.freeBegin(), f.freeEnd());
    if (round > 0 && added == 0) {
      if (result.escalations >= p.max_escalations || !*inside)
        break;  // collision-free, or nothing left to try
      ++result.escalations;
      f.lambda_collision *= p.collision_escalation;
    }
    result.iterations +=
        p.solver == Solver::kLbfgs ? lbfgs(f, x, p, failed) : gradientDescent(f, x, p);
    result.rounds = round + 1;
    inside.reset();  // the control points moved
  }

  result.spline = trajectory::UniformBspline(f.q, f.ts);
  result.smoothness = f.js;
  result.collision = f.jc;
  result.feasibility = f.jf;
  if (!inside) inside = collides(f.q, occupied, p.guide_step);
  for (const auto& q : f.q) failed = failed || !q.allFinite();
  result.status = failed    ? OptimizerStatus::kSolverFailure
                  : *inside ? OptimizerStatus::kCollision
                            : OptimizerStatus::kSuccess;
  result.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace quadsim::planner::optimize
