#include "planner/search/path_postprocess.hpp"

#include "planner/map/raycast.hpp"

namespace quadsim::planner::search {

bool lineOfSight(const Grid3& grid, const Index& a, const Index& b) {
  // a grid of unit voxels: centres at index + 0.5
  const Eigen::Vector3d pa = a.cast<double>() + Eigen::Vector3d::Constant(0.5);
  const Eigen::Vector3d pb = b.cast<double>() + Eigen::Vector3d::Constant(0.5);
  map::VoxelRay ray(pa, pb, 1.0);
  while (true) {
    if (grid.blocked(ray.voxel())) return false;
    if (ray.atEnd()) return true;
    ray.next();
  }
}

std::vector<Index> expandPath(const std::vector<Index>& path) {
  std::vector<Index> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (size_t i = 1; i < path.size(); ++i) {
    const Index d = path[i] - path[i - 1];
    const int m = d.cwiseAbs().maxCoeff();
    for (int k = 1; k <= m; ++k) out.push_back(path[i - 1] + (d / m) * k);
  }
  return out;
}

std::vector<Index> dropCollinear(const std::vector<Index>& path) {
  if (path.size() < 3) return path;
  std::vector<Index> out{path.front()};
  for (size_t i = 1; i + 1 < path.size(); ++i) {
    const Eigen::Vector3i u = path[i] - out.back(), v = path[i + 1] - path[i];
    if (u.cross(v) != Eigen::Vector3i::Zero() || u.dot(v) < 0) out.push_back(path[i]);
  }
  out.push_back(path.back());
  return out;
}

std::vector<Index> shortcutPath(const Grid3& grid, const std::vector<Index>& path) {
  const std::vector<Index> full = expandPath(path);
  if (full.size() < 3) return dropCollinear(full);
  std::vector<Index> out{full.front()};
  size_t i = 0;
  while (i + 1 < full.size()) {
    // the farthest point seen from full[i]; the next point is always seen (a free move)
    size_t j = full.size() - 1;
    while (j > i + 1 && !lineOfSight(grid, full[i], full[j])) --j;
    out.push_back(full[j]);
    i = j;
  }
  return dropCollinear(out);
}

double polylineLength(const std::vector<Index>& path) {
  double l = 0;
  for (size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).cast<double>().norm();
  return l;
}

}  // namespace quadsim::planner::search
