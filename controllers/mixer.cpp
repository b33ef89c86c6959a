#include "controllers/mixer.hpp"

#include <algorithm>
#include <stdexcept>

namespace quadsim::controllers {

Mixer::Mixer(std::vector<Rotor> rotors) : rotors_(std::move(rotors)) {
  if (rotors_.size() != 4) throw std::invalid_argument("Mixer: exactly 4 rotors are supported");
  // build the allocation matrix from the rotor geometry: torque = r x (0, 0, f) + c f z
  for (int i = 0; i < 4; ++i) {
    const Rotor& r = rotors_[i];
    if (!(r.max_thrust > 0.0)) throw std::invalid_argument("Mixer: max_thrust must be positive");
    allocation_(0, i) = 1.0;
    allocation_(1, i) = r.position.y();
    allocation_(2, i) = -r.position.x();
    allocation_(3, i) = r.yaw_coefficient;
  }
  Eigen::FullPivLU<Eigen::Matrix4d> lu(allocation_);
  if (!lu.isInvertible()) throw std::invalid_argument("Mixer: rotor geometry is not invertible");
  inverse_ = lu.inverse();
}

Wrench Mixer::wrenchOf(const std::vector<double>& thrusts) const {
  Eigen::Vector4d f;
  for (int i = 0; i < 4; ++i) f[i] = thrusts[i];
  const Eigen::Vector4d w = allocation_ * f;
  return Wrench{w[0], w.tail<3>()};
}

MixerOutput Mixer::allocate(const Wrench& wrench) const {
  Eigen::Vector4d fmax;
  for (int i = 0; i < 4; ++i) fmax[i] = rotors_[i].max_thrust;
  const double fmax_min = fmax.minCoeff();

  // split the request into collective, roll/pitch and yaw parts
  const Eigen::Vector4d f_thrust = inverse_ * Eigen::Vector4d(wrench.thrust, 0, 0, 0);
  Eigen::Vector4d f_rp = inverse_ * Eigen::Vector4d(0, wrench.torque.x(), wrench.torque.y(), 0);
  const Eigen::Vector4d f_yaw = inverse_ * Eigen::Vector4d(0, 0, 0, wrench.torque.z());
  bool saturated = false;

  // roll/pitch first: scale down only if their spread alone exceeds the thrust range
  const double spread = f_rp.maxCoeff() - f_rp.minCoeff();
  if (spread > fmax_min) {
    f_rp *= fmax_min / spread;
    saturated = true;
  }

  // collective next: shift it (uniformly per rotor) so that roll/pitch fit within [0, fmax]
  const Eigen::Vector4d unit_collective = inverse_ * Eigen::Vector4d(1, 0, 0, 0);  // 1/4 each
  double collective = wrench.thrust;
  Eigen::Vector4d f = f_thrust + f_rp;
  double low_shift = 0.0, high_shift = 0.0;  // required collective change to fit
  for (int i = 0; i < 4; ++i) {
    low_shift = std::max(low_shift, (0.0 - f[i]) / unit_collective[i]);
    high_shift = std::min(high_shift, (fmax[i] - f[i]) / unit_collective[i]);
  }
  if (low_shift > 0.0 || high_shift < 0.0) {
    collective += low_shift > 0.0 ? low_shift : high_shift;
    f = inverse_ * Eigen::Vector4d(collective, 0, 0, 0) + f_rp;
    saturated = true;
  }

  // yaw last: the largest fraction of the requested yaw torque that still fits
  double scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (f_yaw[i] > 0.0) scale = std::min(scale, (fmax[i] - f[i]) / f_yaw[i]);
    if (f_yaw[i] < 0.0) scale = std::min(scale, (0.0 - f[i]) / f_yaw[i]);
  }
  scale = std::clamp(scale, 0.0, 1.0);
  if (scale < 1.0) saturated = true;
  f += scale * f_yaw;

  MixerOutput out;
  out.thrusts.resize(4);
  for (int i = 0; i < 4; ++i) out.thrusts[i] = std::clamp(f[i], 0.0, fmax[i]);
  out.achieved = wrenchOf(out.thrusts);
  out.saturated = saturated;
  return out;
}

}  // namespace quadsim::controllers
