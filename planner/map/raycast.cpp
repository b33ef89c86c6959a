#include "planner/map/raycast.hpp"

#include <cmath>
#include <limits>

namespace quadsim::planner::map {

VoxelRay::VoxelRay(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double resolution) {
  const Eigen::Vector3d a = start / resolution, b = end / resolution;  // in voxel units
  const Eigen::Vector3d d = b - a;
  Index& last = last_;
  for (int i = 0; i < 3; ++i) {
    voxel_[i] = static_cast<int>(std::floor(a[i]));
    last[i] = static_cast<int>(std::floor(b[i]));
    if (d[i] > 0) {
      step_[i] = 1;
      t_delta_[i] = 1.0 / d[i];
      t_max_[i] = (voxel_[i] + 1 - a[i]) / d[i];
    } else if (d[i] < 0) {
      step_[i] = -1;
      t_delta_[i] = -1.0 / d[i];
      t_max_[i] = (voxel_[i] - a[i]) / d[i];
    } else {
      step_[i] = 0;
      t_delta_[i] = t_max_[i] = std::numeric_limits<double>::infinity();
    }
  }
  // every step crosses one face, so the walk takes exactly the Manhattan distance in voxels
  steps_left_ = (last - voxel_).cwiseAbs().sum();
}

void VoxelRay::next() {
  // cross the nearest voxel face, among the axes that have not reached the end voxel (rounding
  // at edges and corners must not step past it)
  int axis = -1;
  for (int i = 0; i < 3; ++i) {
    if (voxel_[i] == last_[i]) continue;
    if (axis < 0 || t_max_[i] < t_max_[axis]) axis = i;
  }
  voxel_[axis] += step_[axis];
  t_max_[axis] += t_delta_[axis];
  --steps_left_;
}

}  // namespace quadsim::planner::map
