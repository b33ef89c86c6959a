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
/// The table keeps each voxel's count of occupied voxels in its cube (two bytes per voxel), so a
/// query is one lookup. Counting is a separable box sum: along x, then y, then z, each pass
/// adding 2h + 1 rows of the one before (vectorized; a build slides the window along y and z
/// instead, adding the row entering it and taking away the one leaving). A build counts every
/// voxel; after a change only the voxels whose cube holds a changed voxel (the box grown by h)
/// are counted again.
/// (Earlier versions kept a summed-volume table: eight scattered lookups per query, and an
/// update had to recompute every entry beyond the change's low corner, up to the whole table.)
class ObstacleTable {
 public:
  /// `half_size` in voxels, in [1, 19] (counts fit two bytes). Throws std::invalid_argument
  /// otherwise.
  explicit ObstacleTable(int half_size = 3);

  /// Builds the table for `grid`.
  void build(const Grid3& grid);
  /// The voxels in [lo, hi] (inclusive) changed: counts again the voxels within half_size of
  /// the box.
  void update(const Grid3& grid, const Index& lo, const Index& hi);

  /// f_dens in [0, 1]; 1 for a voxel outside the grid.
  double density(const Index& p) const;
  int halfSize() const { return half_; }

 private:
  /// Counts the voxels of [lo, hi] (clipped to the grid) from the grid.
  void count(const Grid3& grid, Index lo, Index hi);
  /// out line j = the sum of in lines j - h .. j + h (those among 0 .. count - 1), lines of
  /// `len` values one after the other (build's passes along y and z).
  template <typename In>
  static void slide(const In* in, std::uint16_t* out, size_t len, int count, int h);

  int half_;
  Index size_ = Index::Zero();
  std::vector<std::uint16_t> count_;     // per voxel, the grid's order
  std::vector<std::uint8_t> along_x_;    // the passes' sums (scratch): along x,
  std::vector<std::uint16_t> along_xy_;  // then along x and y
};

}  // namespace quadsim::planner::search
