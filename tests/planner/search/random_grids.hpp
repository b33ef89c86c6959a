#pragma once
// Seeded random grids for the search tests: clutter, pillars and near-empty maps.

#include <random>

#include "planner/search/grid.hpp"

namespace quadsim::planner::search::test {

/// Blocks each voxel of `g` with probability `density` (voxels drawn z, y, x order).
inline void scatter(Grid3& g, std::mt19937_64& rng, double density) {
  std::uniform_real_distribution<double> u(0, 1);
  const Index& size = g.size();
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x)
        if (u(rng) < density) g.setBlocked(Index(x, y, z), true);
}

/// A grid of 15-34 x 15-34 x 3-10 voxels, each blocked with probability `density`.
inline Grid3 clutter(std::mt19937_64& rng, double density) {
  const Index size(15 + rng() % 20, 15 + rng() % 20, 3 + rng() % 8);
  Grid3 g(size);
  scatter(g, rng, density);
  return g;
}

/// A grid of 10-34 x 10-34 x 3-12 voxels of one of three kinds: kind 0, uniform clutter of
/// 0-45 %; kind 1, up to 30 vertical pillars of radius 0-2 voxels (forests); else, 3 blocked
/// voxels.
inline Grid3 randomGrid(std::mt19937_64& rng, int kind) {
  const Index size(10 + rng() % 25, 10 + rng() % 25, 3 + rng() % 10);
  Grid3 g(size);
  std::uniform_real_distribution<double> u(0, 1);
  if (kind == 0) {
    scatter(g, rng, 0.45 * u(rng));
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

/// A free voxel of `g` drawn at random and cleared if it was not free.
inline Index freeVoxel(Grid3& g, std::mt19937_64& rng) {
  const Index& n = g.size();
  const Index p(rng() % n.x(), rng() % n.y(), rng() % n.z());
  g.setBlocked(p, false);
  return p;
}

}  // namespace quadsim::planner::search::test
