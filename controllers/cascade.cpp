#include "controllers/cascade.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace quadsim::controllers {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Eigen::Vector3d clampNorm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

}  // namespace

void describeFields(CascadeParams& p, FieldList& f) {
  f.number("position_kp_xy", p.position_kp_xy, 0, 100,
           "1/s: velocity command per metre of horizontal error");
  f.number("position_kp_z", p.position_kp_z, 0, 100,
           "1/s: velocity command per metre of vertical error");
  f.number("max_velocity_correction_xy", p.max_velocity_correction_xy, 0.01, 50,
           "m/s: bound on the position loop's horizontal output");
  f.number("max_velocity_correction_z", p.max_velocity_correction_z, 0.01, 50,
           "m/s: bound on the position loop's vertical output");
  f.group("velocity_xy", p.velocity_xy);  // m/s² per m/s
  f.group("velocity_z", p.velocity_z);    // m/s² per m/s
  f.number("max_tilt_deg", p.max_tilt_deg, 1, 80, "deg, thrust tilt limit");
  f.number("min_thrust_fraction", p.min_thrust_fraction, 0, 0.99,
           "of hover thrust: the thrust vector never drops below");
  f.number("attitude_kp_roll_pitch", p.attitude_kp_roll_pitch, 0, 200,
           "1/s: body-rate command per radian of tilt error");
  f.number("attitude_kp_yaw", p.attitude_kp_yaw, 0, 200,
           "1/s: body-rate command per radian of yaw error");
  f.number("max_rate_roll_pitch", p.max_rate_roll_pitch, 0.1, 50, "rad/s");
  f.number("max_rate_yaw", p.max_rate_yaw, 0.1, 50, "rad/s");
  f.group("rate_roll_pitch", p.rate_roll_pitch);  // rad/s² per rad/s
  f.group("rate_yaw", p.rate_yaw);                // rad/s² per rad/s
  f.flag("jerk_feedforward", p.jerk_feedforward, "body-rate feedforward from the reference jerk");
}

void validate(const CascadeParams& p) { checkFields(p, "controller"); }

CascadeController::CascadeController(const VehicleParams& vehicle, const CascadeParams& params,
                                     Mixer mixer)
    : vehicle_(vehicle), params_(params), mixer_(std::move(mixer)) {
  validate(params_);
  if (!(vehicle_.mass > 0)) throw std::invalid_argument("vehicle mass must be > 0");
  if (!(vehicle_.gravity > 0)) throw std::invalid_argument("gravity must be > 0");
  velocity_pid_[0] = velocity_pid_[1] = Pid(params_.velocity_xy);
  velocity_pid_[2] = Pid(params_.velocity_z);
  rate_pid_[0] = rate_pid_[1] = Pid(params_.rate_roll_pitch);
  rate_pid_[2] = Pid(params_.rate_yaw);
}

void CascadeController::reset() {
  for (auto& pid : velocity_pid_) pid.reset();
  for (auto& pid : rate_pid_) pid.reset();
  for (int i = 0; i < 3; ++i) velocity_saturated_high_[i] = velocity_saturated_low_[i] = false;
  rate_saturated_ = false;
}

ControlOutput CascadeController::update(const VehicleState& state, const Setpoint& sp, double dt) {
  ControlOutput out;
  const double m = vehicle_.mass;
  const double g = vehicle_.gravity;
  const Eigen::Matrix3d rotation = state.attitude.normalized().toRotationMatrix();
  const Eigen::Vector3d body_z = rotation.col(2);

  // position P -> velocity command (feedforward velocity + bounded correction)
  const Eigen::Vector3d position_error = sp.position - state.position;
  Eigen::Vector3d correction(params_.position_kp_xy * position_error.x(),
                             params_.position_kp_xy * position_error.y(),
                             params_.position_kp_z * position_error.z());
  const Eigen::Vector2d correction_xy =
      clampNorm(Eigen::Vector3d(correction.x(), correction.y(), 0),
                params_.max_velocity_correction_xy)
          .head<2>();
  correction.head<2>() = correction_xy;
  correction.z() = std::clamp(correction.z(), -params_.max_velocity_correction_z,
                              params_.max_velocity_correction_z);
  const Eigen::Vector3d velocity_command = sp.velocity + correction;

  // velocity PID -> desired acceleration (+ reference feedforward)
  const Eigen::Vector3d velocity_error = velocity_command - state.velocity;
  Eigen::Vector3d acceleration = sp.acceleration;
  for (int i = 0; i < 3; ++i) {
    acceleration[i] += velocity_pid_[i].update(velocity_error[i], dt, velocity_saturated_high_[i],
                                               velocity_saturated_low_[i]);
  }
  out.desired_acceleration = acceleration;

  // thrust vector with a minimum vertical component and a tilt limit
  Eigen::Vector3d force = m * (acceleration + Eigen::Vector3d(0, 0, g));
  const double min_vertical = params_.min_thrust_fraction * m * g;
  bool vertical_clamped = false;
  if (force.z() < min_vertical) {
    force.z() = min_vertical;
    vertical_clamped = true;
  }
  const double max_horizontal = force.z() * std::tan(params_.max_tilt_deg * kDegToRad);
  const double horizontal = force.head<2>().norm();
  out.tilt_limited = horizontal > max_horizontal;
  if (out.tilt_limited) force.head<2>() *= max_horizontal / horizontal;
  for (int i = 0; i < 2; ++i) {
    velocity_saturated_high_[i] = out.tilt_limited && force[i] > 0;
    velocity_saturated_low_[i] = out.tilt_limited && force[i] < 0;
  }
  double max_collective = 0.0;
  for (const Rotor& r : mixer_.rotors()) max_collective += r.max_thrust;
  velocity_saturated_low_[2] = vertical_clamped;

  // desired attitude: body z along the thrust vector, heading from the reference yaw
  const Eigen::Vector3d z_d = force.normalized();
  const Eigen::Vector3d x_c(std::cos(sp.yaw), std::sin(sp.yaw), 0.0);
  Eigen::Vector3d y_d = z_d.cross(x_c);
  if (y_d.norm() < 1e-6) y_d = z_d.cross(Eigen::Vector3d::UnitX());
  y_d.normalize();
  const Eigen::Vector3d x_d = y_d.cross(z_d);
  Eigen::Matrix3d rotation_d;
  rotation_d << x_d, y_d, z_d;
  out.desired_attitude = Eigen::Quaterniond(rotation_d);

  // collective thrust: the thrust vector projected on the current body z axis
  const double collective = std::clamp(force.dot(body_z), 0.0, max_collective);
  velocity_saturated_high_[2] = force.dot(body_z) >= max_collective;

  // attitude P on quaternions -> body-rate command (+ feedforward from jerk and yaw rate)
  Eigen::Quaterniond q_error = state.attitude.normalized().conjugate() * out.desired_attitude;
  if (q_error.w() < 0) q_error.coeffs() *= -1.0;  // shortest rotation
  Eigen::Vector3d rate_command(2.0 * params_.attitude_kp_roll_pitch * q_error.x(),
                               2.0 * params_.attitude_kp_roll_pitch * q_error.y(),
                               2.0 * params_.attitude_kp_yaw * q_error.z());
  if (params_.jerk_feedforward && collective > 1e-3) {
    const Eigen::Vector3d h = (m / collective) * (sp.jerk - z_d.dot(sp.jerk) * z_d);
    const Eigen::Vector3d rates_ff_desired(-h.dot(y_d), h.dot(x_d), sp.yaw_rate * z_d.z());
    // the feedforward is expressed in the desired frame; rotate it into the current body frame
    rate_command += rotation.transpose() * rotation_d * rates_ff_desired;
  }
  rate_command.head<2>() =
      clampNorm(Eigen::Vector3d(rate_command.x(), rate_command.y(), 0), params_.max_rate_roll_pitch)
          .head<2>();
  rate_command.z() = std::clamp(rate_command.z(), -params_.max_rate_yaw, params_.max_rate_yaw);

  // body-rate PID -> angular acceleration -> torque (with gyroscopic compensation)
  const Eigen::Vector3d rate_error = rate_command - state.body_rates;
  Eigen::Vector3d angular_acceleration;
  for (int i = 0; i < 3; ++i) {
    angular_acceleration[i] =
        rate_pid_[i].update(rate_error[i], dt, rate_saturated_, rate_saturated_);
  }
  const Eigen::Matrix3d& J = vehicle_.inertia;
  const Eigen::Vector3d torque =
      J * angular_acceleration + state.body_rates.cross(J * state.body_rates);

  // mixer
  out.commanded = Wrench{collective, torque};
  MixerOutput mixed = mixer_.allocate(out.commanded);
  rate_saturated_ = mixed.saturated;
  out.rotor_thrusts = std::move(mixed.thrusts);
  out.achieved = mixed.achieved;
  out.mixer_saturated = mixed.saturated;
  return out;
}

}  // namespace quadsim::controllers
