#pragma once
// Accuracy of a voxel map against the true world.

#include <cstdint>
#include <unordered_map>

#include "planner/map/voxel_map.hpp"
#include "worlds/world.hpp"

namespace quadsim::sim {

/// Precision and recall of the occupied voxels of a map inside its window, against the true
/// world rasterized into the same grid.
///
/// Ground truth comes from the exact signed distance of each voxel centre to the obstacles.
/// Voxels below `min_z` (the ground and its depth noise) are not evaluated; the ground is not
/// an obstacle.
/// - precision: of the map's occupied voxels, the fraction that touch an obstacle — centre
///   within half a voxel diagonal (0.5 * sqrt(3) * resolution) of it;
/// - recall: of the voxels that touch an obstacle (same test) and were observed — the camera
///   returned depth inside them in at least `min_frames` frames (`returns`: packed voxel index ->
///   frames, from FlightSetup::record_depth_returns; 3 frames is the evidence the default
///   log-odds need to call a voxel occupied) — the fraction the map marks occupied.
struct MapEvaluation {
  double precision = 0, recall = 0;
  long map_occupied = 0, true_positives = 0;        ///< for precision
  long observed_surface = 0, detected_surface = 0;  ///< for recall
};

MapEvaluation evaluateMap(const planner::map::VoxelMap& map, const worlds::World& world,
                          const std::unordered_map<std::uint64_t, int>& returns, int min_frames = 3,
                          double min_z = 0.2);

}  // namespace quadsim::sim
