#include "controllers/pid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace quadsim::controllers {

void describeFields(PidGains& g, FieldList& f) {
  f.number("kp", g.kp, 0, 1e4, "proportional gain: output per unit of error");
  f.number("ki", g.ki, 0, 1e4, "integral gain: output per unit of error and second");
  f.number("kd", g.kd, 0, 1e4, "derivative gain: output per unit of error per second");
  f.number("integral_limit", g.integral_limit, 0, 1e4,
           "bound on the integral term's output (anti-windup)");
  f.number("derivative_cutoff_hz", g.derivative_cutoff_hz, 0.1, 1e4,
           "Hz, low-pass cutoff of the derivative");
}

double Pid::update(double error, double dt, bool saturated_high, bool saturated_low) {
  // integrate unless the output is saturated in the direction the error pushes
  const bool pushes_high = error > 0.0;
  const bool blocked = (pushes_high && saturated_high) || (!pushes_high && saturated_low);
  if (gains_.ki != 0.0 && !blocked) integral_ += error * dt;
  if (gains_.ki != 0.0) {
    const double max_integral = gains_.integral_limit / std::abs(gains_.ki);
    integral_ = std::clamp(integral_, -max_integral, max_integral);
  }

  // filtered derivative of the error
  if (has_previous_ && gains_.kd != 0.0) {
    const double raw = (error - previous_error_) / dt;
    const double rc = 1.0 / (2.0 * std::numbers::pi * gains_.derivative_cutoff_hz);
    const double alpha = dt / (rc + dt);
    derivative_ += alpha * (raw - derivative_);
  }
  previous_error_ = error;
  has_previous_ = true;

  return gains_.kp * error + gains_.ki * integral_ + gains_.kd * derivative_;
}

void Pid::reset() {
  integral_ = 0.0;
  previous_error_ = 0.0;
  derivative_ = 0.0;
  has_previous_ = false;
}

}  // namespace quadsim::controllers
