#include "planner/manager/voxel_map_view.hpp"

#include <array>
#include <vector>

namespace quadsim::planner::manager {

MapView voxelMapView(const map::VoxelMap& map,
                     const std::optional<Eigen::AlignedBox3d>& keep_within) {
  MapView view;
  view.version = map.version();
  view.resolution = map.resolution();
  view.origin =
      map.centerOf(map::Index::Zero()) - Eigen::Vector3d::Constant(0.5 * map.resolution());
  if (keep_within) {
    const Eigen::AlignedBox3d box = *keep_within;
    view.blocked = [&map, box](const Eigen::Vector3d& p) {
      return !box.contains(p) || map.inflatedOccupied(p);
    };
  } else {
    view.blocked = [&map](const Eigen::Vector3d& p) { return map.inflatedOccupied(p); };
  }
  view.unknown = [&map](const Eigen::Vector3d& p) {
    return map.state(p) == map::Occupancy::kUnknown;
  };
  view.clearance = [&map](const Eigen::Vector3d& p) { return map.obstacleDistance(p); };
  const Eigen::Vector3d origin = view.origin;
  const double res = view.resolution;
  const std::optional<Eigen::AlignedBox3d> box = keep_within;
  view.blocked_box = [&map, origin, res, box](const search::Index& first, const search::Index& size,
                                              std::uint8_t* out) {
    map.inflatedOccupiedBox(first, size, out);
    if (!box) return;
    // voxel centres outside the box, per axis, then every voxel with one of them
    std::array<std::vector<std::uint8_t>, 3> outside;
    for (int a = 0; a < 3; ++a) {
      outside[a].resize(static_cast<size_t>(size[a]));
      for (int j = 0; j < size[a]; ++j) {
        const double c = origin[a] + (first[a] + j + 0.5) * res;
        outside[a][j] = c < box->min()[a] || c > box->max()[a];
      }
    }
    size_t i = 0;
    for (int z = 0; z < size.z(); ++z)
      for (int y = 0; y < size.y(); ++y) {
        const bool out_yz = outside[1][y] || outside[2][z];
        for (int x = 0; x < size.x(); ++x, ++i)
          if (out_yz || outside[0][x]) out[i] = 1;
      }
  };
  view.unknown_box = [&map](const search::Index& first, const search::Index& size,
                            std::uint8_t* out) { map.unknownBox(first, size, out); };
  return view;
}

}  // namespace quadsim::planner::manager
