#include "planner/search/jps.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planner/search/astar.hpp"
#include "tests/planner/search/movingai_fixture.hpp"
#include "tests/planner/search/random_grids.hpp"

namespace quadsim::planner::search {
namespace {

using test::randomGrid;

TEST(Jps, CostEqualsAStarOn1000RandomMaps) {
  std::mt19937_64 rng(2024);
  AStar astar;
  Jps jps;
  int found = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    Grid3 g = randomGrid(rng, trial % 3);
    const Index& n = g.size();
    const Index s(rng() % n.x(), rng() % n.y(), rng() % n.z()),
        e(rng() % n.x(), rng() % n.y(), rng() % n.z());
    g.setBlocked(s, false);
    g.setBlocked(e, false);
    const SearchResult a = astar.search(g, s, e);
    const SearchResult j = jps.search(g, s, e);
    ASSERT_EQ(a.status, j.status) << "trial " << trial;
    if (a.status != SearchStatus::kFound) continue;
    ++found;
    ASSERT_NEAR(a.cost, j.cost, 1e-9) << "trial " << trial;
    ASSERT_NEAR(pathCost(j.path), j.cost, 1e-9) << "trial " << trial;
    // every run between jump points is free of corner cutting
    for (size_t i = 1; i < j.path.size(); ++i) {
      const Index d = j.path[i] - j.path[i - 1];
      const int m = d.cwiseAbs().maxCoeff();
      const Index unit = d / m;
      ASSERT_EQ(unit * m, d);
      for (int k = 0; k < m; ++k) ASSERT_TRUE(moveAllowed(g, j.path[i - 1] + k * unit, unit));
    }
  }
  EXPECT_GT(found, 700);
}

TEST(Jps, MovingAiSimpleSubset) {
  QUADSIM_REQUIRE_MOVINGAI(base, "Simple");
  const Grid3 grid = loadMovingAiMap(base);
  const auto problems = loadMovingAiScenarios(base + ".3dscen");
  Jps jps;
  for (size_t k = 0; k < problems.size(); k += 500) {
    const SearchResult r = jps.search(grid, problems[k].start, problems[k].goal);
    ASSERT_EQ(r.status, SearchStatus::kFound) << "problem " << k;
    EXPECT_NEAR(r.cost, problems[k].optimal_length, 1e-6) << "problem " << k;
  }
}

}  // namespace
}  // namespace quadsim::planner::search
