#pragma once
// The back end of the EGO-Planner baseline (Zhou et al., "EGO-Planner: An ESDF-free
// Gradient-based Local Planner for Quadrotors", RA-L 2021), written from the paper's description
// and its published parameters: control points inside obstacles get {p, v} guide pairs from an
// A* path around their colliding segment ("rebound"), and the B-spline is optimized by L-BFGS on
// J = λs Js + λc Jc + λf Jf with
//   Js = Σ ||Q_{i+3} - 3 Q_{i+2} + 3 Q_{i+1} - Q_i||²  (jerk of the raw control points),
//   Jc = Σ_pairs j(d), d = (Q_i - p) · v, j the piecewise penalty below the clearance dist0
//        (cubic for 0 <= d < dist0, quadratic inside: optimize::collisionPenalty()),
//   Jf = Σ_axes (|V| - v_max)² / t_s² over velocity control points beyond the limit, plus
//        Σ_axes (|A| - a_max)² over acceleration control points beyond it.
// A solve that ends with new control points in collision gets pairs for them and solves again
// (a rebound); one that ends with the curve still in collision restarts with λc doubled, at most
// max_restarts times. Time stretching when infeasible is the caller's (EgoPlanner).

#include <functional>
#include <vector>

#include "planner/optimize/bspline_optimizer.hpp"
#include "planner/optimize/safety_zero_points.hpp"
#include "planner/trajectory/uniform_bspline.hpp"

namespace quadsim::planner::optimize {

/// EGO-Planner's weights and budgets (its advanced_param.xml: lambda_smooth 1.0,
/// lambda_collision 0.5, lambda_feasibility 0.1; L-BFGS memory 16, 200 iterations, gradient
/// tolerance 0.01; 3 restarts; 20 rebounds). Its clearance dist0 is 0.5 m from a map inflated by
/// 0.099 m, about 0.6 m from the true surfaces; here dist0 is measured from the planner's
/// inflated map (0.4 m in flight), so 0.2 m keeps the same 0.6 m, as M-JPS's d_safe does.
struct EgoParams {
  double lambda_smoothness = 1.0;    ///< λs, >= 0
  double lambda_collision = 0.5;     ///< λc, > 0 (doubled at each restart)
  double lambda_feasibility = 0.1;   ///< λf, >= 0
  double dist0 = 0.2;                ///< m, clearance from the inflated obstacles' surface, > 0
  int max_restarts = 3;              ///< restarts with λc doubled, >= 0
  int max_rebounds = 20;             ///< solves again after new collisions, >= 0
  int max_iterations = 200;          ///< L-BFGS iterations per solve, >= 1
  int lbfgs_memory = 16;             ///< L-BFGS corrections kept, >= 1
  double gradient_tolerance = 0.01;  ///< stop when |∇J|∞ is below this, > 0
};

/// Declares EgoParams' fields (common/fields.hpp).
void describeFields(EgoParams& p, FieldList& f);
/// Throws InputError for out-of-range parameters.
void validate(const EgoParams& params);

/// A collision-free path (polyline, m) between two points, or empty when there is none: the
/// front end that EGO runs around each colliding segment (A* on the inflated map).
using PathFinder =
    std::function<std::vector<Eigen::Vector3d>(const Eigen::Vector3d&, const Eigen::Vector3d&)>;

/// Outcome of an EGO optimization.
struct EgoResult {
  OptimizerStatus status = OptimizerStatus::kSolverFailure;
  trajectory::UniformBspline spline;
  int iterations = 0;
  int rebounds = 0;
  int restarts = 0;
  std::vector<std::vector<Eigen::Vector3d>> paths;        ///< the A* paths found, one per segment
  double smoothness = 0, collision = 0, feasibility = 0;  ///< terms at the end (unweighted)
};

/// EGO's feasibility term on all control points `q` of knot span `ts` (see the file comment);
/// adds its gradient to `gradient` (sized like q) when not null.
double egoFeasibilityCost(const ControlPoints& q, double ts, double max_velocity,
                          double max_acceleration, ControlPoints* gradient);

/// Optimizes the interior control points of `initial` (the first and last three stay fixed, so
/// the boundary states are kept). kSuccess: collision-free by collides() and curveBlocked() at
/// `step`; kCollision otherwise, or when `find_path` found no way round a colliding segment.
EgoResult optimizeEgo(const trajectory::UniformBspline& initial, const OccupiedFn& occupied,
                      const PathFinder& find_path, const EgoParams& params, double max_velocity,
                      double max_acceleration, double step);

}  // namespace quadsim::planner::optimize
