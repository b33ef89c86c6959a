#pragma once
// Strict loading and saving of YAML worlds (schema in worlds/README.md).

#include <string>

#include "worlds/world.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::worlds {

/// Loads a world file. Throws InputError naming file, line and key for a missing file, a YAML
/// syntax error, an unknown key, a wrong type, NaN/infinity, a non-positive size, an empty
/// interval, or a start or goal outside the bounds.
World loadWorld(const std::string& path);

/// Same as loadWorld on text already read; `file` is used in messages.
World parseWorld(const std::string& text, const std::string& file);

/// The world as YAML in the loader's schema; parseWorld(toYaml(w)) reproduces w.
std::string toYaml(const World& world);

}  // namespace quadsim::worlds
