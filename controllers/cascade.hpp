#pragma once
// The PID tracking cascade of the paper's Fig. 11: position P -> velocity PID -> desired
// acceleration (+ reference feedforward) -> thrust vector and attitude -> attitude P on
// quaternions -> body-rate PID -> mixer.

#include <Eigen/Dense>
#include <vector>

#include "controllers/mixer.hpp"
#include "controllers/pid.hpp"

namespace quadsim::controllers {

/// Measured vehicle state. World frame z-up; body frame x forward, y left, z up.
struct VehicleState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< m, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            ///< m/s, world
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  ///< body -> world
  Eigen::Vector3d body_rates = Eigen::Vector3d::Zero();          ///< rad/s, body frame
};

/// Reference to track (flat outputs of the quadrotor and their derivatives).
struct Setpoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      ///< m, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      ///< m/s, world
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  ///< m/s², world (feedforward)
  Eigen::Vector3d jerk = Eigen::Vector3d::Zero();          ///< m/s³, world (rate feedforward)
  double yaw = 0.0;                                        ///< rad
  double yaw_rate = 0.0;                                   ///< rad/s
};

/// Rigid-body parameters of the vehicle, read from the model by the simulator.
struct VehicleParams {
  double mass = 1.302;                                                             ///< kg (> 0)
  Eigen::Matrix3d inertia = Eigen::Vector3d(0.0026, 0.0036, 0.0056).asDiagonal();  ///< kg·m², body
  double gravity = 9.81;                                                           ///< m/s² (> 0)
};

/// Gains and limits of the cascade. Defaults were tuned on models/quadrotor.xml at 500 Hz.
struct CascadeParams {
  double position_kp_xy = 3.0;              ///< 1/s: velocity command per metre of horizontal error
  double position_kp_z = 3.0;               ///< 1/s: velocity command per metre of vertical error
  double max_velocity_correction_xy = 3.0;  ///< m/s: bound on the position loop's output
  double max_velocity_correction_z = 2.0;   ///< m/s

  /// velocity PID, output in m/s² (acceleration correction)
  PidGains velocity_xy{.kp = 5.0, .ki = 2.0, .kd = 0.0, .integral_limit = 2.0};
  PidGains velocity_z{.kp = 6.0, .ki = 3.0, .kd = 0.0, .integral_limit = 3.0};

  double max_tilt_deg = 40.0;        ///< deg, (0, 80]: limit on the thrust vector's tilt
  double min_thrust_fraction = 0.1;  ///< of hover thrust: the thrust vector never drops below

  double attitude_kp_roll_pitch = 9.0;  ///< 1/s: body-rate command per radian of tilt error
  double attitude_kp_yaw = 3.0;         ///< 1/s: body-rate command per radian of yaw error
  double max_rate_roll_pitch = 6.0;     ///< rad/s
  double max_rate_yaw = 2.0;            ///< rad/s

  /// body-rate PID, output in rad/s² (angular acceleration, multiplied by the inertia)
  PidGains rate_roll_pitch{.kp = 20.0, .ki = 10.0, .kd = 0.0, .integral_limit = 5.0};
  PidGains rate_yaw{.kp = 8.0, .ki = 2.0, .kd = 0.0, .integral_limit = 2.0};

  bool jerk_feedforward = true;  ///< add body-rate feedforward from the reference jerk
};

/// Diagnostic output of one cascade update.
struct ControlOutput {
  std::vector<double> rotor_thrusts;  ///< N, one per rotor, within the rotor limits
  Wrench commanded;                   ///< wrench asked of the mixer
  Wrench achieved;                    ///< wrench the rotor thrusts produce
  Eigen::Quaterniond desired_attitude = Eigen::Quaterniond::Identity();
  Eigen::Vector3d desired_acceleration = Eigen::Vector3d::Zero();  ///< m/s², world
  bool tilt_limited = false;
  bool mixer_saturated = false;
};

/// The cascade controller. Call `update` at a fixed rate (the simulator uses 500 Hz).
class CascadeController {
 public:
  /// Throws std::invalid_argument on out-of-range parameters.
  CascadeController(const VehicleParams& vehicle, const CascadeParams& params, Mixer mixer);

  /// One control step of `dt` seconds (> 0).
  ControlOutput update(const VehicleState& state, const Setpoint& setpoint, double dt);

  /// Clears all integrators (used on state-machine transitions that restart tracking).
  void reset();

  const Mixer& mixer() const { return mixer_; }
  const VehicleParams& vehicle() const { return vehicle_; }

 private:
  VehicleParams vehicle_;
  CascadeParams params_;
  Mixer mixer_;
  Pid velocity_pid_[3];
  Pid rate_pid_[3];
  bool velocity_saturated_high_[3] = {false, false, false};
  bool velocity_saturated_low_[3] = {false, false, false};
  bool rate_saturated_ = false;
};

/// Declares CascadeParams' fields (common/fields.hpp).
void describeFields(CascadeParams& p, FieldList& f);

/// Validates a parameter set against the declared ranges; throws InputError naming the first
/// bad field.
void validate(const CascadeParams& params);

}  // namespace quadsim::controllers
