#include "planner/manager/voxel_map_view.hpp"

#include <array>
#include <vector>

namespace quadsim::planner::manager {

VoxelMapView::VoxelMapView(const map::VoxelMap& map,
                           const std::optional<Eigen::AlignedBox3d>& keep_within)
    : MapView(map.resolution(),
              map.centerOf(map::Index::Zero()) - Eigen::Vector3d::Constant(0.5 * map.resolution())),
      map_(map),
      keep_within_(keep_within) {}

bool VoxelMapView::blocked(const Eigen::Vector3d& p) const {
  return (keep_within_ && !keep_within_->contains(p)) || map_.inflatedOccupied(p);
}

bool VoxelMapView::blockedNearer(const Eigen::Vector3d& p, double clearance) const {
  if (keep_within_ && !keep_within_->contains(p)) return true;
  if (!map_.inflatedOccupied(p)) return false;
  if (map_.obstacleDistance(p) < clearance) return true;
  const double res = map_.resolution();
  const int reach = static_cast<int>(std::floor(clearance / res + 1e-9));
  const map::Index at = map_.toIndex(p);
  for (int z = -reach; z <= reach; ++z)
    for (int y = -reach; y <= reach; ++y)
      for (int x = -reach; x <= reach; ++x)
        if ((x * x + y * y + z * z) * res * res < clearance * clearance &&
            map_.state(map::Index(at + map::Index(x, y, z))) == map::Occupancy::kUnknown)
          return true;
  return false;
}

bool VoxelMapView::unknown(const Eigen::Vector3d& p) const {
  return map_.state(p) == map::Occupancy::kUnknown;
}

void VoxelMapView::blockedBox(const GridFrame& frame, const search::Index& size,
                              std::uint8_t* out) const {
  const search::Index first = firstVoxel(frame);
  map_.inflatedOccupiedBox(first, size, out);
  if (!keep_within_) return;
  // voxel centres outside the box, per axis, then every voxel with one of them
  const Eigen::AlignedBox3d& box = *keep_within_;
  std::array<std::vector<std::uint8_t>, 3> outside;
  for (int a = 0; a < 3; ++a) {
    outside[a].resize(static_cast<size_t>(size[a]));
    for (int j = 0; j < size[a]; ++j) {
      const double c = origin()[a] + (first[a] + j + 0.5) * resolution();
      outside[a][j] = c < box.min()[a] || c > box.max()[a];
    }
  }
  size_t i = 0;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y) {
      const bool out_yz = outside[1][y] || outside[2][z];
      for (int x = 0; x < size.x(); ++x, ++i)
        if (out_yz || outside[0][x]) out[i] = 1;
    }
}

void VoxelMapView::unknownBox(const GridFrame& frame, const search::Index& size,
                              std::uint8_t* out) const {
  map_.unknownBox(firstVoxel(frame), size, out);
}

}  // namespace quadsim::planner::manager
