#pragma once
// The front ends behind one interface: a grid search from a start voxel to a goal voxel (A*,
// JPS, M-JPS), with the caches it keeps across searches told what changed.

#include <memory>
#include <string>
#include <vector>

#include "planner/search/search.hpp"

namespace quadsim::planner::search {

/// A front end. Implementations: AStar, Jps (octile heuristic), MJps (eq. 10's heuristic).
/// Not thread-safe; one instance per user.
class FrontEnd {
 public:
  virtual ~FrontEnd() = default;
  /// "astar", "jps" or "mjps".
  virtual const char* name() const = 0;
  /// A path from `start` to `goal` on the 26-connected grid without corner cutting; kFound with
  /// the path (its corners, or jump points, from start to goal) and its cost, or why not.
  virtual SearchResult search(const Grid3& grid, const Index& start, const Index& goal,
                              const SearchParams& params = {}) = 0;
  /// The voxels in [lo, hi] (inclusive) are all that changed on `grid` since the last search
  /// on it: caches kept across searches are updated there only. The default keeps none.
  virtual void mapChanged(const Grid3& grid, const Index& lo, const Index& hi) {
    (void)grid, (void)lo, (void)hi;
  }
  /// Whether its paths are cheapest ones (their cost equals A*'s).
  virtual bool optimal() const = 0;
};

/// The front ends by name: "astar", "jps", "mjps" (default parameters). Throws
/// std::invalid_argument for another name.
std::unique_ptr<FrontEnd> makeFrontEnd(const std::string& name);
/// The names makeFrontEnd() takes.
std::vector<std::string> frontEndNames();

}  // namespace quadsim::planner::search
