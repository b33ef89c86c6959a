#pragma once
// Control allocation: collective thrust and body torques -> individual rotor thrusts.

#include <Eigen/Dense>
#include <vector>

namespace quadsim::controllers {

/// One rotor as the mixer sees it, in the body frame relative to the centre of mass.
struct Rotor {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< rotor centre relative to the CoM, m
  double yaw_coefficient = 0.0;  ///< reaction yaw torque per newton of thrust, m (signed)
  double max_thrust = 0.0;       ///< upper thrust limit, N (> 0); the lower limit is 0
};

/// Body wrench requested from the rotors: collective thrust along body z and body torques.
struct Wrench {
  double thrust = 0.0;                               ///< N, along body +z
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  ///< N·m, body frame
};

/// Result of one allocation.
struct MixerOutput {
  std::vector<double> thrusts;  ///< per-rotor thrust, N, each within [0, max_thrust]
  Wrench achieved;              ///< the wrench these thrusts produce
  bool saturated = false;       ///< true when the requested wrench could not be met exactly
};

/// Allocation for a multirotor whose rotors all thrust along body +z. The allocation matrix is
/// built from the rotor geometry (rows: thrust, roll, pitch, yaw torque).
///
/// Saturation priority: roll/pitch torque first, then collective thrust, then yaw. Roll and
/// pitch keep the vehicle upright, so they are scaled down only when even zero yaw and a
/// shifted collective cannot fit them; yaw torque is the first to give way.
class Mixer {
 public:
  /// Throws std::invalid_argument unless there are 4 rotors with an invertible allocation.
  explicit Mixer(std::vector<Rotor> rotors);

  /// Allocates `wrench` to the rotors under their thrust limits.
  MixerOutput allocate(const Wrench& wrench) const;

  /// The wrench produced by `thrusts` (one per rotor).
  Wrench wrenchOf(const std::vector<double>& thrusts) const;

  const std::vector<Rotor>& rotors() const { return rotors_; }

 private:
  std::vector<Rotor> rotors_;
  Eigen::Matrix4d allocation_;  // wrench = allocation_ * thrusts
  Eigen::Matrix4d inverse_;
};

}  // namespace quadsim::controllers
