#pragma once
// A PID channel with integrator clamping and conditional integration (anti-windup).

#include "common/fields.hpp"

namespace quadsim::controllers {

/// Gains and limits of one PID channel. Units depend on the loop it serves.
struct PidGains {
  double kp = 0.0;                     ///< proportional gain
  double ki = 0.0;                     ///< integral gain
  double kd = 0.0;                     ///< derivative gain (acts on the error, low-pass filtered)
  double integral_limit = 0.0;         ///< |ki * integral| never exceeds this (output units); >= 0
  double derivative_cutoff_hz = 30.0;  ///< first-order low-pass on the derivative term; > 0
};
/// Declares PidGains' fields (common/fields.hpp).
void describeFields(PidGains& g, FieldList& f);

/// One scalar PID channel. Anti-windup: the integral contribution is clamped to
/// `integral_limit`, and integration stops while the caller reports that the output saturated
/// in the direction the error pushes.
class Pid {
 public:
  explicit Pid(const PidGains& gains = {}) : gains_(gains) {}

  /// Returns kp*e + ki*∫e + kd*de/dt for error `error` over a step of `dt` seconds (> 0).
  /// `saturated_high` / `saturated_low`: the downstream output is at its upper / lower limit,
  /// so integration that would push further into that limit is skipped.
  double update(double error, double dt, bool saturated_high = false, bool saturated_low = false);

  /// Clears the integral and derivative memory.
  void reset();

  double integral() const { return integral_; }
  const PidGains& gains() const { return gains_; }

 private:
  PidGains gains_;
  double integral_ = 0.0;
  double previous_error_ = 0.0;
  double derivative_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace quadsim::controllers
