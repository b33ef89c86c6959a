#include "planner/search/astar.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <queue>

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

namespace {

struct OpenEntry {
  double f, g;
  std::int32_t node;
  bool operator<(const OpenEntry& o) const {  // priority_queue is a max-heap: invert
    return f > o.f || (f == o.f && g < o.g);
  }
};

}  // namespace

SearchResult AStar::search(const Grid3& grid, const Index& start, const Index& goal,
                           const SearchParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchResult result;
  auto finish = [&](SearchStatus s) {
    result.status = s;
    result.time_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return result;
  };
  if (grid.blocked(start)) return finish(SearchStatus::kStartOccupied);
  if (grid.blocked(goal)) return finish(SearchStatus::kGoalOccupied);

  // arena: new generation instead of clearing
  if (static_cast<long>(nodes_.size()) != grid.cellCount()) {
    nodes_.assign(static_cast<size_t>(grid.cellCount()), Node{0.0, -1, 0, false});
    generation_ = 0;
  }
  if (++generation_ == 0) {
    for (Node& n : nodes_) n.stamp = 0;
    generation_ = 1;
  }
  auto touch = [&](long i) -> Node& {
    Node& n = nodes_[i];
    if (n.stamp != generation_)
      n = Node{std::numeric_limits<double>::infinity(), -1, generation_, false};
    return n;
  };

  std::priority_queue<OpenEntry> open;
  const long s = grid.linear(start), goal_linear = grid.linear(goal);
  touch(s).g = 0.0;
  open.push({octileDistance(start, goal), 0.0, static_cast<std::int32_t>(s)});
  const auto& dirs = directions26();
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    Node& node = nodes_[top.node];
    if (node.closed || top.g > node.g) continue;  // stale entry
    node.closed = true;
    ++result.expansions;
    if (top.node == goal_linear) {
      // path: walk the parents back
      for (std::int32_t i = top.node; i >= 0; i = nodes_[i].parent)
        result.path.push_back(grid.fromLinear(i));
      std::reverse(result.path.begin(), result.path.end());
      result.cost = node.g;
      return finish(SearchStatus::kFound);
    }
    if (result.expansions >= params.max_expansions) return finish(SearchStatus::kExpansionLimit);
    if (params.max_time_ms > 0 && (result.expansions & 1023) == 0 &&
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() >
            params.max_time_ms)
      return finish(SearchStatus::kTimeLimit);

    const Index p = grid.fromLinear(top.node);
    for (const Index& d : dirs) {
      if (!moveAllowed(grid, p, d)) continue;
      const Index q = p + d;
      const long qi = grid.linear(q);
      Node& n = touch(qi);
      if (n.closed) continue;
      const double g = top.g + moveCost(d);
      if (g < n.g) {
        n.g = g;
        n.parent = top.node;
        open.push({g + octileDistance(q, goal), g, static_cast<std::int32_t>(qi)});
      }
    }
  }
  return finish(SearchStatus::kNoPath);
}

}  // namespace quadsim::planner::search
