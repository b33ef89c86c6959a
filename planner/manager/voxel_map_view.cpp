#include "planner/manager/voxel_map_view.hpp"

namespace quadsim::planner::manager {

MapView voxelMapView(const map::VoxelMap& map) {
  MapView view;
  view.resolution = map.resolution();
  view.origin =
      map.centerOf(map::Index::Zero()) - Eigen::Vector3d::Constant(0.5 * map.resolution());
  view.blocked = [&map](const Eigen::Vector3d& p) { return map.inflatedOccupied(p); };
  view.unknown = [&map](const Eigen::Vector3d& p) {
    return map.state(p) == map::Occupancy::kUnknown;
  };
  view.clearance = [&map](const Eigen::Vector3d& p) { return map.obstacleDistance(p); };
  view.blocked_box = [&map](const search::Index& first, const search::Index& size,
                            std::uint8_t* out) { map.inflatedOccupiedBox(first, size, out); };
  view.unknown_box = [&map](const search::Index& first, const search::Index& size,
                            std::uint8_t* out) { map.unknownBox(first, size, out); };
  return view;
}

}  // namespace quadsim::planner::manager
