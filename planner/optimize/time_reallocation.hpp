#pragma once
// Dynamic-feasibility check and time reallocation of a B-spline (Sec. II, Fig. 1 of the paper).

#include "planner/trajectory/uniform_bspline.hpp"

namespace quadsim::planner::optimize {

/// How far a spline is from its limits.
struct FeasibilityCheck {
  bool feasible = true;
  double max_velocity = 0;      ///< m/s, largest |component| of the velocity control points
  double max_acceleration = 0;  ///< m/s², largest |component| of the acceleration control points
  /// time stretch that brings both within the limits: max(1, v / v_max, sqrt(a / a_max))
  double stretch = 1;
};

/// Checks per-axis limits (eq. 17) on the velocity and acceleration control points: by the
/// convex hull property the whole trajectory stays within them, so the check is conservative.
FeasibilityCheck checkFeasibility(const trajectory::UniformBspline& spline, double max_velocity,
                                  double max_acceleration);

/// Time reallocation: stretches the knot span by `stretch` (> 0) and refits the spline through
/// its own knot points so that the start and end keep exactly the given states (a plain rescale
/// would slow the boundary velocities too). The path through the knot points is kept.
trajectory::UniformBspline reallocateTime(const trajectory::UniformBspline& spline, double stretch,
                                          const trajectory::BoundaryState& start,
                                          const trajectory::BoundaryState& end);

/// Time reallocation that keeps the shape: the knot span stretched by `stretch` (> 0), the
/// interior control points kept, and the first and last three control points solved again so
/// that the start and end keep exactly the given states. The curve between them is the same
/// curve flown slower: its interior velocity control points shrink by 1 / stretch and its
/// acceleration control points by 1 / stretch², so checkFeasibility()'s stretch brings them
/// within the limits (those near the ends follow the boundary states). Only the curve's first
/// and last three knot spans change shape. A spline of fewer than 6 control points (its first
/// and last three overlap) is refitted instead (reallocateTime()). Throws std::invalid_argument for
/// a non-positive stretch.
trajectory::UniformBspline rescaleTime(const trajectory::UniformBspline& spline, double stretch,
                                       const trajectory::BoundaryState& start,
                                       const trajectory::BoundaryState& end);

/// The largest distance between `a` and `b` at the same fractions of their durations, sampled
/// `samples_per_span` times per knot span of `a` and at both ends: how far a retimed spline
/// moved from the one it was made from (0 for rescaleTime() between states at rest, whose
/// control points do not depend on the knot span).
double shapeChange(const trajectory::UniformBspline& a, const trajectory::UniformBspline& b,
                   int samples_per_span = 8);

/// Checks and reallocates until feasible, at most `max_rounds` times (each stretch is the
/// check's, plus 2 %, as refitting moves the control points). Returns the last spline; its
/// check tells whether it made it — if not, the caller raises λ and re-partitions (Alg. 1).
trajectory::UniformBspline makeFeasible(const trajectory::UniformBspline& spline,
                                        double max_velocity, double max_acceleration,
                                        const trajectory::BoundaryState& start,
                                        const trajectory::BoundaryState& end, int max_rounds,
                                        FeasibilityCheck* check);

}  // namespace quadsim::planner::optimize
