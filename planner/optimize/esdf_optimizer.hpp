#pragma once
// The back end of the ESDF-based baselines ENI and EI of the paper's Tables I-II, in the manner
// of Fast-Planner (Zhou et al., "Robust and Efficient Quadrotor Trajectory Generation for Fast
// Autonomous Flight", RA-L 2019), written from its description and published parameters: the
// B-spline optimized by L-BFGS on J = λ1 Js + λ2 Jd + λ3 Jf with
//   Js = Σ ||Q_{i+3} - 3 Q_{i+2} + 3 Q_{i+1} - Q_i||²  (controlJerkCost()),
//   Jd = Σ (d(x) - dist0)² over the points x whose ESDF distance d is below dist0, its gradient
//        from the ESDF's trilinear gradient: the free control points (as Fast-Planner) and the
//        middle of each knot span (added here: control points on either side of a pillar leave
//        the curve between them unguarded otherwise; the gradient reaches the span's four
//        control points by their basis weights 1/48, 23/48, 23/48, 1/48),
//   Jf = Σ_axes (v² - v_max²)² over velocity control points beyond the limit, plus the same for
//        acceleration (Fast-Planner weighs it lightly and relies on time reallocation).
// A solve that ends with the curve in collision restarts with λ2 doubled, at most max_restarts
// times (not in Fast-Planner, which has no restart; added so that the ESDF baselines get as many
// tries as EGO's). The initialization (collision-free path for ENI, the colliding trajectory for
// EI) is the caller's (EsdfPlanner).

#include <functional>

#include "planner/optimize/bspline_optimizer.hpp"
#include "planner/optimize/safety_zero_points.hpp"
#include "planner/trajectory/uniform_bspline.hpp"

namespace quadsim::planner::optimize {

/// Fast-Planner's weights and budgets (its kino_algorithm.xml: lambda1 10, lambda2 5,
/// lambda3 0.00001; up to 300 iterations). Its dist0 (0.4 m) is measured from a map inflated by
/// about 0.1 m; here from the planner's inflated map (0.4 m in flight), and 0.2 m keeps all four
/// planners at the same 0.6 m from the true surfaces (EGO-Planner's published clearance).
struct EsdfOptimizerParams {
  double lambda_smoothness = 10.0;   ///< λ1, >= 0
  double lambda_distance = 5.0;      ///< λ2, > 0 (doubled at each restart)
  double lambda_feasibility = 1e-5;  ///< λ3, >= 0
  double dist0 = 0.2;                ///< m, clearance from the inflated obstacles, > 0
  int max_restarts = 3;              ///< restarts with λ2 doubled, >= 0
  int max_iterations = 300;          ///< L-BFGS iterations per solve, >= 1
  int lbfgs_memory = 16;             ///< L-BFGS corrections kept, >= 1
  double gradient_tolerance = 1e-4;  ///< stop when |∇J|∞ is below this, > 0
};

/// Declares EsdfOptimizerParams' fields (common/fields.hpp).
void describeFields(EsdfOptimizerParams& p, FieldList& f);
/// Throws InputError for out-of-range parameters.
void validate(const EsdfOptimizerParams& params);

/// Signed distance (m) to the nearest obstacle at a point, with its gradient when the pointer
/// is not null: for example map::Esdf::distance().
using DistanceFn = std::function<double(const Eigen::Vector3d&, Eigen::Vector3d*)>;

/// Fast-Planner's feasibility term on all control points `q` of knot span `ts` (see the file
/// comment); adds its gradient to `gradient` (sized like q) when not null.
double esdfFeasibilityCost(const ControlPoints& q, double ts, double max_velocity,
                           double max_acceleration, ControlPoints* gradient);
/// The distance term Jd (see the file comment): the free control points [3, N - 3) and the
/// middle of every knot span; only free control points receive gradient.
double esdfDistanceCost(const ControlPoints& q, const DistanceFn& distance, double dist0,
                        ControlPoints* gradient);

/// Optimizes the interior control points of `initial` (the first and last three stay fixed).
/// kSuccess: collision-free by collides() and curveBlocked() at `step`; kCollision otherwise.
/// OptimizerResult::rounds counts the solves, escalations the restarts.
OptimizerResult optimizeEsdf(const trajectory::UniformBspline& initial, const DistanceFn& distance,
                             const OccupiedFn& occupied, const EsdfOptimizerParams& params,
                             double max_velocity, double max_acceleration, double step);

}  // namespace quadsim::planner::optimize
