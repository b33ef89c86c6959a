#pragma once
// A* on the 26-connected grid without corner cutting, with an octile heuristic.

#include <cstdint>
#include <vector>

#include "planner/search/arena.hpp"
#include "planner/search/front_end.hpp"
#include "planner/search/search.hpp"

namespace quadsim::planner::search {

/// A* search. The arena (g values, parents, open/closed marks) is kept across searches and
/// reset by a generation stamp, so a query costs O(nodes touched), not O(grid size).
class AStar final : public FrontEnd {
 public:
  const char* name() const override { return "astar"; }
  bool optimal() const override { return true; }
  /// Finds a cheapest path from `start` to `goal`. Ties in f are broken towards larger g.
  SearchResult search(const Grid3& grid, const Index& start, const Index& goal,
                      const SearchParams& params = {}) override;

 private:
  SearchArena arena_;
  OpenList open_;
};

}  // namespace quadsim::planner::search
