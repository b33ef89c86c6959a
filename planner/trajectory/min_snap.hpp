#pragma once
// The global trajectory of the paper's Fig. 1: a minimum-snap piecewise polynomial through the
// mission's waypoints, with time allocated from the velocity and acceleration limits.

#include <Eigen/Dense>
#include <vector>

#include "planner/trajectory/uniform_bspline.hpp"

namespace quadsim::planner::trajectory {

/// Piecewise polynomial of degree 7 per axis: segment k lasts T_k = durations()[k] seconds and
/// is p_k(τ) = Σ_j c_kj (τ / T_k)^j, τ in [0, T_k] (normalized time keeps the coefficients of
/// long segments well conditioned).
class PiecewisePolynomial {
 public:
  PiecewisePolynomial() = default;
  /// `coefficients[k]` is 3 x 8 (row: axis, column: power). Throws std::invalid_argument when
  /// the counts differ or a duration is not positive.
  PiecewisePolynomial(std::vector<Eigen::Matrix<double, 3, 8>> coefficients,
                      std::vector<double> durations);

  double duration() const { return total_; }
  const std::vector<double>& durations() const { return durations_; }
  int segments() const { return static_cast<int>(durations_.size()); }
  /// The `order`-th derivative (0-4) at t, clamped to [0, duration()].
  Eigen::Vector3d evaluate(double t, int order) const;

 private:
  std::vector<Eigen::Matrix<double, 3, 8>> c_;
  std::vector<double> durations_;
  double total_ = 0;
};

/// Minimum-snap trajectory through `waypoints` (at least 2; consecutive points distinct) from
/// state `start` (position = waypoints.front(), velocity and acceleration as given, jerk 0) to
/// rest at waypoints.back(). With every waypoint a position constraint and derivatives 1-6
/// continuous at interior waypoints, the minimum of ∫‖snap‖² is the unique degree-7 piecewise
/// polynomial meeting those constraints (its Euler-Lagrange conditions), solved here as one
/// linear system per axis. Time allocation: each segment gets the time of a speed profile over
/// its length from rest to rest (smootherstep ramps at 0.9 max_accel, cruise at max_speed),
/// and segments longer than 1.5 m are split at points of that profile (equal times) so that
/// the polynomial can cruise; segments whose sampled speed or acceleration norm exceeds the
/// limits are then stretched, each by its own factor, and finally all durations are scaled until
/// the sampled speed norm is <= max_speed and the acceleration norm <= max_accel. A long
/// straight segment cruises at the speed limit. Throws std::invalid_argument for bad input.
PiecewisePolynomial minimumSnap(const std::vector<Eigen::Vector3d>& waypoints,
                                const BoundaryState& start, double max_speed, double max_accel);

}  // namespace quadsim::planner::trajectory
