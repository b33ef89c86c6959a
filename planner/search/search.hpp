#pragma once
// The front ends' common contract: statuses, parameters, results.

#include <string>
#include <vector>

#include "common/fields.hpp"
#include "planner/search/grid.hpp"

namespace quadsim::planner::search {

/// Outcome of a search.
enum class SearchStatus {
  kFound,
  kNoPath,
  kStartOccupied,
  kGoalOccupied,
  kExpansionLimit,
  kTimeLimit
};
const char* toString(SearchStatus s);

/// Budgets of one search.
struct SearchParams {
  long max_expansions = 5'000'000;  ///< nodes taken from the open list at most (> 0)
  double max_time_ms = 0.0;  ///< wall-clock budget, ms (0: none); checked every 1024 expansions
};
/// Declares SearchParams' fields (common/fields.hpp).
void describeFields(SearchParams& p, FieldList& f);

/// Result of one search.
struct SearchResult {
  SearchStatus status = SearchStatus::kNoPath;
  std::vector<Index> path;  ///< start ... goal (jump points for JPS), empty unless found
  double cost = 0.0;        ///< path cost in voxel units (moves cost 1, √2, √3)
  long expansions = 0;      ///< nodes expanded
  double time_ms = 0.0;     ///< wall time
};

}  // namespace quadsim::planner::search
