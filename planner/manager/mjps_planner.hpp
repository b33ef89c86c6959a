#pragma once
// The paper's local planner, front end + back end (Alg. 1, Fig. 3): M-JPS finds the guide path,
// the B-spline optimizer takes the initial trajectory out of the obstacles along it, the
// feasibility check and time reallocation bring it within the limits, and a back-end failure
// is fed back to M-JPS (λ raised, the segment re-partitioned) before the next attempt. When the
// straight segment between the ends is free on the grid, it is the guide and no search runs:
// the line-of-sight shortcut of any M-JPS path between them is that segment.

#include <optional>
#include <string>
#include <vector>

#include "planner/manager/planner.hpp"

namespace quadsim::planner::manager {

/// The front end and back end of one vehicle. Keeps its M-JPS (and with it the obstacle and
/// jump point tables) across plans on the same grid: tell it about map changes with
/// frontend().mapChanged(). Not thread-safe.
class MJpsPlanner final : public Planner {
 public:
  /// Throws std::invalid_argument for out-of-range parameters.
  explicit MJpsPlanner(const LocalPlannerParams& params = {});

  std::string name() const override { return "mjps"; }
  /// Plans from `start` to `end` (both states held exactly) on the inflated grid. `initial` is
  /// the trajectory to optimize on the first attempt (for example the colliding part of the
  /// global trajectory, or a straight line); without it, and on later attempts, the initial
  /// trajectory is fitted to the front-end path at reference_speed.
  LocalPlanResult plan(const search::Grid3& grid, const GridFrame& frame,
                       const trajectory::BoundaryState& start, const trajectory::BoundaryState& end,
                       const std::optional<trajectory::UniformBspline>& initial) override;

  /// Tells the front end (its obstacle and jump point tables) what changed.
  void mapChanged(const search::Grid3& grid, const search::Index& lo,
                  const search::Index& hi) override {
    mjps_.mapChanged(grid, lo, hi);
  }

  search::MJps& frontend() { return mjps_; }
  const LocalPlannerParams& params() const { return params_; }

 private:
  double guessSpeed(int attempt) const;  // fraction of max_velocity of a fitted guess

  LocalPlannerParams params_;
  search::MJps mjps_;
};

}  // namespace quadsim::planner::manager
