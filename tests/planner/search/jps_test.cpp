#include "planner/search/jps.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planner/search/astar.hpp"
#include "tests/planner/search/movingai_fixture.hpp"

namespace quadsim::planner::search {
namespace {

// seeded random grids: uniform clutter of 0-45 %, pillars (forests) and near-empty maps
Grid3 randomGrid(std::mt19937_64& rng, int kind) {
  const Index size(10 + rng() % 25, 10 + rng() % 25, 3 + rng() % 10);
  Grid3 g(size);
  std::uniform_real_distribution<double> u(0, 1);
  if (kind == 0) {
    const double density = 0.45 * u(rng);
    for (int z = 0; z < size.z(); ++z)
      for (int y = 0; y < size.y(); ++y)
        for (int x = 0; x < size.x(); ++x)
          if (u(rng) < density) g.setBlocked(Index(x, y, z), true);
  } else if (kind == 1) {
    const int pillars = static_cast<int>(rng() % 30);
    for (int k = 0; k < pillars; ++k) {
      const int cx = rng() % size.x(), cy = rng() % size.y(), r = rng() % 3;
      for (int x = cx - r; x <= cx + r; ++x)
        for (int y = cy - r; y <= cy + r; ++y)
          for (int z = 0; z < size.z(); ++z)
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
              g.setBlocked(Index(x, y, z), true);
    }
  } else {
    for (int k = 0; k < 3; ++k)
      g.setBlocked(Index(rng() % size.x(), rng() % size.y(), rng() % size.z()), true);
  }
  return g;
}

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
