#include "sim/map_evaluation.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include "sim/flight.hpp"
#include "worlds/sdf.hpp"

namespace quadsim::sim {

MapEvaluation evaluateMap(const planner::map::VoxelMap& map, const worlds::World& world,
                          const std::unordered_map<std::uint64_t, int>& returns, int min_frames,
                          double min_z) {
  using planner::map::Index;
  using planner::map::Occupancy;
  const double res = map.resolution();
  const double tolerance = 0.5 * std::sqrt(3.0) * res;
  const Index origin = map.windowOrigin(), size = map.windowSize();
  auto local = [&](const Index& i) {
    const Index l = i - origin;
    return static_cast<size_t>(l.x()) +
           size.x() * (static_cast<size_t>(l.y()) + size.y() * static_cast<size_t>(l.z()));
  };

  // rasterize the true obstacles into the window: signed distance of each voxel centre
  std::vector<float> truth(static_cast<size_t>(size.x()) * size.y() * size.z(),
                           std::numeric_limits<float>::infinity());
  for (const worlds::Primitive& prim : worlds::primitives(world)) {
    Eigen::Vector3d lo, hi;
    worlds::boundingBox(prim, lo, hi);
    const Index a = map.toIndex(lo - Eigen::Vector3d::Constant(tolerance)).cwiseMax(origin);
    const Index b = map.toIndex(hi + Eigen::Vector3d::Constant(tolerance))
                        .cwiseMin(origin + size - Index::Ones());
    for (int z = a.z(); z <= b.z(); ++z)
      for (int y = a.y(); y <= b.y(); ++y)
        for (int x = a.x(); x <= b.x(); ++x) {
          const Index i(x, y, z);
          float& t = truth[local(i)];
          t = std::min(t, static_cast<float>(worlds::signedDistance(prim, map.centerOf(i))));
        }
  }

  // count
  MapEvaluation e;
  const int z0 = std::max(origin.z(), static_cast<int>(std::floor(min_z / res)));
  for (int z = z0; z < origin.z() + size.z(); ++z)
    for (int y = origin.y(); y < origin.y() + size.y(); ++y)
      for (int x = origin.x(); x < origin.x() + size.x(); ++x) {
        const Index i(x, y, z);
        const bool occupied = map.state(i) == Occupancy::kOccupied;
        const float sdf = truth[local(i)];
        if (occupied) {
          ++e.map_occupied;
          if (sdf <= tolerance) ++e.true_positives;
        }
        if (sdf <= tolerance) {
          const auto it = returns.find(packIndex(i));
          if (it != returns.end() && it->second >= min_frames) {
            ++e.observed_surface;
            if (occupied) ++e.detected_surface;
          }
        }
      }
  e.precision = e.map_occupied ? double(e.true_positives) / e.map_occupied : 0.0;
  e.recall = e.observed_surface ? double(e.detected_surface) / e.observed_surface : 0.0;
  return e;
}

}  // namespace quadsim::sim
