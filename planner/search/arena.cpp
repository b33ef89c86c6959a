#include "planner/search/arena.hpp"

#include <algorithm>

namespace quadsim::planner::search {

std::vector<Index> SearchArena::path(const Grid3& grid, long end) const {
  std::vector<Index> out;
  for (long i = end; i >= 0; i = nodes_[i].parent) out.push_back(grid.fromLinear(i));
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace quadsim::planner::search
