#include "planner/search/astar.hpp"

#include <algorithm>
#include <chrono>
#include <limits>

namespace quadsim::planner::search {

const char* toString(SearchStatus s) {
  switch (s) {
    case SearchStatus::kFound:
      return "found";
    case SearchStatus::kNoPath:
      return "no_path";
    case SearchStatus::kStartOccupied:
      return "start_occupied";
    case SearchStatus::kGoalOccupied:
      return "goal_occupied";
    case SearchStatus::kExpansionLimit:
      return "expansion_limit";
    case SearchStatus::kTimeLimit:
      return "time_limit";
  }
  return "unknown";
}

SearchResult AStar::search(const Grid3& grid, const Index& start, const Index& goal,
                           const SearchParams& params) {
  const auto& dirs = directions26();
  return bestFirstSearch(
      grid, start, goal, params, arena_, open_, [] {}, [&] { return octileDistance(start, goal); },
      [&](long x_linear, const SearchArena::Node& node) {
        // every allowed move to a voxel not closed yet, when it is a shorter way there
        const Index p = grid.fromLinear(x_linear);
        for (const Index& d : dirs) {
          if (!moveAllowed(grid, p, d)) continue;
          const Index q = p + d;
          const long qi = grid.linear(q);
          SearchArena::Node& n = arena_.touch(qi);
          if (n.closed) continue;
          const double g = node.g + moveCost(d);
          if (g < n.g) {
            n.g = g;
            n.parent = static_cast<std::int32_t>(x_linear);
            open_.push({g + octileDistance(q, goal), static_cast<float>(g),
                        static_cast<std::int32_t>(qi)});
          }
        }
      });
}

}  // namespace quadsim::planner::search
