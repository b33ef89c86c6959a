#pragma once
// The voxel map as the trajectory manager sees it.

#include <Eigen/Geometry>
#include <optional>

#include "planner/manager/trajectory_manager.hpp"
#include "planner/map/voxel_map.hpp"

namespace quadsim::planner::manager {

/// A MapView of `map` (kept by reference: it must outlive the view): blocked is the inflated
/// occupancy, unknown the never-observed voxels, clearance the distance to the nearest
/// occupied voxel, and the box reads for the local search grids in bulk. The view's voxels are
/// the map's (its origin is the corner of the map's voxel 0). Unknown space counts as free
/// except where the manager's rules near the vehicle make it blocked
/// (ManagerParams::unknown_near_m).
/// With `keep_within`, points outside that box are blocked too (the world's bounds less the
/// vehicle's radius: local plans and the check ahead keep the vehicle inside them).
MapView voxelMapView(const map::VoxelMap& map,
                     const std::optional<Eigen::AlignedBox3d>& keep_within = std::nullopt);

}  // namespace quadsim::planner::manager
