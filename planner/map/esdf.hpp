#pragma once
// An exact Euclidean signed distance field (ESDF) over a box of voxels, for the ESDF-based
// baselines (ENI, EI) of the paper's Tables I-II. Built by the Felzenszwalb-Huttenlocher
// 1-D squared-distance transform along x, then y, then z (as Fast-Planner's SDF map does), once
// for the distance of free voxels to the occupied ones and once for the distance of occupied
// voxels to the free ones. The paper's method (M-JPS) needs none.

#include <Eigen/Dense>
#include <cstdint>
#include <vector>

namespace quadsim::planner::map {

/// Signed distance field over a box of `size` voxels of `resolution` m whose voxel (0, 0, 0)
/// has its lower corner at `origin`. Voxel values are the distances between voxel centres,
/// exact (no chamfer approximation), less half a voxel, so that the zero level lies on the faces
/// of the occupied voxels:
///   free voxel:     min over occupied voxels of |c - c_occ| - resolution / 2  (>= resolution / 2)
///   occupied voxel: -(min over free voxels of |c - c_free| - resolution / 2)  (<= -resolution / 2)
/// Space outside the box is not seen: a box without occupied voxels holds kFar everywhere, one
/// without free voxels -kFar.
class Esdf {
 public:
  static constexpr double kFar = 1e4;  ///< m: the distance where nothing lies within the box

  /// Builds the field from `occupied` (size.prod() cells, x fastest, then y, then z; non-zero:
  /// occupied). Throws std::invalid_argument for a non-positive size or resolution. Reuses its
  /// buffers across builds.
  void build(const std::uint8_t* occupied, const Eigen::Vector3i& size,
             const Eigen::Vector3d& origin, double resolution);

  const Eigen::Vector3i& size() const { return size_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  /// The value of voxel i (see the class comment); i must lie in the box.
  double voxelDistance(const Eigen::Vector3i& i) const { return dist_[linear(i)]; }
  /// Trilinear interpolation of the voxel values at `p` (m), between the centres of the eight
  /// voxels around it; points beyond the outermost centres take the value of the nearest
  /// centre plane (the field is extended constant outward). With `gradient`, also the gradient
  /// of that interpolant (1, unitless: m per m), zero along an axis where p is beyond the box.
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;

 private:
  long linear(const Eigen::Vector3i& i) const {
    return i.x() + static_cast<long>(size_.x()) * (i.y() + static_cast<long>(size_.y()) * i.z());
  }
  // squared distances (voxel units) from every voxel to the nearest voxel with site == target
  void transform(const std::uint8_t* occupied, std::uint8_t target, std::vector<double>& out);

  Eigen::Vector3i size_ = Eigen::Vector3i::Zero();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double resolution_ = 0.1;
  std::vector<double> dist_;       // m, the signed field
  std::vector<double> pos_, neg_;  // squared distances of the two transforms
  std::vector<double> f_, d_, z_;  // 1-D transform scratch
  std::vector<int> v_;
};

/// The 1-D squared-distance transform of Felzenszwalb and Huttenlocher ("Distance Transforms
/// of Sampled Functions", 2012): d[q] = min over p of ((q - p)² + f[p]) for q, p in [0, n),
/// in O(n) by the lower envelope of the parabolas rooted at each p. f values at or above
/// `infinity` are no sites. `v` (n ints) and `z` (n + 1 doubles) are scratch.
void distanceTransform1d(const double* f, int n, double infinity, double* d, int* v, double* z);

}  // namespace quadsim::planner::map
