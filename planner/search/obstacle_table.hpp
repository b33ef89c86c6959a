#pragma once
// The M-JPS obstacle table: obstacle density around a voxel (eq. 9 of the paper) in O(1).

#include <cstdint>
#include <vector>

#include "planner/search/grid.hpp"

namespace quadsim::planner::search {

/// f_dens(p) of eq. (9): the fraction of the region R around p that is occupied. R is the cube
/// of (2 half_size + 1)³ voxels centred on p, clipped to the grid.
///
/// Reading of the paper: eq. (9) calls Occ(x) "the proportion of the nonobstacle coverage", but
/// the heuristic (1 + λ f_dens) must grow where obstacles crowd for M-JPS to steer away from
/// narrow passages (Fig. 4), so f_dens counts occupied volume; 0 in open space, 1 inside walls.
///
/// A summed-volume table answers each query with eight lookups; after a map change only the
/// table entries that depend on the changed voxels are recomputed.
class ObstacleTable {
 public:
  /// `half_size` in voxels, >= 1. Throws std::invalid_argument otherwise.
  explicit ObstacleTable(int half_size = 3);

  /// Builds the table for `grid`.
  void build(const Grid3& grid);
  /// The voxels in [lo, hi] (inclusive) changed: recomputes the entries that sum over them
  /// (those with every coordinate beyond lo).
  void update(const Grid3& grid, const Index& lo, const Index& hi);

  /// f_dens in [0, 1]; 1 for a voxel outside the grid.
  double density(const Index& p) const;
  int halfSize() const { return half_; }

 private:
  long at(int x, int y, int z) const { return x + sx_ * (y + static_cast<long>(sy_) * z); }
  void fill(const Grid3& grid, const Index& from);

  int half_;
  int sx_ = 0, sy_ = 0, sz_ = 0;  // table size: grid size + 1 per axis
  Index size_ = Index::Zero();
  std::vector<std::int32_t> sum_;  // occupied voxels in [0, x) x [0, y) x [0, z)
};

}  // namespace quadsim::planner::search
