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

Eigen::Vector3d windForce(const FaultConfig& f) {
  const double a = f.wind_direction_deg * kDegToRad;
  return f.wind_drag_n_per_mps * f.wind_speed_mps * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
}

StateEstimator::StateEstimator(const EstimateFaults& f, std::uint64_t seed)
    : f_(f), rng_(seed), jump_rng_(seed ^ 0xbb67ae8584caa73bULL) {
  active_ = f.position_noise_m > 0 || f.velocity_noise_mps > 0 || f.attitude_noise_deg > 0 ||
            f.gyro_noise_dps > 0 || f.position_bias_m > 0 || f.velocity_bias_mps > 0 ||
            f.attitude_bias_deg > 0 || f.gyro_bias_dps > 0 || f.drift_per_m > 0 ||
            (f.jump_rate_hz > 0 && f.jump_m > 0);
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
    drift_ += f_.drift_per_m * (truth.position - *last_position_).norm() * drift_direction_;
  if (truth.position.allFinite()) last_position_ = truth.position;
  // jumps: Poisson arrivals, each a step of jump_m in a random direction
  if (f_.jump_rate_hz > 0 && f_.jump_m > 0 &&
      std::uniform_real_distribution<double>(0, 1)(jump_rng_) < f_.jump_rate_hz * dt) {
    jump_offset_ += f_.jump_m * normal3(jump_rng_).normalized();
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
