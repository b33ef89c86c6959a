#pragma once
// The voxel map as the trajectory manager sees it.

#include <Eigen/Geometry>
#include <optional>

#include "planner/manager/map_view.hpp"
#include "planner/map/voxel_map.hpp"

namespace quadsim::planner::manager {

/// The MapView of a voxel map (kept by reference: it must outlive the view): blocked is the
/// inflated occupancy, unknown the never-observed voxels, clearance the distance to the nearest
/// occupied voxel, and the box reads in bulk. The view's voxels are the map's (its origin is
/// the corner of the map's voxel 0). Unknown space counts as free except where the manager's
/// rules near the vehicle make it blocked (ManagerParams::unknown_near_m).
/// With `keep_within`, points outside that box are blocked too (the world's bounds less the
/// vehicle's radius: local plans and the check ahead keep the vehicle inside them).
class VoxelMapView final : public MapView {
 public:
  explicit VoxelMapView(const map::VoxelMap& map,
                        const std::optional<Eigen::AlignedBox3d>& keep_within = std::nullopt);
  std::uint64_t version() const override { return map_.version(); }
  bool blocked(const Eigen::Vector3d& p) const override;
  bool knowsUnknown() const override { return true; }
  bool unknown(const Eigen::Vector3d& p) const override;
  bool knowsClearance() const override { return true; }
  double clearance(const Eigen::Vector3d& p) const override { return map_.obstacleDistance(p); }
  /// Outside `keep_within`, or within the inflation with an occupied or unknown voxel nearer than
  /// `clearance` (between voxel centres: the side of an obstacle the camera has not seen may be
  /// nearer than the voxels it has).
  bool blockedNearer(const Eigen::Vector3d& p, double clearance) const override;
  void blockedBox(const GridFrame& frame, const search::Index& size,
                  std::uint8_t* out) const override;
  void unknownBox(const GridFrame& frame, const search::Index& size,
                  std::uint8_t* out) const override;

 private:
  const map::VoxelMap& map_;
  std::optional<Eigen::AlignedBox3d> keep_within_;
};

/// VoxelMapView(map, keep_within).
inline VoxelMapView voxelMapView(
    const map::VoxelMap& map,
    const std::optional<Eigen::AlignedBox3d>& keep_within = std::nullopt) {
  return VoxelMapView(map, keep_within);
}

}  // namespace quadsim::planner::manager
