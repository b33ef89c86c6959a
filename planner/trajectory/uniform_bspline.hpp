#pragma once
// Uniform cubic B-spline (eq. 3-8 of the paper): evaluation, derivative control points,
// boundary conditions, fitting to a path, and time scaling. Pure Eigen.

#include <Eigen/Dense>
#include <array>
#include <vector>

namespace quadsim::planner::trajectory {

/// A uniform cubic B-spline in 3D with control points Q_0..Q_{N-1} (N >= 4) and knot span t_s:
/// segment i (0 <= i <= N - 4) is driven by Q_i..Q_{i+3} and lasts t_s seconds, so the spline
/// lasts (N - 3) t_s. Segment i at u in [0, 1] (eq. 3-5):
///   p(u) = [(1-u)³ Q_i + (3u³ - 6u² + 4) Q_{i+1} + (-3u³ + 3u² + 3u + 1) Q_{i+2} + u³ Q_{i+3}]
///   / 6.
class UniformBspline {
 public:
  /// Throws std::invalid_argument for fewer than 4 control points or a non-positive t_s.
  UniformBspline(std::vector<Eigen::Vector3d> control_points, double knot_span);

  const std::vector<Eigen::Vector3d>& controlPoints() const { return q_; }
  double knotSpan() const { return ts_; }
  double duration() const { return (static_cast<double>(q_.size()) - 3) * ts_; }

  /// Position, velocity, acceleration and jerk at time t (clamped to [0, duration]).
  Eigen::Vector3d position(double t) const { return evaluate(t, 0); }
  Eigen::Vector3d velocity(double t) const { return evaluate(t, 1); }
  Eigen::Vector3d acceleration(double t) const { return evaluate(t, 2); }
  Eigen::Vector3d jerk(double t) const { return evaluate(t, 3); }
  /// The `order`-th derivative (0-3) at time t.
  Eigen::Vector3d evaluate(double t, int order) const;

  /// Control points of the derivative splines: velocity V_i = (Q_{i+1} - Q_i) / t_s (N - 1 of
  /// them), acceleration A_i = (V_{i+1} - V_i) / t_s (N - 2), jerk (N - 3). By the convex hull
  /// property the derivative stays within their bounding box.
  std::vector<Eigen::Vector3d> velocityControlPoints() const;
  std::vector<Eigen::Vector3d> accelerationControlPoints() const;
  std::vector<Eigen::Vector3d> jerkControlPoints() const;

  /// The same control points with a new knot span (time scaling: velocity scales by
  /// old / new, acceleration by its square).
  UniformBspline withKnotSpan(double knot_span) const { return UniformBspline(q_, knot_span); }

 private:
  std::vector<Eigen::Vector3d> q_;
  double ts_;
};

/// Position, velocity and acceleration at an end of a trajectory.
struct BoundaryState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

/// The three control points that give a spline's start the state `s` (eq. 6-8 solved for
/// Q_0..Q_2): Q_1 = p - a t_s²/6, Q_0 = Q_1 - v t_s + a t_s²/2, Q_2 = Q_1 + v t_s + a t_s²/2.
std::array<Eigen::Vector3d, 3> startControlPoints(const BoundaryState& s, double knot_span);

/// Sets the first three control points of `q` for the start state and the last three for the
/// end state (the start formula run backwards in time). `q` holds at least 6 points.
void setBoundaryControlPoints(std::vector<Eigen::Vector3d>& q, const BoundaryState& start,
                              const BoundaryState& end, double knot_span);

/// Fits a spline through `points` (passed at times 0, t_s, 2 t_s, ...; at least 4) whose start
/// and end have exactly the given states; the interior control points minimise the squared
/// distance of the spline at the interior knots to the points (the first and last point are
/// the boundary positions). Throws std::invalid_argument for fewer than 4 points or a
/// non-positive t_s.
UniformBspline fitBspline(const std::vector<Eigen::Vector3d>& points, double knot_span,
                          const BoundaryState& start, const BoundaryState& end);

}  // namespace quadsim::planner::trajectory
