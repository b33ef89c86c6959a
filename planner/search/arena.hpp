#pragma once
// The parts A* and JPS share: the node arena reset by generation stamps, the open list's
// entries, path reconstruction, the budget checks and the best-first loop.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <vector>

#include "planner/search/search.hpp"

namespace quadsim::planner::search {

/// Per-voxel search state, kept across searches. prepare() starts a new generation instead of
/// clearing, so a search costs the nodes it touches, not the grid's size.
class SearchArena {
 public:
  struct Node {  // 16 bytes: the arena is touched at random, so its size is its speed
    double g;
    std::int32_t parent;       // linear index of the parent, -1 for the start
    std::uint32_t stamp : 31;  // generation of the search that touched it
    std::uint32_t closed : 1;
  };
  static constexpr std::uint32_t kGenerations = 1u << 31;

  /// Starts a search on a grid of `cells` voxels. The storage only grows (to the largest grid
  /// searched): the nodes of earlier searches, on this grid or another, carry older stamps and
  /// count as unvisited, so a grid of another size (a new local map per plan, in flight) costs
  /// no clearing either.
  void prepare(long cells) {
    if (static_cast<long>(nodes_.size()) < cells)
      nodes_.resize(static_cast<size_t>(cells), Node{0.0, -1, 0, 0});
    if (++generation_ == kGenerations) {
      for (Node& n : nodes_) n.stamp = 0;
      generation_ = 1;
    }
  }
  /// The node, reset to unvisited if this search has not touched it yet.
  Node& touch(long i) {
    Node& n = nodes_[i];
    if (n.stamp != generation_)
      n = Node{std::numeric_limits<double>::infinity(), -1, generation_, 0};
    return n;
  }
  Node& operator[](long i) { return nodes_[i]; }
  /// Starts loading node i into the cache (it is touched soon).
  void prefetch(long i) const { __builtin_prefetch(&nodes_[static_cast<size_t>(i)]); }
  /// The path from the start to `end`, following parents.
  std::vector<Index> path(const Grid3& grid, long end) const;

 private:
  std::vector<Node> nodes_;
  std::uint32_t generation_ = 0;
};

/// An open-list entry (16 bytes: four children fill a cache line). Lowest f first, ties to the
/// larger g, then to the lower node: a total order, so the order entries come out in does not
/// depend on how the list holds them. g is kept in single precision: it only breaks ties and tells
/// stale entries (the node's g in the arena, in double precision, is the one searches compute
/// with).
struct OpenEntry {
  double f;
  float g;
  std::int32_t node;
  /// True when this entry comes out before `o`.
  bool before(const OpenEntry& o) const {
    return f < o.f || (f == o.f && (g > o.g || (g == o.g && node < o.node)));
  }
};

/// The open list: a 4-ary heap kept across searches, so its storage is allocated once. Four
/// children per node halve the levels a pop walks down against a binary heap, and one node's
/// children share a cache line (the list outgrows the caches on large searches).
class OpenList {
 public:
  void clear() {
    heap_.clear();
    has_first_ = false;
  }
  bool empty() const { return !has_first_ && heap_.empty(); }
  const OpenEntry& top() const { return has_first_ ? first_ : heap_.front(); }
  /// An entry that comes out before all others waits beside the heap: in a search the best
  /// successor is often the next node expanded, and then it never enters the heap.
  void push(const OpenEntry& e) {
    if (has_first_) {
      if (e.before(first_)) {
        heapPush(first_);
        first_ = e;
      } else {
        heapPush(e);
      }
    } else if (heap_.empty() || e.before(heap_.front())) {
      first_ = e;
      has_first_ = true;
    } else {
      heapPush(e);
    }
  }
  void pop() {
    if (has_first_)
      has_first_ = false;
    else
      heapPop();
  }

 private:
  void heapPush(const OpenEntry& e) {
    size_t i = heap_.size();
    heap_.push_back(e);
    while (i > 0) {
      const size_t parent = (i - 1) / 4;
      if (!e.before(heap_[parent])) break;
      heap_[i] = heap_[parent];
      i = parent;
    }
    heap_[i] = e;
  }
  void heapPop() {
    const OpenEntry last = heap_.back();
    heap_.pop_back();
    const size_t n = heap_.size();
    if (n == 0) return;
    size_t i = 0;
    while (true) {
      const size_t first = 4 * i + 1;
      if (first >= n) break;
      size_t best = first;
      const size_t end = std::min(first + 4, n);
      for (size_t c = first + 1; c < end; ++c)
        if (heap_[c].before(heap_[best])) best = c;
      if (!heap_[best].before(last)) break;
      heap_[i] = heap_[best];
      i = best;
    }
    heap_[i] = last;
  }

  std::vector<OpenEntry> heap_;
  OpenEntry first_{};  // when has_first_: before every entry of the heap
  bool has_first_ = false;
};

/// Wall clock of one search and its budget checks.
class SearchClock {
 public:
  SearchClock() : start_(std::chrono::steady_clock::now()) {}
  double elapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }
  /// The status that ends the search for lack of budget, or kFound when within budget.
  SearchStatus budget(const SearchResult& r, const SearchParams& p) const {
    if (r.expansions >= p.max_expansions) return SearchStatus::kExpansionLimit;
    if (p.max_time_ms > 0 && (r.expansions & 1023) == 0 && elapsedMs() > p.max_time_ms)
      return SearchStatus::kTimeLimit;
    return SearchStatus::kFound;
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// The best-first loop A* and JPS share: the start and goal checks, the arena's new generation,
/// then `prepare()`, the open list seeded with the start (priority `h_start()`), stale entries
/// skipped, the goal's path, the budgets; `expand(node_linear, node)` pushes the successors of
/// each node taken from the open list.
template <class Prepare, class StartPriority, class Expand>
SearchResult bestFirstSearch(const Grid3& grid, const Index& start, const Index& goal,
                             const SearchParams& params, SearchArena& arena, OpenList& open,
                             Prepare&& prepare, StartPriority&& h_start, Expand&& expand) {
  const SearchClock clock;
  SearchResult result;
  const auto finish = [&](SearchStatus s) {
    result.status = s;
    result.time_ms = clock.elapsedMs();
    return result;
  };
  if (grid.blocked(start)) return finish(SearchStatus::kStartOccupied);
  if (grid.blocked(goal)) return finish(SearchStatus::kGoalOccupied);
  arena.prepare(grid.cellCount());
  prepare();

  open.clear();
  const long s = grid.linear(start), goal_linear = grid.linear(goal);
  arena.touch(s).g = 0.0;
  open.push({h_start(), 0.0f, static_cast<std::int32_t>(s)});
  while (!open.empty()) {
    const OpenEntry top = open.top();
    open.pop();
    SearchArena::Node& node = arena[top.node];
    if (node.closed || top.g > static_cast<float>(node.g)) continue;  // stale entry
    node.closed = 1;
    ++result.expansions;
    if (top.node == goal_linear) {
      result.path = arena.path(grid, top.node);
      result.cost = node.g;
      return finish(SearchStatus::kFound);
    }
    if (const SearchStatus b = clock.budget(result, params); b != SearchStatus::kFound)
      return finish(b);
    expand(top.node, node);
  }
  return finish(SearchStatus::kNoPath);
}

}  // namespace quadsim::planner::search
