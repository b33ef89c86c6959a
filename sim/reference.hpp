#pragma once
// Reference trajectories flown by `quadsim fly --reference ...`, and the take-off and landing
// segments of every flight. They return flat-output setpoints with derivatives up to jerk.

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "controllers/cascade.hpp"

namespace quadsim::sim {

/// A time-parameterized setpoint source starting at t = 0.
class Reference {
 public:
  virtual ~Reference() = default;
  /// Setpoint at `t` seconds after the start; t beyond duration() holds the final point.
  virtual controllers::Setpoint sample(double t) const = 0;
  /// s, length of the reference.
  virtual double duration() const = 0;
};

/// Holds one point for `duration` seconds.
std::unique_ptr<Reference> makeHold(const Eigen::Vector3d& point, double yaw, double duration);

/// Straight rest-to-rest segments through `points` (at least 2), each a minimum-jerk (quintic)
/// profile timed so that its peak speed is <= max_speed and peak acceleration <= max_accel.
/// Peak values of a rest-to-rest quintic over distance L in time T: 1.875 L/T and 5.774 L/T².
std::unique_ptr<Reference> makeRestToRest(const std::vector<Eigen::Vector3d>& points, double yaw,
                                          double max_speed, double max_accel);

/// Figure-8 (lemniscate of Gerono) centred on `center` in the horizontal plane:
/// x = A sin s, y = B sin s cos s, starting and ending at the centre at rest. The phase s speeds
/// up and slows down smoothly over `ramp` seconds; between, the speed at the crossing point is
/// `max_speed` (the highest speed of the curve).
std::unique_ptr<Reference> makeFigure8(const Eigen::Vector3d& center, double half_length,
                                       double half_width, double max_speed, int loops, double ramp,
                                       double yaw);

}  // namespace quadsim::sim
