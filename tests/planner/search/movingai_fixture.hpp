#pragma once
// The Moving AI 3D benchmark subset of ../shared/data/movingai3d, for tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "planner/search/movingai.hpp"

namespace quadsim::planner::search::testing {

/// Path of `name` ("Simple" or "Complex") without extension, or "" when the data is absent.
inline std::string movingAiPath(const std::string& name) {
  const std::string base =
      std::string(QUADSIM_SOURCE_DIR) + "/../shared/data/movingai3d/" + name + ".3dmap";
  return std::filesystem::exists(base) && std::filesystem::exists(base + ".3dscen") ? base : "";
}

}  // namespace quadsim::planner::search::testing

/// Skips the test, saying why, when the benchmark data is not there.
#define QUADSIM_REQUIRE_MOVINGAI(path, name)                                        \
  const std::string path = ::quadsim::planner::search::testing::movingAiPath(name); \
  if (path.empty())                                                                 \
  GTEST_SKIP() << "Moving AI 3D data absent: expected " QUADSIM_SOURCE_DIR          \
                  "/../shared/data/movingai3d/"                                     \
               << name << ".3dmap and .3dscen"
