#pragma once
// Reader of the Moving AI 3D voxel benchmark (../shared/data/movingai3d/README.md).

#include <stdexcept>
#include <string>
#include <vector>

#include "planner/search/grid.hpp"

namespace quadsim::planner::search {

/// A malformed Moving AI file. what() reads "FILE:LINE: problem".
class MovingAiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// voxels: the largest map read (each side at most 4096, 2^30 voxels in all)
constexpr long kMaxMovingAiVoxels = 1L << 30;

/// One benchmark problem.
struct MovingAiProblem {
  Index start, goal;
  double optimal_length = 0;  ///< 26-connected, costs 1/√2/√3, no corner cutting
};

/// Reads a `.3dmap` file. Throws MovingAiError naming the file and line for a missing file,
/// bad syntax, a voxel outside the map or a map beyond kMaxMovingAiVoxels.
Grid3 loadMovingAiMap(const std::string& path);

/// Reads a `.3dscen` file. Throws MovingAiError naming the file and line on bad input (problems
/// with negative coordinates among it; whether they lie inside the map is the caller's check).
std::vector<MovingAiProblem> loadMovingAiScenarios(const std::string& path);

}  // namespace quadsim::planner::search
