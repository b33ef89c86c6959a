#pragma once
// The ESDF-based baselines of the paper's Tables I-II: "eni" (ESDF, collision-free
// initialization: the trajectory fitted to an A* path from start to end) and "ei" (ESDF,
// collision-based initialization: the colliding trajectory itself, pushed out by the ESDF's
// gradient). Both optimize on an exact ESDF (map::Esdf) with optimize::optimizeEsdf()
// (Fast-Planner's terms and weights), and stretch time when beyond the limits, optimizing again
// where the slower trajectory collides. In flight the field is the trajectory manager's, rebuilt
// after each map update over a box round the vehicle (as Fast-Planner's SDF map updates its local
// range), and points outside it have no distance cost; a plan on its own builds one over its grid.
// The manager's field holds the map alone, while the plan's grid also blocks unknown space near
// the vehicle (TrajectoryManager's unknown-space rule): each plan builds a second, small field
// over the box of the grid's voxels that are blocked where the shared field is free (grown by
// dist0), and the distance cost takes the nearer of the two, so that the optimizer is pushed off
// what the plan's collision check rejects. Its time counts in the plan's optimizer_ms.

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
/// ESDF time of the paper's Table I), frontend_ms the A* time (ENI), optimizer_ms the rest
/// (with the small field near the vehicle, in flight).
class EsdfPlanner final : public Planner {
 public:
  /// Throws std::invalid_argument for out-of-range parameters (LocalPlannerParams::esdf and the
  /// shared ones).
  EsdfPlanner(EsdfInit init, const LocalPlannerParams& params = {});
  std::string name() const override { return init_ == EsdfInit::kCollisionFree ? "eni" : "ei"; }
  LocalPlanResult plan(const search::Grid3& grid, const GridFrame& frame,
                       const trajectory::BoundaryState& start, const trajectory::BoundaryState& end,
                       const std::optional<trajectory::UniformBspline>& initial) override;
  bool usesDistanceField() const override { return true; }
  void useDistanceField(std::shared_ptr<const map::Esdf> field) override {
    shared_ = std::move(field);
  }
  /// The field of the last plan: the caller's, or the one built over the last plan's grid.
  const map::Esdf& esdf() const { return shared_ ? *shared_ : esdf_; }

 private:
  // builds near_ over the box of the grid's voxels blocked where `field` is free (the manager's
  // rules near the vehicle), grown by dist0; false when there are none
  bool buildNearField(const search::Grid3& grid, const GridFrame& frame, const map::Esdf& field);

  EsdfInit init_;
  LocalPlannerParams params_;
  search::AStar astar_;
  map::Esdf esdf_;                           // built over the plan's grid when shared_ is null
  std::shared_ptr<const map::Esdf> shared_;  // the caller's field
  map::Esdf near_;                           // the plan grid's blocked voxels the caller's
  std::vector<std::uint8_t> near_cells_;     // field lacks (buildNearField())
  Eigen::AlignedBox3d near_box_;
};

}  // namespace quadsim::planner::manager
