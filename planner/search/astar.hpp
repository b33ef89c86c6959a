#pragma once
// A* on the 26-connected grid without corner cutting, with an octile heuristic.

#include <cstdint>
#include <vector>

#include "planner/search/search.hpp"

namespace quadsim::planner::search {

/// A* search. The arena (g values, parents, open/closed marks) is kept across searches and
/// reset by a generation stamp, so a query costs O(nodes touched), not O(grid size).
class AStar {
 public:
  /// Finds a cheapest path from `start` to `goal`. Ties in f are broken towards larger g.
  SearchResult search(const Grid3& grid, const Index& start, const Index& goal,
                      const SearchParams& params = {});

 private:
  struct Node {
    double g;
    std::int32_t parent;  // linear index of the parent, -1 for the start
    std::uint32_t stamp;  // generation of the search that touched it
    bool closed;
  };
  std::vector<Node> nodes_;
  std::uint32_t generation_ = 0;
};

}  // namespace quadsim::planner::search
