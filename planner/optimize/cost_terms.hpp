#pragma once
// Cost terms of the back end's objective J = λ1 Js + λ2 Jc + λ3 Jf (eq. 13-20), each with its
// analytic gradient with respect to the B-spline control points.

#include <Eigen/Dense>
#include <functional>
#include <vector>

namespace quadsim::planner::optimize {

using ControlPoints = std::vector<Eigen::Vector3d>;

/// Smoothness, eq. (14): Js = Σ ||J_i||², J_i = (Q_{i+3} - 3 Q_{i+2} + 3 Q_{i+1} - Q_i) / t_s³ the
/// jerk control points (m²/s⁶). Adds dJs/dQ to `gradient` (sized like q) when not null.
double smoothnessCost(const ControlPoints& q, double knot_span, ControlPoints* gradient);

/// Smoothness as EGO-Planner and Fast-Planner write it: Σ ||Q_{i+3} - 3 Q_{i+2} + 3 Q_{i+1} -
/// Q_i||², the jerk of the raw control points (m², without smoothnessCost()'s 1 / t_s³; their
/// published weights are for this form). Adds the gradient to `gradient` when not null.
double controlJerkCost(const ControlPoints& q, ControlPoints* gradient);

/// A penalty on one axis component x of a velocity or acceleration control point: its value,
/// and df/dx into `derivative`.
using AxisPenalty = std::function<double(double x, double* derivative)>;

/// Σ velocity(V_i[axis]) over the velocity control points V_i = (Q_{i+1} - Q_i) / t_s plus
/// Σ acceleration(A_i[axis]) over the acceleration control points A_i = (Q_{i+2} - 2 Q_{i+1} +
/// Q_i) / t_s²: the shape of the baselines' feasibility terms. Adds the gradient to `gradient`
/// when not null.
double axisLimitCost(const ControlPoints& q, double knot_span, const AxisPenalty& velocity,
                     const AxisPenalty& acceleration, ControlPoints* gradient);

/// The piecewise penalty f of eq. (20) on one axis component p of a velocity or acceleration
/// control point, twice continuously differentiable:
///   0                      for |p| <= λ p_m,
///   (|p| - λ p_m)³          for λ p_m < |p| < p_j,
///   k4 p² + k5 |p| + k6     for |p| >= p_j (k1..k3 mirror k4..k6),
/// with k4 = 3 (p_j - λ p_m), k5 = 3 (p_j - λ p_m)² - 2 k4 p_j, k6 = (p_j - λ p_m)³ - k4 p_j² - k5
/// p_j chosen so that value, slope and curvature match at p_j.
struct FeasibilityPenalty {
  double limit = 2.0;       ///< p_m: the limit on each axis (m/s or m/s²), > 0
  double elastic = 0.9;     ///< λ of eq. (20): the penalty starts at λ p_m, (0, 1)
  double transition = 1.0;  ///< p_j as a multiple of p_m: cubic up to it, quadratic beyond, > λ

  /// f(p) and df/dp.
  double value(double p, double* derivative) const;
};

/// Feasibility, eq. (18)-(19): Jf = w_v Σ F(V_i) + w_a Σ F(A_i), F(x) = Σ_axes f(x_axis), over
/// the velocity and acceleration control points. Adds dJf/dQ to `gradient` when not null.
double feasibilityCost(const ControlPoints& q, double knot_span, const FeasibilityPenalty& velocity,
                       const FeasibilityPenalty& acceleration, double velocity_weight,
                       double acceleration_weight, ControlPoints* gradient);

/// The collision penalty j of eq. (16) on the signed distance d of a control point to its
/// safety zero point, with d_safe > 0:
///   0                                   for d >= d_safe,
///   (d_safe - d)³                        for 0 <= d < d_safe,
///   3 d_safe e² - 3 d_safe² e + d_safe³   for d < 0, e = d_safe - d.
/// The paper prints the last piece as d_safe³ + d_safe e² + d_safe² e, which does not meet the
/// cubic at d = 0 (3 d_safe³ against d_safe³); the quadratic used here (EGO-Planner's) matches
/// it in value, slope and curvature and grows only quadratically deep inside obstacles.
double collisionPenalty(double d, double d_safe, double* derivative);

}  // namespace quadsim::planner::optimize
