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
  const SearchClock clock;
  SearchResult result;
  auto finish = [&](SearchStatus s) {
    result.status = s;
    result.time_ms = clock.elapsedMs();
    return result;
  };
  if (grid.blocked(start)) return finish(SearchStatus::kStartOccupied);
  if (grid.blocked(goal)) return finish(SearchStatus::kGoalOccupied);
  arena_.prepare(grid.cellCount());

  OpenList& open = open_;
  open.clear();
  const long s = grid.linear(start), goal_linear = grid.linear(goal);
  arena_.touch(s).g = 0.0;
  open.push({octileDistance(start, goal), 0.0f, static_cast<std::int32_t>(s)});
  const auto& dirs = directions26();
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    SearchArena::Node& node = arena_[top.node];
    if (node.closed || top.g > static_cast<float>(node.g)) continue;  // stale entry
    node.closed = 1;
    ++result.expansions;
    if (top.node == goal_linear) {
      result.path = arena_.path(grid, top.node);
      result.cost = node.g;
      return finish(SearchStatus::kFound);
    }
    if (const SearchStatus b = clock.budget(result, params); b != SearchStatus::kFound)
      return finish(b);

    const Index p = grid.fromLinear(top.node);
    for (const Index& d : dirs) {
      if (!moveAllowed(grid, p, d)) continue;
      const Index q = p + d;
      const long qi = grid.linear(q);
      SearchArena::Node& n = arena_.touch(qi);
      if (n.closed) continue;
      const double g = node.g + moveCost(d);
      if (g < n.g) {
        n.g = g;
        n.parent = top.node;
        open.push(
            {g + octileDistance(q, goal), static_cast<float>(g), static_cast<std::int32_t>(qi)});
      }
    }
  }
  return finish(SearchStatus::kNoPath);
}

}  // namespace quadsim::planner::search
