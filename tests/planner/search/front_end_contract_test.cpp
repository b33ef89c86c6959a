// The contract every front end keeps (A*, JPS, M-JPS), one parameterised suite: the status
// A* gives, valid paths whose cost is their length, A*'s cost where the front end is optimal,
// and after a change told with mapChanged() the results a fresh instance gives.

#include "planner/search/front_end.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planner/search/astar.hpp"
#include "planner/search/mjps.hpp"
#include "tests/planner/search/random_grids.hpp"

namespace quadsim::planner::search {
namespace {

using test::freeVoxel;
using test::randomGrid;

struct Case {
  std::string name;
  std::function<std::unique_ptr<FrontEnd>()> make;
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

std::vector<Case> cases() {
  std::vector<Case> c;
  for (const std::string& name : frontEndNames())
    c.push_back({name, [name] { return makeFrontEnd(name); }});
  c.push_back({"jps_lattice2", [] { return std::make_unique<Jps>(2); }});
  c.push_back({"mjps_lambda0", [] {
                 MJpsParams p;
                 p.lambda = 0;
                 p.lambda_heur = 2;
                 return std::make_unique<MJps>(p);
               }});
  return c;
}

class FrontEndContract : public ::testing::TestWithParam<Case> {};

// the path from start to goal: straight runs along one of the 26 directions, each move allowed
// (free, no corner cutting); its cost is its length
void expectValidPath(const Grid3& g, const Index& s, const Index& e, const SearchResult& r,
                     int trial) {
  ASSERT_FALSE(r.path.empty()) << trial;
  EXPECT_EQ(r.path.front(), s) << trial;
  EXPECT_EQ(r.path.back(), e) << trial;
  double length = 0;
  for (size_t i = 1; i < r.path.size(); ++i) {
    const Index d = r.path[i] - r.path[i - 1];
    const int m = d.cwiseAbs().maxCoeff();
    ASSERT_GT(m, 0) << trial;
    const Index unit = d / m;
    ASSERT_EQ(unit * m, d) << "trial " << trial << ": not along one of the 26 directions";
    for (int k = 0; k < m; ++k)
      ASSERT_TRUE(moveAllowed(g, r.path[i - 1] + k * unit, unit)) << trial;
    length += m * moveCost(unit);
  }
  EXPECT_NEAR(r.cost, length, 1e-9) << trial;
}

TEST_P(FrontEndContract, FindsWhatAStarFindsWithValidPaths) {
  std::mt19937_64 rng(77);
  AStar astar;
  const auto front = GetParam().make();
  int found = 0;
  for (int trial = 0; trial < 600; ++trial) {
    Grid3 g = randomGrid(rng, trial % 3);
    const Index s = freeVoxel(g, rng), e = freeVoxel(g, rng);
    const SearchResult a = astar.search(g, s, e), r = front->search(g, s, e);
    ASSERT_EQ(r.status, a.status) << "trial " << trial;
    if (a.status != SearchStatus::kFound) continue;
    ++found;
    expectValidPath(g, s, e, r, trial);
    if (front->optimal()) {
      ASSERT_NEAR(r.cost, a.cost, 1e-9) << "trial " << trial;
    } else {
      ASSERT_GE(r.cost, a.cost - 1e-9) << "trial " << trial;
    }
  }
  EXPECT_GT(found, 400);
}

TEST_P(FrontEndContract, OccupiedEndsAreReportedAsSuch) {
  Grid3 g(Index(8, 8, 4));
  g.setBlocked(Index(1, 1, 1), true);
  g.setBlocked(Index(6, 6, 2), true);
  const auto front = GetParam().make();
  EXPECT_EQ(front->search(g, Index(1, 1, 1), Index(5, 5, 1)).status, SearchStatus::kStartOccupied);
  EXPECT_EQ(front->search(g, Index(0, 0, 0), Index(6, 6, 2)).status, SearchStatus::kGoalOccupied);
  const SearchResult same = front->search(g, Index(2, 3, 1), Index(2, 3, 1));
  EXPECT_EQ(same.status, SearchStatus::kFound);
  EXPECT_EQ(same.cost, 0);
}

TEST_P(FrontEndContract, BudgetsEndTheSearch) {
  std::mt19937_64 rng(3);
  Grid3 g(Index(40, 40, 8));
  test::scatter(g, rng, 0.2);
  g.setBlocked(Index(0, 0, 0), false);
  g.setBlocked(Index(39, 39, 7), false);
  SearchParams one;
  one.max_expansions = 1;
  const auto front = GetParam().make();
  const SearchResult r = front->search(g, Index(0, 0, 0), Index(39, 39, 7), one);
  EXPECT_EQ(r.status, SearchStatus::kExpansionLimit);
  EXPECT_TRUE(r.path.empty());
}

// a search after blocking and freeing voxels in a box, told with mapChanged(), gives what a
// fresh front end gives on the changed grid (its caches updated exactly)
TEST_P(FrontEndContract, AfterMapChangedItSearchesAsAFreshOne) {
  std::mt19937_64 rng(19);
  const auto front = GetParam().make();
  for (int trial = 0; trial < 150; ++trial) {
    Grid3 g = randomGrid(rng, trial % 2);
    const Index s = freeVoxel(g, rng), e = freeVoxel(g, rng);
    front->search(g, s, e);  // fills its caches
    for (int round = 0; round < 3; ++round) {
      const Index& n = g.size();
      const Index lo(rng() % n.x(), rng() % n.y(), rng() % n.z());
      const Index hi = (lo + Index(rng() % 4, rng() % 4, rng() % 3)).cwiseMin(n - Index::Ones());
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x) g.setBlocked(Index(x, y, z), rng() % 2 == 0);
      g.setBlocked(s, false);
      g.setBlocked(e, false);
      front->mapChanged(g, lo, hi);
      const SearchResult r = front->search(g, s, e), fresh = GetParam().make()->search(g, s, e);
      ASSERT_EQ(r.status, fresh.status) << "trial " << trial << " round " << round;
      ASSERT_NEAR(r.cost, fresh.cost, 1e-9) << "trial " << trial << " round " << round;
      ASSERT_EQ(r.path, fresh.path) << "trial " << trial << " round " << round;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(AllFrontEnds, FrontEndContract, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

TEST(FrontEnd, MakeFrontEndRefusesUnknownNames) {
  EXPECT_THROW(makeFrontEnd("dijkstra"), std::invalid_argument);
  for (const std::string& name : frontEndNames()) EXPECT_EQ(makeFrontEnd(name)->name(), name);
}

}  // namespace
}  // namespace quadsim::planner::search
