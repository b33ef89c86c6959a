#pragma once
// Export of a world to MJCF and composition with the quadrotor model into one MuJoCo model.

#include <string>

#include "worlds/world.hpp"

namespace quadsim::worlds {

/// Name of the MuJoCo geom for primitive `index` of `primitives(world)`: "obstacle_<index>".
std::string obstacleGeomName(size_t index);

/// Collision bits (MuJoCo contype/conaffinity) of the ground and of the obstacles: separate bits
/// let the simulator switch vehicle-obstacle contacts off while nothing is near.
inline constexpr int kGroundContactBit = 1;
inline constexpr int kObstacleContactBit = 2;

/// Name of the ground plane geom.
inline constexpr const char* kGroundGeomName = "ground";

/// MJCF <geom> elements for the ground (if any) and every obstacle primitive.
std::string worldGeomsXml(const World& world);

/// MJCF <asset> children the world geoms use (ground texture and obstacle materials).
std::string worldAssetsXml();

/// Inserts the world's assets and geoms into a vehicle model (the text of models/quadrotor.xml):
/// assets before its first "</asset>", geoms before its last "</worldbody>". Throws
/// std::invalid_argument when the vehicle model lacks those elements.
std::string composeModelXml(const std::string& vehicle_xml, const World& world);

}  // namespace quadsim::worlds
