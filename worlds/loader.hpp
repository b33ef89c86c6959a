#pragma once
// Strict loading and saving of YAML worlds (schema in worlds/README.md).

#include <string>

#include "worlds/world.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::worlds {

/// m: every coordinate, size and distance of a world lies within ±this
constexpr double kMaxWorldCoordinate = 1e4;
/// deg: every yaw within ±this
constexpr double kMaxYawDeg = 3600;
/// obstacle primitives per world (a ring counts one per segment, a gate four)
constexpr size_t kMaxPrimitives = 20000;
constexpr size_t kMaxWaypoints = 1000;

/// Loads a world file. Throws InputError naming file, line and key for a missing file, a YAML
/// syntax error, an unknown key, a wrong type, NaN/infinity, a non-positive size, an empty
/// interval, a coordinate or size beyond kMaxWorldCoordinate, more than kMaxPrimitives
/// obstacle primitives or kMaxWaypoints waypoints, a start or goal outside the bounds, or a
/// start below the ground.
World loadWorld(const std::string& path);

/// Same as loadWorld on text already read; `file` is used in messages.
World parseWorld(const std::string& text, const std::string& file);

/// The world as YAML in the loader's schema; parseWorld(toYaml(w)) reproduces w.
std::string toYaml(const World& world);

}  // namespace quadsim::worlds
