#include "sim/faults.hpp"

#include <cmath>
#include <numbers>

namespace quadsim::sim {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kDriftTurnRate = 0.1;  // rad/√s, random walk of the drift's direction

Eigen::Quaterniond rotation(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = p;
  return t;
}

}  // namespace

void describeFields(EstimateFaults& e, FieldList& f) {
  f.number("position_noise_m", e.position_noise_m, 0, 10,
           "m, std per axis of the position estimate's error (fault model)");
  f.number("velocity_noise_mps", e.velocity_noise_mps, 0, 10,
           "m/s, std per axis of the velocity estimate's error");
  f.number("attitude_noise_deg", e.attitude_noise_deg, 0, 30,
           "deg, std per axis of the attitude estimate's error");
  f.number("gyro_noise_dps", e.gyro_noise_dps, 0, 100,
           "deg/s, std per axis of the body rates' error");
  f.number("noise_time_constant_s", e.noise_time_constant_s, 0, 100,
           "s, correlation time of those errors (0: white)");
  f.number("position_bias_m", e.position_bias_m, 0, 10,
           "m, std of a constant position bias per axis, drawn per flight");
  f.number("velocity_bias_mps", e.velocity_bias_mps, 0, 10,
           "m/s, std of a constant velocity bias per axis");
  f.number("attitude_bias_deg", e.attitude_bias_deg, 0, 30,
           "deg, std of a constant attitude bias per axis");
  f.number("gyro_bias_dps", e.gyro_bias_dps, 0, 100, "deg/s, std of a constant gyro bias per axis");
}

void describeFields(OdometryFaults& o, FieldList& f) {
  f.number("drift_per_m", o.drift_per_m, 0, 1,
           "position drift per metre flown (0.01: 1 %), slowly wandering direction");
  f.number("jump_rate_hz", o.jump_rate_hz, 0, 10, "1/s, rate of odometry jumps (Poisson)");
  f.number("jump_m", o.jump_m, 0, 10, "m, size of each jump");
}

void describeFields(CameraFaults& c, FieldList& f) {
  f.number("latency_s", c.latency_s, 0, 1,
           "s from a depth frame's capture to its integration into the map");
}

void describeFields(PlannerFaults& p, FieldList& f) {
  f.number("latency_s", p.latency_s, 0, 2,
           "s from a planner update to its plan taking effect (planner busy meanwhile)");
  f.flag("measured_latency", p.measured_latency,
         "add each update's measured wall time (not repeatable)");
}

void describeFields(MotorFaults& m, FieldList& f) {
  f.integer("index", m.index, 0, 3, "rotor that degrades, 0-based");
  f.number("thrust_factor", m.thrust_factor, 0, 1,
           "its share of the commanded thrust once degraded (1: off)");
  f.number("at_s", m.at_s, 0, 1e5, "s of sim time at which it degrades");
}

void describeFields(WindFaults& w, FieldList& f) {
  f.number("speed_mps", w.speed_mps, 0, 20, "m/s, steady wind");
  f.number("direction_deg", w.direction_deg, -360, 360,
           "deg, where the wind blows to, from +x towards +y");
  f.number("drag_n_per_mps", w.drag_n_per_mps, 0, 10,
           "N per m/s, linear drag: the wind's force is this times its speed");
}

void describeFields(FaultConfig& c, FieldList& f) {
  f.group("estimate", c.estimate);
  f.group("odometry", c.odometry);
  f.group("camera", c.camera);
  f.group("planner", c.planner);
  f.group("motor", c.motor);
  f.group("wind", c.wind);
}

Eigen::Vector3d windForce(const WindFaults& w) {
  const double a = w.direction_deg * kDegToRad;
  return w.drag_n_per_mps * w.speed_mps * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
}

StateEstimator::StateEstimator(const EstimateFaults& f, const OdometryFaults& odometry,
                               std::uint64_t seed)
    : f_(f), odometry_(odometry), rng_(seed), jump_rng_(seed ^ 0xbb67ae8584caa73bULL) {
  active_ = f.position_noise_m > 0 || f.velocity_noise_mps > 0 || f.attitude_noise_deg > 0 ||
            f.gyro_noise_dps > 0 || f.position_bias_m > 0 || f.velocity_bias_mps > 0 ||
            f.attitude_bias_deg > 0 || f.gyro_bias_dps > 0 || odometry.drift_per_m > 0 ||
            (odometry.jump_rate_hz > 0 && odometry.jump_m > 0);
  // the biases, the noise's first values (stationary from the start), the drift's direction:
  // drawn whatever is on, so that each setting sees the same draws
  position_bias_ = f.position_bias_m * normal3(rng_);
  velocity_bias_ = f.velocity_bias_mps * normal3(rng_);
  attitude_bias_ = f.attitude_bias_deg * kDegToRad * normal3(rng_);
  gyro_bias_ = f.gyro_bias_dps * kDegToRad * normal3(rng_);
  position_noise_ = f.position_noise_m * normal3(rng_);
  velocity_noise_ = f.velocity_noise_mps * normal3(rng_);
  attitude_noise_ = f.attitude_noise_deg * kDegToRad * normal3(rng_);
  gyro_noise_ = f.gyro_noise_dps * kDegToRad * normal3(rng_);
  drift_direction_ = normal3(rng_).normalized();
}

Eigen::Vector3d StateEstimator::normal3(std::mt19937_64& rng) {
  const double x = normal_(rng), y = normal_(rng), z = normal_(rng);
  return {x, y, z};
}

const Eigen::Vector3d& StateEstimator::gaussMarkov(Eigen::Vector3d& state, double std, double dt) {
  const double decay =
      f_.noise_time_constant_s > 0 ? std::exp(-dt / f_.noise_time_constant_s) : 0.0;
  state = decay * state + std * std::sqrt(1 - decay * decay) * normal3(rng_);
  return state;
}

controllers::VehicleState StateEstimator::estimate(const controllers::VehicleState& truth,
                                                   double dt) {
  if (!active_) return truth;
  // noise
  const Eigen::Vector3d dp = gaussMarkov(position_noise_, f_.position_noise_m, dt);
  const Eigen::Vector3d dv = gaussMarkov(velocity_noise_, f_.velocity_noise_mps, dt);
  const Eigen::Vector3d da = gaussMarkov(attitude_noise_, f_.attitude_noise_deg * kDegToRad, dt);
  const Eigen::Vector3d dw = gaussMarkov(gyro_noise_, f_.gyro_noise_dps * kDegToRad, dt);
  // drift: a share of the distance flown, along a wandering direction
  const Eigen::Vector3d turn = kDriftTurnRate * std::sqrt(dt) * normal3(rng_);
  drift_direction_ = (drift_direction_ + turn).normalized();
  if (last_position_ && truth.position.allFinite())
    drift_ += odometry_.drift_per_m * (truth.position - *last_position_).norm() * drift_direction_;
  if (truth.position.allFinite()) last_position_ = truth.position;
  // jumps: Poisson arrivals, each a step of jump_m in a random direction
  if (odometry_.jump_rate_hz > 0 && odometry_.jump_m > 0 &&
      std::uniform_real_distribution<double>(0, 1)(jump_rng_) < odometry_.jump_rate_hz * dt) {
    jump_offset_ += odometry_.jump_m * normal3(jump_rng_).normalized();
    ++jumps_;
  }
  controllers::VehicleState e = truth;
  e.position = truth.position + dp + position_bias_ + drift_ + jump_offset_;
  e.velocity = truth.velocity + dv + velocity_bias_;
  e.attitude = (truth.attitude * rotation(da + attitude_bias_)).normalized();
  e.body_rates = truth.body_rates + dw + gyro_bias_;
  if (e.position.allFinite() && e.attitude.coeffs().allFinite() &&
      truth.attitude.coeffs().allFinite())
    pose_error_ = pose(e.position, e.attitude) * pose(truth.position, truth.attitude).inverse();
  return e;
}

}  // namespace quadsim::sim
