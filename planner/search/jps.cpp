#include "planner/search/jps.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <queue>

namespace quadsim::planner::search {
namespace {

struct OpenEntry {
  double f, g;
  std::int32_t node;
  bool operator<(const OpenEntry& o) const { return f > o.f || (f == o.f && g < o.g); }
};

Index signOf(const Index& v) {
  return Index((v.x() > 0) - (v.x() < 0), (v.y() > 0) - (v.y() < 0), (v.z() > 0) - (v.z() < 0));
}

int dims(const Index& d) { return std::abs(d.x()) + std::abs(d.y()) + std::abs(d.z()); }

// calls fn(s) for every combination s of taking or not each non-zero component of d
template <typename Fn>
void forSubOffsets(const Index& d, bool include_zero, bool include_full, Fn&& fn) {
  for (int mx = 0; mx <= (d.x() != 0); ++mx)
    for (int my = 0; my <= (d.y() != 0); ++my)
      for (int mz = 0; mz <= (d.z() != 0); ++mz) {
        const Index s(mx * d.x(), my * d.y(), mz * d.z());
        const bool zero = !mx && !my && !mz, full = s == d;
        if ((zero && !include_zero) || (full && !include_full)) continue;
        fn(s);
      }
}

}  // namespace

bool Jps::forced(const Grid3& grid, const Index& p, const Index& x, const Index& d) const {
  // lateral directions: non-zero combinations over the axes where d is zero
  const bool free_axis[3] = {d.x() == 0, d.y() == 0, d.z() == 0};
  if (!free_axis[0] && !free_axis[1] && !free_axis[2]) return false;
  for (int lx = free_axis[0] ? -1 : 0; lx <= (free_axis[0] ? 1 : 0); ++lx)
    for (int ly = free_axis[1] ? -1 : 0; ly <= (free_axis[1] ? 1 : 0); ++ly)
      for (int lz = free_axis[2] ? -1 : 0; lz <= (free_axis[2] ? 1 : 0); ++lz) {
        if (!lx && !ly && !lz) continue;
        const Index l(lx, ly, lz);
        if (grid.blocked(x + l)) continue;
        bool blocked_behind = false;
        forSubOffsets(d, true, false, [&](const Index& s) {
          blocked_behind = blocked_behind || grid.blocked(p + s + l);
        });
        if (blocked_behind) return true;
      }
  return false;
}

bool Jps::jump(const Grid3& grid, Index x, const Index& d, const Index& goal, Index& out) {
  const bool diagonal = dims(d) >= 2;
  while (true) {
    if (!moveAllowed(grid, x, d)) return false;
    const Index p = x;
    x += d;
    if (x == goal || forced(grid, p, x, d)) {
      out = x;
      return true;
    }
    if (diagonal) {
      // a run along a sub-direction that finds a jump point makes x one
      bool found = false;
      Index ignored;
      forSubOffsets(d, false, false,
                    [&](const Index& s) { found = found || jump(grid, x, s, goal, ignored); });
      if (found) {
        out = x;
        return true;
      }
    }
  }
}

SearchResult Jps::search(const Grid3& grid, const Index& start, const Index& goal,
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
  std::vector<Index> successors;
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    Node& node = nodes_[top.node];
    if (node.closed || top.g > node.g) continue;
    node.closed = true;
    ++result.expansions;
    if (top.node == goal_linear) {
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

    // successors: all directions at the start and at forced nodes, the natural ones otherwise
    const Index x = grid.fromLinear(top.node);
    successors.clear();
    bool all = node.parent < 0;
    Index d = Index::Zero();
    if (!all) {
      d = signOf(x - grid.fromLinear(node.parent));
      all = forced(grid, x - d, x, d);
    }
    if (all) {
      for (const Index& dir : directions26()) successors.push_back(dir);
    } else {
      forSubOffsets(d, false, true, [&](const Index& sub) { successors.push_back(sub); });
    }
    for (const Index& dir : successors) {
      Index y;
      if (!jump(grid, x, dir, goal, y)) continue;
      const long yi = grid.linear(y);
      Node& n = touch(yi);
      if (n.closed) continue;
      const int steps = (y - x).cwiseAbs().maxCoeff();
      const double g = top.g + steps * moveCost(dir);
      if (g < n.g) {
        n.g = g;
        n.parent = top.node;
        open.push({g + octileDistance(y, goal), g, static_cast<std::int32_t>(yi)});
      }
    }
  }
  return finish(SearchStatus::kNoPath);
}

}  // namespace quadsim::planner::search
