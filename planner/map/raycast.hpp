#pragma once
// 3D DDA (Amanatides & Woo): the voxels a segment passes through, in order.

#include <Eigen/Dense>

namespace quadsim::planner::map {

/// Global voxel index: floor(p / resolution) per axis.
using Index = Eigen::Vector3i;

/// Walks the voxels crossed by the segment from `start` to `end` (world metres) on a grid of
/// cubes of side `resolution`, beginning with the voxel of `start` and ending with the voxel
/// of `end`. Each voxel the open segment passes through is visited exactly once.
class VoxelRay {
 public:
  VoxelRay(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double resolution);

  /// The current voxel.
  const Index& voxel() const { return voxel_; }
  /// Whether the current voxel is the one containing `end`.
  bool atEnd() const { return steps_left_ == 0; }
  /// Advances to the next voxel along the segment. Call only when !atEnd().
  void next();

 private:
  Index voxel_, step_, last_;
  Eigen::Vector3d t_max_, t_delta_;
  int steps_left_ = 0;
};

}  // namespace quadsim::planner::map
