#pragma once
// The back end: the uniform B-spline optimized on J = λ1 Js + λ2 Jc + λ3 Jf (eq. 13) by
// gradient descent (Barzilai-Borwein steps) or L-BFGS, guided by adjacent safety zero points.

#include <string>
#include <vector>

#include "common/fields.hpp"
#include "planner/optimize/safety_zero_points.hpp"
#include "planner/trajectory/uniform_bspline.hpp"

namespace quadsim::planner::optimize {

enum class Solver { kGradientDescent, kLbfgs };
const char* toString(Solver s);

/// Weights and limits. Units: Js in m²/s⁶, Jc in m³, Jf in (m/s)³ and (m/s²)³.
struct OptimizerParams {
  double lambda_smoothness = 1.0;    ///< λ1 of eq. (13), >= 0
  double lambda_collision = 1e5;     ///< λ2, > 0 (Js is in jerk units, 1/t_s³ times larger than
                                     ///< raw control-point differences)
  double lambda_feasibility = 1e3;   ///< λ3, >= 0
  double velocity_weight = 1.0;      ///< ϖ_v of eq. (18)
  double acceleration_weight = 1.0;  ///< ϖ_a of eq. (18)
  double d_safe = 0.2;               ///< m, eq. (16): distance kept beyond the inflated obstacles
  double max_velocity = 2.0;         ///< m/s per axis, p_m of eq. (20) for velocity
  double max_acceleration = 3.0;     ///< m/s² per axis, p_m for acceleration
  double elastic = 0.9;              ///< λ of eq. (20): the penalty starts at 0.9 p_m
  Solver solver = Solver::kLbfgs;
  int max_iterations = 300;           ///< per round of descent
  int lbfgs_memory = 6;               ///< L-BFGS: corrections kept (LBFGSpp's m), >= 1
  int max_rounds = 10;                ///< rounds: new collisions found after a round get pairs
  double gradient_tolerance = 1e-3;   ///< stop when |∇J|∞ is below this
  double objective_tolerance = 1e-2;  ///< or when J fell by less than this fraction of |J| over
                                      ///< the last 3 iterations (0: off). Loose on purpose: the
                                      ///< next round's pairs matter more than a tight minimum
  /// A round that ends in a collision for which no new guide pair can be made multiplies λ2 by
  /// collision_escalation (>= 1) and descends again, at most max_escalations (>= 0) times per
  /// optimization; each takes one of max_rounds. Not in the paper: without it the descent
  /// settles, in dense patches, where smoothness and feasibility outweigh the last millimetres
  /// of penetration (README.md)
  double collision_escalation = 10.0;
  int max_escalations = 1;
  double guide_step = 0.02;  ///< m, step of the walk from a control point to its guide
};
/// Declares OptimizerParams' fields (common/fields.hpp); max_velocity and max_acceleration are
/// the plan's limits, which the planner's user sets.
void describeFields(OptimizerParams& p, FieldList& f);
/// Checks the declared ranges and limits > 0; throws InputError naming the first bad field.
void validate(const OptimizerParams& p);

enum class OptimizerStatus { kSuccess, kCollision, kSolverFailure };
const char* toString(OptimizerStatus s);

/// Outcome of an optimization.
struct OptimizerResult {
  OptimizerStatus status = OptimizerStatus::kSolverFailure;
  trajectory::UniformBspline spline;
  int iterations = 0;
  int rounds = 0;
  int escalations = 0;  ///< times λ2 was raised (OptimizerParams::collision_escalation)
  double smoothness = 0, collision = 0, feasibility = 0;  ///< the terms at the end (unweighted)
  double time_ms = 0;
};

/// Optimizes the interior control points of `initial`; the first and last three stay fixed, so
/// the boundary position, velocity and acceleration are kept exactly. `guide_path` is the
/// collision-free front-end path, `occupied` the inflated map. kSuccess: no collision witness
/// (collisionWitnesses(): no control point in an obstacle and the curve sampled every
/// `guide_step` of the control polygon clear) after the last round; the caller checks dynamic
/// feasibility.
OptimizerResult optimizeBspline(const trajectory::UniformBspline& initial,
                                const std::vector<Eigen::Vector3d>& guide_path,
                                const OccupiedFn& occupied, const OptimizerParams& params);

}  // namespace quadsim::planner::optimize
