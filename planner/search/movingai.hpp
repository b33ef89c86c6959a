#pragma once
// Reader of the Moving AI 3D voxel benchmark (../shared/data/movingai3d/README.md).

#include <string>
#include <vector>

#include "planner/search/grid.hpp"

namespace quadsim::planner::search {

/// One benchmark problem.
struct MovingAiProblem {
  Index start, goal;
  double optimal_length = 0;  ///< 26-connected, costs 1/√2/√3, no corner cutting
};

/// Reads a `.3dmap` file. Throws std::runtime_error naming the file and line on bad input.
Grid3 loadMovingAiMap(const std::string& path);

/// Reads a `.3dscen` file. Throws std::runtime_error naming the file and line on bad input.
std::vector<MovingAiProblem> loadMovingAiScenarios(const std::string& path);

}  // namespace quadsim::planner::search
