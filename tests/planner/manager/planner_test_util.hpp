#pragma once
// Shared fixtures of the local planner tests: cylinder patches, limits, straight initial
// splines and the sampled safety check.

#include <gtest/gtest.h>

#include <random>

#include "planner/manager/planner.hpp"

namespace quadsim::planner::manager::test {

using search::Grid3;
using search::Index;

// BoundaryState{p, {}, {}} would leave Eigen vectors uninitialized: spell out zeros
inline const Eigen::Vector3d Z = Eigen::Vector3d::Zero();

inline const GridFrame kFrame{Eigen::Vector3d(-1.0, -3.0, 0.0), 0.1};  // x -1..7, y -3..3, z 0..2.5

// full-height cylinders (inflated radius 0.25-0.5 m) between x = 1 and 5, clear of the ends
inline Grid3 forest(int cylinders, unsigned seed) {
  Grid3 g(Index(80, 60, 25));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(1.0, 5.0), uy(-2.0, 2.0), ur(0.25, 0.5);
  for (int placed = 0; placed < cylinders;) {
    const Eigen::Vector2d c(ux(rng), uy(rng));
    const double r = ur(rng);
    if (c.norm() < r + 0.6 || (c - Eigen::Vector2d(6, 0)).norm() < r + 0.6) continue;
    ++placed;
    for (int x = 0; x < 80; ++x)
      for (int y = 0; y < 60; ++y)
        if ((kFrame.centre(Index(x, y, 0)).head<2>() - c).norm() <= r)
          for (int z = 0; z < 25; ++z) g.setBlocked(Index(x, y, z), true);
  }
  return g;
}

inline LocalPlannerParams limits(double vmax, double amax) {
  LocalPlannerParams p;
  p.optimizer.max_velocity = vmax;
  p.optimizer.max_acceleration = amax;
  return p;
}

// the straight line between two states, 20 knot spans of 0.2 s
inline trajectory::UniformBspline straightSpline(const trajectory::BoundaryState& start,
                                                 const trajectory::BoundaryState& end) {
  std::vector<Eigen::Vector3d> line;
  for (int k = 0; k <= 20; ++k)
    line.push_back(start.position + (end.position - start.position) * k / 20.0);
  return trajectory::fitBspline(line, 0.2, start, end);
}

// sampled every 0.01 s: collision-free on the inflated grid and within 1.05x the limits of
// limits(2.0, 3.0)
inline void expectSampledSafe(const Grid3& grid, const trajectory::UniformBspline& s,
                              unsigned seed) {
  for (double t = 0; t <= s.duration(); t += 0.01) {
    ASSERT_FALSE(grid.blocked(kFrame.toIndex(s.position(t)))) << "seed " << seed << " t " << t;
    ASSERT_LE(s.velocity(t).cwiseAbs().maxCoeff(), 1.05 * 2.0) << "seed " << seed;
    ASSERT_LE(s.acceleration(t).cwiseAbs().maxCoeff(), 1.05 * 3.0) << "seed " << seed;
  }
}

}  // namespace quadsim::planner::manager::test
