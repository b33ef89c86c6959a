#include "planner/search/astar.hpp"

#include <gtest/gtest.h>

#include "tests/planner/search/movingai_fixture.hpp"

namespace quadsim::planner::search {
namespace {

// a grid read in bulk: the voxels as given, the version changed once when anything changed
TEST(Grid3, AssignSetsEveryVoxelAndChangesTheVersionOnceIfAnyChanged) {
  Grid3 g(Index(4, 3, 2));
  std::vector<std::uint8_t> cells(static_cast<size_t>(g.cellCount()), 0);
  const std::uint64_t v0 = g.version();
  g.assign(cells.data());
  EXPECT_EQ(g.version(), v0);  // nothing changed
  cells[5] = cells[17] = cells[23] = 1;
  g.assign(cells.data());
  EXPECT_EQ(g.version(), v0 + 1);
  for (long k = 0; k < g.cellCount(); ++k)
    EXPECT_EQ(g.blocked(g.fromLinear(k)), cells[static_cast<size_t>(k)] == 1) << k;
  g.assign(cells.data());
  EXPECT_EQ(g.version(), v0 + 1);
  // the same voxels set one by one: the same cells
  Grid3 h(Index(4, 3, 2));
  for (long k : {5L, 17L, 23L}) h.setBlocked(h.fromLinear(k), true);
  EXPECT_EQ(std::vector<std::uint8_t>(h.data(), h.data() + h.cellCount()), cells);
}

TEST(AStar, StraightAndDiagonalCostsInFreeSpace) {
  Grid3 g(Index(10, 10, 10));
  AStar a;
  SearchResult r = a.search(g, Index(0, 0, 0), Index(5, 0, 0));
  ASSERT_EQ(r.status, SearchStatus::kFound);
  EXPECT_NEAR(r.cost, 5.0, 1e-12);
  r = a.search(g, Index(0, 0, 0), Index(3, 3, 3));
  EXPECT_NEAR(r.cost, 3 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(pathCost(r.path), r.cost, 1e-12);
  EXPECT_EQ(r.path.front(), Index(0, 0, 0));
  EXPECT_EQ(r.path.back(), Index(3, 3, 3));
}

TEST(AStar, NoCornerCutting) {
  // a diagonal step past the edge of a block is not allowed: the path goes around
  Grid3 g(Index(3, 3, 1));
  g.setBlocked(Index(1, 0, 0), true);
  AStar a;
  const SearchResult r = a.search(g, Index(0, 0, 0), Index(1, 1, 0));
  ASSERT_EQ(r.status, SearchStatus::kFound);
  EXPECT_NEAR(r.cost, 2.0, 1e-12);  // up, then right: not the √2 diagonal
}

TEST(AStar, Statuses) {
  Grid3 g(Index(10, 10, 3));
  for (int y = 0; y < 10; ++y)
    for (int z = 0; z < 3; ++z) g.setBlocked(Index(5, y, z), true);  // a wall across the grid
  AStar a;
  EXPECT_EQ(a.search(g, Index(0, 0, 0), Index(9, 9, 2)).status, SearchStatus::kNoPath);
  EXPECT_EQ(a.search(g, Index(5, 1, 1), Index(9, 9, 2)).status, SearchStatus::kStartOccupied);
  EXPECT_EQ(a.search(g, Index(0, 0, 0), Index(5, 2, 2)).status, SearchStatus::kGoalOccupied);
  EXPECT_EQ(a.search(g, Index(0, 0, 0), Index(20, 0, 0)).status,
            SearchStatus::kGoalOccupied);  // outside
  SearchParams tight;
  tight.max_expansions = 3;
  EXPECT_EQ(a.search(g, Index(0, 0, 0), Index(4, 9, 2), tight).status,
            SearchStatus::kExpansionLimit);
  // the arena is reused: a search after the others gives the same answer as a fresh one
  AStar fresh;
  EXPECT_NEAR(a.search(g, Index(0, 0, 0), Index(4, 9, 2)).cost,
              fresh.search(g, Index(0, 0, 0), Index(4, 9, 2)).cost, 1e-12);
}

class MovingAi : public ::testing::TestWithParam<const char*> {};

TEST_P(MovingAi, AStarCostEqualsOptimalLength) {
  QUADSIM_REQUIRE_MOVINGAI(base, GetParam());
  const Grid3 grid = loadMovingAiMap(base);
  const auto problems = loadMovingAiScenarios(base + ".3dscen");
  ASSERT_EQ(problems.size(), 10000u);
  AStar a;
  // a fixed subset spread over the file (the scenarios grow longer towards its end)
  for (size_t k = 0; k < problems.size(); k += 250) {
    const SearchResult r = a.search(grid, problems[k].start, problems[k].goal);
    ASSERT_EQ(r.status, SearchStatus::kFound) << "problem " << k;
    EXPECT_NEAR(r.cost, problems[k].optimal_length, 1e-6) << "problem " << k;
    EXPECT_NEAR(pathCost(r.path), r.cost, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Maps, MovingAi, ::testing::Values("Simple", "Complex"));

TEST(MovingAiReader, ReportsBadFiles) {
  EXPECT_THROW(loadMovingAiMap("/nonexistent.3dmap"), std::runtime_error);
  EXPECT_THROW(loadMovingAiScenarios("/nonexistent.3dscen"), std::runtime_error);
}

}  // namespace
}  // namespace quadsim::planner::search
