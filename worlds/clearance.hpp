#pragma once
// Ground-truth clearance queries against the true world geometry, through FCL.

#include <Eigen/Dense>
#include <memory>
#include <string>

#include "common/fields.hpp"
#include "worlds/world.hpp"

namespace quadsim::worlds {

/// Shape used for the vehicle in clearance queries: a body-fixed cylinder that encloses the
/// airframe, the propeller discs and the landing legs of models/quadrotor.xml.
struct VehicleEnvelope {
  double radius = 0.19;        ///< m: rotor tip radius (0.125 m arm + 0.0635 m propeller)
  double half_height = 0.052;  ///< m: from the leg tips (-0.075 m) to the propeller tops (+0.029 m)
  double z_offset = -0.023;    ///< m: centre of the cylinder along body z
};
/// Declares VehicleEnvelope's fields (common/fields.hpp).
void describeFields(VehicleEnvelope& e, FieldList& f);

/// Result of a clearance query.
struct ClearanceResult {
  double distance = 0.0;  ///< m: minimum distance to any obstacle; <= 0 in contact or penetration
  std::string nearest;    ///< source of the nearest obstacle, e.g. "cylinders[3]"; empty if none
};

/// Minimum distance from the vehicle (or a point) to the world's obstacles. The ground is not
/// an obstacle here: the vehicle rests on it at start and landing, and ground contact is judged
/// by the simulator's contact check. A world without obstacles gives +infinity.
class ClearanceQuery {
 public:
  explicit ClearanceQuery(const World& world, const VehicleEnvelope& envelope = {});
  ~ClearanceQuery();
  ClearanceQuery(const ClearanceQuery&) = delete;
  ClearanceQuery& operator=(const ClearanceQuery&) = delete;

  /// Clearance of the vehicle envelope at `position` (body origin) and `attitude`.
  ClearanceResult vehicle(const Eigen::Vector3d& position,
                          const Eigen::Quaterniond& attitude) const;

  /// Clearance of a sphere of `radius` (>= 0) at `point`.
  ClearanceResult sphere(const Eigen::Vector3d& point, double radius) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadsim::worlds

namespace quadsim::worlds {

/// Checks that the start pose (vehicle envelope, level, at rest on the start position) and the
/// goal and waypoints (points) are outside every obstacle. Returns "" when all are free,
/// otherwise a sentence naming the point and the obstacle (and, for a world loaded from a file,
/// their lines: World::source_lines).
std::string startGoalProblem(const World& world, const VehicleEnvelope& envelope = {});

/// startGoalProblem() as bad input: throws InputError("path: problem") when there is one.
void requireClearStartAndGoal(const World& world, const std::string& path,
                              const VehicleEnvelope& envelope = {});

}  // namespace quadsim::worlds
