#pragma once
// The ESDF-based baselines of the paper's Tables I-II: "eni" (ESDF, collision-free
// initialization: the trajectory fitted to an A* path from start to end) and "ei" (ESDF,
// collision-based initialization: the colliding trajectory itself, pushed out by the ESDF's
// gradient). Both build an exact ESDF (map::Esdf) over the plan's grid, optimize with
// optimize::optimizeEsdf() (Fast-Planner's terms and weights), and stretch time when beyond the
// limits, optimizing again where the slower trajectory collides.

#include "planner/manager/planner.hpp"
#include "planner/map/esdf.hpp"
#include "planner/search/astar.hpp"

namespace quadsim::planner::manager {

/// How an ESDF planner initializes its optimization.
enum class EsdfInit {
  kCollisionFree,  ///< ENI: fitted at reference_speed to the A* path (shortcut) start -> end
  kCollisionBased  ///< EI: `initial` (or a straight line at reference_speed)
};

/// An ESDF-based local planner. esdf_ms is the time to build the field over the plan's grid
/// (once per plan: in flight every plan follows a map change, so it stands for the per-update
/// ESDF time of the paper's Table I), frontend_ms the A* time (ENI), optimizer_ms the rest.
class EsdfPlanner final : public Planner {
 public:
  /// Throws std::invalid_argument for out-of-range parameters (LocalPlannerParams::esdf and the
  /// shared ones).
  EsdfPlanner(EsdfInit init, const LocalPlannerParams& params = {});
  std::string name() const override { return init_ == EsdfInit::kCollisionFree ? "eni" : "ei"; }
  LocalPlanResult plan(const search::Grid3& grid, const GridFrame& frame,
                       const trajectory::BoundaryState& start, const trajectory::BoundaryState& end,
                       const std::optional<trajectory::UniformBspline>& initial) override;
  /// The field of the last plan.
  const map::Esdf& esdf() const { return esdf_; }

 private:
  EsdfInit init_;
  LocalPlannerParams params_;
  search::AStar astar_;
  map::Esdf esdf_;
};

}  // namespace quadsim::planner::manager
