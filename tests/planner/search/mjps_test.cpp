#include "planner/search/mjps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>

#include "planner/search/astar.hpp"
#include "tests/planner/search/random_grids.hpp"

namespace quadsim::planner::search {
namespace {

using test::clutter;

TEST(ObstacleTable, DensityEqualsBruteForceAndFollowsUpdates) {
  std::mt19937_64 rng(11);
  Grid3 g = clutter(rng, 0.3);
  ObstacleTable t(2);
  t.build(g);
  auto brute = [&](const Index& p) {
    int occ = 0, n = 0;
    for (int z = -2; z <= 2; ++z)
      for (int y = -2; y <= 2; ++y)
        for (int x = -2; x <= 2; ++x) {
          const Index q = p + Index(x, y, z);
          if (!g.inside(q)) continue;
          ++n;
          occ += g.blocked(q);
        }
    return double(occ) / n;
  };
  for (int k = 0; k < 300; ++k) {
    const Index p(rng() % g.size().x(), rng() % g.size().y(), rng() % g.size().z());
    ASSERT_NEAR(t.density(p), brute(p), 1e-12);
  }
  // change a block of voxels and update only there
  const Index lo(3, 3, 1), hi(6, 7, 2);
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        g.setBlocked(Index(x, y, z), !g.blocked(Index(x, y, z)));
  t.update(g, lo, hi);
  for (int k = 0; k < 300; ++k) {
    const Index p(rng() % g.size().x(), rng() % g.size().y(), rng() % g.size().z());
    ASSERT_NEAR(t.density(p), brute(p), 1e-12);
  }
  EXPECT_EQ(t.density(Index(-1, 0, 0)), 1.0);
}

// every voxel, after updates of boxes anywhere (corners and faces included, where the cube is
// clipped), for several region sizes
TEST(ObstacleTable, UpdatesOfBoxesAnywhereKeepEveryVoxelExact) {
  for (const int h : {1, 2, 3}) {
    std::mt19937_64 rng(40 + h);
    Grid3 g = clutter(rng, 0.25);
    ObstacleTable t(h);
    t.build(g);
    const Index n = g.size();
    for (int change = 0; change < 25; ++change) {
      Index lo, hi;
      for (int i = 0; i < 3; ++i) {
        lo[i] = change % 5 == 0 ? 0 : static_cast<int>(rng() % n[i]);  // some at the low faces
        hi[i] = std::min(n[i] - 1, lo[i] + static_cast<int>(rng() % 4));
        if (change % 5 == 1) hi[i] = n[i] - 1;  // and some at the high faces
      }
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x)
            g.setBlocked(Index(x, y, z), !g.blocked(Index(x, y, z)));
      t.update(g, lo, hi);
      for (int z = 0; z < n.z(); ++z)
        for (int y = 0; y < n.y(); ++y)
          for (int x = 0; x < n.x(); ++x) {
            int occ = 0, vol = 0;
            for (int c = -h; c <= h; ++c)
              for (int b = -h; b <= h; ++b)
                for (int a = -h; a <= h; ++a) {
                  const Index q(x + a, y + b, z + c);
                  if (!g.inside(q)) continue;
                  ++vol;
                  occ += g.blocked(q);
                }
            ASSERT_EQ(t.density(Index(x, y, z)), double(occ) / vol)
                << "h " << h << " change " << change << " at " << x << " " << y << " " << z;
          }
    }
  }
  EXPECT_THROW(ObstacleTable(0), std::invalid_argument);
  EXPECT_THROW(ObstacleTable(20), std::invalid_argument);
}

// with λ = 0 and the admissible λ_Heur = 2 (eq. 10 is then (D + D_cheb) / 2 <= octile)
TEST(MJps, LambdaZeroEqualsJpsOn1000RandomMaps) {
  std::mt19937_64 rng(5);
  MJpsParams p;
  p.lambda = 0.0;
  p.lambda_heur = 2.0;
  MJps mjps(p);
  Jps jps;
  for (int trial = 0; trial < 1000; ++trial) {
    Grid3 g = clutter(rng, 0.35 * (trial % 4) / 3.0);
    const Index& n = g.size();
    const Index s(rng() % n.x(), rng() % n.y(), rng() % n.z()),
        e(rng() % n.x(), rng() % n.y(), rng() % n.z());
    g.setBlocked(s, false);
    g.setBlocked(e, false);
    const SearchResult a = jps.search(g, s, e), b = mjps.search(g, s, e);
    ASSERT_EQ(a.status, b.status) << trial;
    if (a.status == SearchStatus::kFound) {
      ASSERT_NEAR(a.cost, b.cost, 1e-9) << trial;
    }
  }
}

// vertical cylinders of radius 2.5-5.5 voxels (0.25-0.55 m at 0.1 m, as the local planner's
// benchmark) in a 95 x 80 x 25 box, none within 6 voxels of start (10, 40, 10) or goal (85, 40,
// 10): the forests the planner flies through
Grid3 forest(std::mt19937_64& rng, int cylinders) {
  Grid3 g(Index(95, 80, 25));
  std::uniform_real_distribution<double> ux(20, 80), uy(10, 70), ur(2.5, 5.5);
  for (int placed = 0; placed < cylinders;) {
    const double cx = ux(rng), cy = uy(rng), r = ur(rng);
    if (std::hypot(cx - 10.5, cy - 40.5) < r + 6 || std::hypot(cx - 85.5, cy - 40.5) < r + 6)
      continue;
    ++placed;
    for (int y = 0; y < 80; ++y)
      for (int x = 0; x < 95; ++x)
        if (std::hypot(x + 0.5 - cx, y + 0.5 - cy) <= r)
          for (int z = 0; z < 25; ++z) g.setBlocked(Index(x, y, z), true);
  }
  return g;
}

// M-JPS finds a path whenever A* does, within the bound max(1, 2 / λ_Heur)(1 + λ) of the
// optimum (mjps.cpp), for λ_Heur = 2, the default 1.5 and the greedier 1; on cluttered maps and
// on forests (where, before closed jump points were reopened, goals in plain sight were
// reported unreachable)
TEST(MJps, FindsAPathWhenAStarDoesWithinItsBound) {
  std::mt19937_64 rng(6);
  AStar astar;
  for (const double lambda_heur : {1.0, 1.5, 2.0})  // greedier, the default, admissible at λ 0
    for (const double lambda : {0.5, 1.0}) {
      MJpsParams p;
      p.lambda_heur = lambda_heur;
      p.lambda = lambda;
      p.lambda_max = 4.0;
      MJps mjps(p);
      const double bound = std::max(1.0, 2.0 / lambda_heur) * (1.0 + lambda);
      for (int trial = 0; trial < 300; ++trial) {
        const bool woods = trial % 3 != 0;
        Grid3 g = woods ? forest(rng, trial % 3 == 1 ? 10 : 20) : clutter(rng, 0.25);
        const Index& n = g.size();
        const Index s = woods ? Index(10, 40, 10) : Index(0, n.y() / 2, n.z() / 2);
        const Index e = woods ? Index(85, 40, 10) : Index(n.x() - 1, rng() % n.y(), rng() % n.z());
        g.setBlocked(s, false);
        g.setBlocked(e, false);
        const SearchResult a = astar.search(g, s, e), b = mjps.search(g, s, e);
        ASSERT_EQ(a.status, b.status)
            << "λ_Heur " << lambda_heur << " λ " << lambda << " trial " << trial;
        if (a.status == SearchStatus::kFound) {
          ASSERT_LE(b.cost, bound * a.cost + 1e-9) << trial;
        }
      }
    }
}

// Fig. 4: a short way through a narrow gap and a longer one through open space
TEST(MJps, Figure4NarrowGapVersusOpenSpace) {
  Grid3 g(Index(60, 50, 3));
  for (int x = 25; x < 35; ++x)  // a 10-voxel-thick wall with a one-voxel slit at y = 30
    for (int y = 12; y < 50; ++y)
      for (int z = 0; z < 3; ++z)
        if (y != 30) g.setBlocked(Index(x, y, z), true);
  const Index s(5, 30, 1), e(55, 30, 1);
  MJpsParams zero;
  zero.lambda = 0.0;
  const SearchResult direct = MJps(zero).search(g, s, e);
  ASSERT_EQ(direct.status, SearchStatus::kFound);
  EXPECT_NEAR(direct.cost, 50.0, 1e-9);  // through the gap
  MJps mjps;                             // the default λ
  const SearchResult r = mjps.search(g, s, e);
  ASSERT_EQ(r.status, SearchStatus::kFound);
  bool through_gap = false;
  for (size_t i = 1; i < r.path.size(); ++i) {
    const Index d = r.path[i] - r.path[i - 1];
    const int m = d.cwiseAbs().maxCoeff();
    for (int k = 0; k <= m; ++k) {
      const Index q = r.path[i - 1] + (d / m) * k;
      through_gap = through_gap || (q.x() >= 25 && q.x() < 35 && q.y() >= 12);
    }
  }
  EXPECT_FALSE(through_gap) << "cost " << r.cost;
  EXPECT_GT(r.cost, 55.0);  // the way round the wall's end
}

TEST(MJps, JumpPointTableSavesWorkAndFollowsMapChanges) {
  std::mt19937_64 rng(9);
  Grid3 g = clutter(rng, 0.2);
  const Index s(0, 0, 0), e(g.size() - Index::Ones());
  g.setBlocked(s, false);
  g.setBlocked(e, false);
  MJps mjps;
  const long before = mjps.jps().runsComputed();
  const SearchResult first = mjps.search(g, s, e);
  const long first_work = mjps.jps().runsComputed() - before;
  const SearchResult second = mjps.search(g, s, e);
  const long second_work = mjps.jps().runsComputed() - before - first_work;
  EXPECT_GT(first_work, 0);
  EXPECT_LT(second_work, first_work);  // strictly less: the runs come from the table
  EXPECT_NEAR(first.cost, second.cost, 1e-12);
  // change the map in a box, tell M-JPS, and compare with a planner that starts from scratch
  for (int k = 0; k < 20; ++k) {
    const Index lo(rng() % (g.size().x() - 3), rng() % (g.size().y() - 3), rng() % g.size().z());
    const Index hi = lo + Index(2, 2, 0);
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        g.setBlocked(Index(x, y, lo.z()), !g.blocked(Index(x, y, lo.z())));
    g.setBlocked(s, false);
    g.setBlocked(e, false);
    mjps.mapChanged(g, lo - Index::Ones(), hi + Index::Ones());
    const SearchResult incremental = mjps.search(g, s, e);
    MJps scratch;
    const SearchResult fresh = scratch.search(g, s, e);
    ASSERT_EQ(incremental.status, fresh.status) << k;
    ASSERT_NEAR(incremental.cost, fresh.cost, 1e-9) << k;
    ASSERT_EQ(incremental.path, fresh.path) << k;
  }
}

// the jump point table forgets only the entries a change can reach (per direction, a lattice
// period or two behind the changed box grown by a voxel): on sparse pillar maps, where runs are
// as long as the lattice allows, searches after many small reported changes equal searches
// from scratch, for short and long lattice periods
TEST(MJps, JumpPointTableForgetsWhatAChangeCanReachOnSparseMaps) {
  for (const int lattice : {4, 16, 32}) {
    std::mt19937_64 rng(21 + lattice);
    Grid3 g(Index(72, 60, 14));
    for (int k = 0; k < 12; ++k) {  // pillars, full height
      const int cx = 4 + rng() % 64, cy = 4 + rng() % 52, r = 1 + rng() % 3;
      for (int y = cy - r; y <= cy + r; ++y)
        for (int x = cx - r; x <= cx + r; ++x)
          for (int z = 0; z < 14; ++z) g.setBlocked(Index(x, y, z), true);
    }
    MJpsParams params;
    params.lattice = lattice;
    MJps incremental(params);
    const auto freeVoxel = [&] {
      while (true) {
        const Index p(rng() % 72, rng() % 60, rng() % 14);
        if (!g.blocked(p)) return p;
      }
    };
    int compared = 0;
    for (int change = 0; change < 60; ++change) {
      // a box of 1-3 voxels per axis toggled (blocked voxels freed, free ones blocked)
      const Index lo(rng() % 70, rng() % 58, rng() % 12);
      const Index hi = lo + Index(rng() % 3, rng() % 3, rng() % 3);
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x)
            g.setBlocked(Index(x, y, z), !g.blocked(Index(x, y, z)));
      incremental.mapChanged(g, lo, hi);
      for (int q = 0; q < 3; ++q) {
        const Index s = freeVoxel(), e = freeVoxel();
        const SearchResult a = incremental.search(g, s, e);
        const SearchResult b = MJps(params).search(g, s, e);
        ASSERT_EQ(a.status, b.status) << "lattice " << lattice << " change " << change;
        ASSERT_EQ(a.path, b.path) << "lattice " << lattice << " change " << change;
        ASSERT_EQ(a.expansions, b.expansions) << "lattice " << lattice << " change " << change;
        ++compared;
      }
    }
    EXPECT_EQ(compared, 180);
  }
}

TEST(MJps, RejectsALatticeThatIsNotAPowerOfTwo) {
  for (const int bad : {0, 1, 3, 12, 128}) {
    MJpsParams p;
    p.lattice = bad;
    EXPECT_THROW(MJps{p}, std::invalid_argument) << bad;
  }
  EXPECT_THROW(Jps(6), std::invalid_argument);
  EXPECT_EQ(Jps(32).lattice(), 32);
}

// caches key on the grid's identity, not its address: a new grid in the same storage, with as
// many changes as the old one (the same version number), is searched afresh
TEST(MJps, NewGridAtTheSameAddressIsNotMistakenForTheOld) {
  std::optional<Grid3> slot;
  const Index s(0, 5, 1), e(19, 5, 1);
  auto wall = [&](int x_wall) {  // a wall across the grid with a one-voxel hole at y = 9
    slot.emplace(Index(20, 10, 3));
    for (int y = 0; y < 9; ++y)
      for (int z = 0; z < 3; ++z) slot->setBlocked(Index(x_wall, y, z), true);
    slot->setBlocked(Index(x_wall, 9, 0), true);
    slot->setBlocked(Index(x_wall, 9, 2), true);
  };
  MJps reused;
  wall(10);
  const std::uint64_t first_version = slot->version(), first_id = slot->id();
  ASSERT_EQ(reused.search(*slot, s, e).status, SearchStatus::kFound);
  wall(4);
  ASSERT_EQ(slot->version(), first_version);  // same storage, same number of changes
  EXPECT_NE(slot->id(), first_id);
  const SearchResult again = reused.search(*slot, s, e);
  const SearchResult fresh = MJps().search(*slot, s, e);
  ASSERT_EQ(fresh.status, SearchStatus::kFound);
  EXPECT_EQ(again.path, fresh.path);
  EXPECT_NEAR(again.cost, fresh.cost, 1e-12);
  // a copy changes apart from its original: it is a grid of its own
  const Grid3 copy = *slot;
  EXPECT_NE(copy.id(), slot->id());
}

TEST(MJps, FeedbackRaisesLambdaWithinItsBoundAndResets) {
  Grid3 g(Index(20, 20, 3));
  MJpsParams p;
  p.lambda = 1.0;
  p.lambda_step = 1.5;
  p.lambda_max = 3.0;
  p.lambda_heur = 1.25;
  p.lambda_heur_feedback = 1.75;
  MJps mjps(p);
  EXPECT_DOUBLE_EQ(mjps.lambdaHeur(), 1.25);
  mjps.replanWithHigherLambda(g, Index(0, 0, 0), Index(19, 19, 2));
  EXPECT_DOUBLE_EQ(mjps.lambda(), 2.5);
  EXPECT_DOUBLE_EQ(mjps.lambdaHeur(), 1.75);
  mjps.replanWithHigherLambda(g, Index(0, 0, 0), Index(19, 19, 2));
  EXPECT_DOUBLE_EQ(mjps.lambda(), 3.0);
  mjps.resetLambda();
  EXPECT_DOUBLE_EQ(mjps.lambda(), 1.0);
  EXPECT_DOUBLE_EQ(mjps.lambdaHeur(), 1.25);
  p.lambda = 5.0;
  EXPECT_THROW(MJps{p}, std::invalid_argument);
  p.lambda = 1.0;
  p.lambda_heur_feedback = 0.0;
  EXPECT_THROW(MJps{p}, std::invalid_argument);
  // feedback never makes the search greedier than configured
  p.lambda_heur = 3.0;
  p.lambda_heur_feedback = 2.0;
  MJps cautious(p);
  cautious.replanWithHigherLambda(g, Index(0, 0, 0), Index(19, 19, 2));
  EXPECT_DOUBLE_EQ(cautious.lambdaHeur(), 3.0);
}

}  // namespace
}  // namespace quadsim::planner::search
