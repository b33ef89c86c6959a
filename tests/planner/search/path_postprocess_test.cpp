#include "planner/search/path_postprocess.hpp"

#include <gtest/gtest.h>

#include <random>

#include "planner/search/jps.hpp"

namespace quadsim::planner::search {
namespace {

TEST(PathPostprocess, FreeSpaceBecomesOneSegment) {
  Grid3 g(Index(30, 30, 10));
  Jps jps;
  const SearchResult r = jps.search(g, Index(1, 2, 3), Index(25, 17, 8));
  ASSERT_EQ(r.status, SearchStatus::kFound);
  const std::vector<Index> s = shortcutPath(g, r.path);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(polylineLength(s), (Index(25, 17, 8) - Index(1, 2, 3)).cast<double>().norm(), 1e-12);
}

TEST(PathPostprocess, ShortcutsKeepLineOfSightAndNeverLengthen) {
  std::mt19937_64 rng(4);
  Jps jps;
  int improved = 0, tested = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // pillars in a 40 x 40 x 6 grid
    Grid3 g(Index(40, 40, 6));
    for (int k = 0; k < 25; ++k) {
      const int cx = rng() % 40, cy = rng() % 40, r = 1 + rng() % 3;
      for (int x = cx - r; x <= cx + r; ++x)
        for (int y = cy - r; y <= cy + r; ++y)
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
            for (int z = 0; z < 6; ++z) g.setBlocked(Index(x, y, z), true);
    }
    const Index s(0, rng() % 40, 2), e(39, rng() % 40, 3);
    g.setBlocked(s, false);
    g.setBlocked(e, false);
    const SearchResult r = jps.search(g, s, e);
    if (r.status != SearchStatus::kFound) continue;
    ++tested;
    const std::vector<Index> p = shortcutPath(g, r.path);
    ASSERT_EQ(p.front(), s);
    ASSERT_EQ(p.back(), e);
    for (size_t i = 1; i < p.size(); ++i) ASSERT_TRUE(lineOfSight(g, p[i - 1], p[i])) << trial;
    ASSERT_LE(polylineLength(p), r.cost + 1e-9) << trial;
    if (polylineLength(p) < r.cost - 1e-6) ++improved;
    // no redundant points: no three consecutive points on one line
    for (size_t i = 2; i < p.size(); ++i) {
      const Eigen::Vector3i u = p[i - 1] - p[i - 2], v = p[i] - p[i - 1];
      ASSERT_FALSE(u.cross(v) == Eigen::Vector3i::Zero() && u.dot(v) > 0) << trial;
    }
  }
  EXPECT_GT(tested, 150);
  EXPECT_GT(improved, tested / 2);  // grid paths zig-zag; shortcuts straighten most of them
}

TEST(PathPostprocess, LineOfSightSeesObstacles) {
  Grid3 g(Index(10, 10, 1));
  g.setBlocked(Index(5, 5, 0), true);
  EXPECT_FALSE(lineOfSight(g, Index(0, 5, 0), Index(9, 5, 0)));
  EXPECT_TRUE(lineOfSight(g, Index(0, 4, 0), Index(9, 4, 0)));
  EXPECT_EQ(dropCollinear({Index(0, 0, 0), Index(1, 0, 0), Index(2, 0, 0), Index(2, 1, 0)}).size(),
            3u);
}

}  // namespace
}  // namespace quadsim::planner::search
