#pragma once
// Post-processing of search paths: redundant points dropped, line-of-sight shortcuts.

#include <vector>

#include "planner/search/grid.hpp"

namespace quadsim::planner::search {

/// Whether the straight segment between the centres of voxels a and b passes only through
/// free voxels (3D DDA over the voxels the segment crosses). The grid is the inflated map, so a
/// free segment keeps the vehicle's clearance.
bool lineOfSight(const Grid3& grid, const Index& a, const Index& b);

/// The path with its runs expanded to every voxel (consecutive voxels one move apart).
std::vector<Index> expandPath(const std::vector<Index>& path);

/// Drops points that lie on the straight line between their neighbours.
std::vector<Index> dropCollinear(const std::vector<Index>& path);

/// Greedy line-of-sight shortcuts: from each kept point, jumps to the farthest later point of
/// the (expanded) path that it sees. The result starts and ends like `path`, every segment has
/// line of sight, and it is never longer (Euclidean) than `path`.
std::vector<Index> shortcutPath(const Grid3& grid, const std::vector<Index>& path);

/// Euclidean length of a polyline of voxel centres, in voxels.
double polylineLength(const std::vector<Index>& path);

}  // namespace quadsim::planner::search
