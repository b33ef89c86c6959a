#pragma once
// Seeded random forest worlds in the style of the EGO-Planner / Fast-Planner forest maps.

#include <cstdint>

#include "worlds/world.hpp"

namespace quadsim::worlds {

/// Parameters of a random forest. The default density, 0.28 pillars per m², is EGO-Planner's
/// random_forest map (200 pillars on 36 m x 20 m).
struct ForestParams {
  std::uint64_t seed = 1;
  double density = 0.28;         ///< pillars per m² of the forest area, [0, 2]
  double length = 30.0;          ///< m, forest extent along x (start at x = 0, goal at x = length)
  double width = 16.0;           ///< m, forest extent along y, centred on y = 0
  double min_diameter = 0.25;    ///< m, pillar diameter range
  double max_diameter = 1.0;     ///< m
  double pillar_height = 4.0;    ///< m: pillars reach above the flight volume's ceiling
  double ring_fraction = 0.05;   ///< rings per pillar (EGO-style circles), [0, 1]
  double free_radius = 1.5;      ///< m: obstacle-free radius around start and goal
  double flight_altitude = 1.2;  ///< m: goal altitude and centre of the rings
  double ceiling = 3.0;          ///< m: top of the flight volume
};

/// Throws std::invalid_argument for out-of-range parameters.
void validate(const ForestParams& params);

/// Generates the forest. Same parameters (seed included) -> identical world. Start is at
/// (0, 0, 0) on the ground facing +x, the goal at (length, 0, flight_altitude); no obstacle
/// comes within `free_radius` of either (measured horizontally for pillars, in 3D for rings).
World randomForest(const ForestParams& params);

}  // namespace quadsim::worlds
