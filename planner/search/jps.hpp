#pragma once
// 3D jump point search on the 26-connected grid without corner cutting.

#include <cstdint>
#include <vector>

#include "planner/search/search.hpp"

namespace quadsim::planner::search {

/// 3D JPS. Returns paths of A*'s cost (the path holds the jump points; consecutive ones are
/// joined by straight or diagonal runs).
///
/// Pruning rules for grids without corner cutting. A node x reached from p = x - d keeps only
/// its natural successors (d and the directions made of a subset of d's non-zero components)
/// unless a neighbour is forced. Let the lateral directions l be the non-zero combinations of
/// the axes where d is zero. A neighbour on the side l can be reached from p without passing
/// through x unless a cell p + s + l is blocked, s ranging over the voxels of p's move box short
/// of x (s = 0 for a straight move; 0, (dx,0,0), (0,dy,0) for a planar diagonal). So x is a
/// jump point with all 26 successors when, for some l, x + l is free and one of those cells is
/// blocked; a 3D diagonal arrival has no lateral axis and never forces. This is a superset of
/// the forced neighbours, so no optimal path is pruned (the property tests check cost = A*'s).
/// Diagonal runs stop where a run along one of their sub-directions finds a jump point.
class Jps {
 public:
  SearchResult search(const Grid3& grid, const Index& start, const Index& goal,
                      const SearchParams& params = {});

 private:
  bool forced(const Grid3& grid, const Index& p, const Index& x, const Index& d) const;
  /// Runs from `x` along `d`; on finding a jump point writes it to `out` and returns true.
  bool jump(const Grid3& grid, Index x, const Index& d, const Index& goal, Index& out);

  struct Node {
    double g;
    std::int32_t parent;
    std::uint32_t stamp;
    bool closed;
  };
  std::vector<Node> nodes_;
  std::uint32_t generation_ = 0;
};

}  // namespace quadsim::planner::search
