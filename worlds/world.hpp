#pragma once
// The world description: ground, obstacles, start pose and mission goal. Immutable during a run.

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace quadsim::worlds {

/// Axis-aligned box rotated by `yaw_deg` about z.
struct Box {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d size = Eigen::Vector3d::Ones();    ///< full extents, m (> 0)
  double yaw_deg = 0.0;                              ///< deg
};

/// Vertical cylinder (a tree trunk or pillar) from z_min to z_max.
struct Cylinder {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< m, x-y of the axis
  double radius = 0.25;                              ///< m (> 0)
  double z_min = 0.0;                                ///< m
  double z_max = 3.0;                                ///< m (> z_min)
};

struct Sphere {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m
  double radius = 0.5;                               ///< m (> 0)
};

/// Vertical ring (a circular gate to fly through): the torus of centre-line radius `radius` and
/// tube radius `thickness`, whose axis points horizontally along heading `yaw_deg`.
/// Approximated by `segments` capsules along the centre line (MuJoCo and FCL lack tori).
struct Ring {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m
  double radius = 0.8;                               ///< m (> thickness)
  double thickness = 0.05;                           ///< tube radius, m (> 0)
  double yaw_deg = 0.0;                              ///< deg: heading of the ring's axis
  int segments = 16;                                 ///< capsules used (>= 6)
};

/// Rectangular gate: a frame of four bars around a width x height opening, facing `yaw_deg`.
struct Gate {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< m, centre of the opening
  double width = 1.2;                                ///< m, opening width (> 0)
  double height = 1.2;                               ///< m, opening height (> 0)
  double bar = 0.08;                                 ///< m, bar thickness (> 0)
  double yaw_deg = 0.0;                              ///< deg: heading the gate faces
};

/// Wall between two ground points, from z_min up to z_min + height.
struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< m
  Eigen::Vector2d to = Eigen::Vector2d::UnitX();   ///< m (distinct from `from`)
  double height = 2.5;                             ///< m (> 0)
  double thickness = 0.2;                          ///< m (> 0)
  double z_min = 0.0;                              ///< m
};

/// A simple shape in the world frame, the common form all obstacles are exported through.
struct Primitive {
  enum class Type { kBox, kCylinder, kSphere, kCapsule };
  Type type = Type::kBox;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            ///< centre, m
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  ///< w-first like MuJoCo
  /// box: half extents; cylinder/capsule: (radius, half length along local z, 0); sphere: (r,0,0)
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string source;  ///< which obstacle it came from, e.g. "cylinders[3]"
};

/// A world. Units SI, frame ENU z-up.
struct World {
  std::string name = "world";
  bool ground = true;                     ///< a ground plane at z = 0
  Eigen::Vector3d bounds_min{-5, -5, 0};  ///< m: the flight volume, for planning and drawing
  Eigen::Vector3d bounds_max{5, 5, 3};
  Eigen::Vector3d start_position{0, 0, 0};  ///< m: where the vehicle rests at start (z of its feet)
  double start_yaw_deg = 0.0;               ///< deg
  std::optional<Eigen::Vector3d> goal;      ///< m: mission goal
  std::vector<Eigen::Vector3d> waypoints;   ///< m: intermediate waypoints before the goal
  double time_limit_s = 120.0;              ///< s: a mission longer than this is a timeout

  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  std::vector<Sphere> spheres;
  std::vector<Ring> rings;
  std::vector<Gate> gates;
  std::vector<Wall> walls;

  /// Where the parts came from: the 1-based line of "start", "goal", "waypoints[i]" and each
  /// obstacle ("cylinders[3]") in the file the world was loaded from; empty for worlds built in
  /// code (random forests).
  std::map<std::string, int> source_lines;
};

/// All obstacles (not the ground) as primitives.
std::vector<Primitive> primitives(const World& world);

/// The mission's points in order: waypoints, then the goal (empty when neither is given).
std::vector<Eigen::Vector3d> missionPoints(const World& world);

}  // namespace quadsim::worlds
