#pragma once
// The local planner interface: one local plan (a front end and a back end with whatever feedback
// joins them) between two states on an inflated search grid, and the registry that makes planners
// by name. The trajectory manager, `quadsim fly`, `sweep`, `tables` and `bench optimizer` take any
// registered planner (`--planner NAME`). Built in: "mjps" (the paper's method), and the baselines
// of its Tables I-II, "ego" (EGO-Planner), "eni" and "ei" (ESDF-based, collision-free and
// collision-based initialization). See planner/manager/README.md for adding one's own.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/map/esdf.hpp"
#include "planner/optimize/bspline_optimizer.hpp"
#include "planner/optimize/ego_optimizer.hpp"
#include "planner/optimize/esdf_optimizer.hpp"
#include "planner/search/mjps.hpp"
#include "planner/trajectory/uniform_bspline.hpp"

namespace quadsim::planner::manager {

/// Where a search grid sits in the world: voxel (0, 0, 0) spans [origin, origin + resolution).
struct GridFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< m
  double resolution = 0.1;                           ///< m per voxel, > 0

  search::Index toIndex(const Eigen::Vector3d& p) const;
  Eigen::Vector3d centre(const search::Index& i) const;
};

/// Parameters of the local planners. `optimizer.max_velocity` / `max_acceleration` are the
/// limits of the whole plan for every planner; `knot_span`, `reference_speed`, `max_attempts`,
/// `max_reallocations` and `search` are shared too. `frontend` and the rest of `optimizer` are
/// M-JPS's, `ego` the EGO baseline's, `esdf` the ENI / EI baselines'.
struct LocalPlannerParams {
  search::MJpsParams frontend;
  search::SearchParams search;
  optimize::OptimizerParams optimizer;
  optimize::EgoParams ego;
  optimize::EsdfOptimizerParams esdf;
  double knot_span = 0.2;         ///< s, t_s of trajectories fitted to a guide path, > 0
  double reference_speed = 0.75;  ///< fraction of max_velocity for fitted guesses, (0, 1];
                                  ///< each attempt after the second 0.7 times slower
  int max_attempts = 4;           ///< M-JPS: back-end attempts, each after the first with λ raised
  /// time reallocations per attempt. Each first tries optimize::rescaleTime(): the optimized
  /// trajectory flown slower, its interior control points kept. M-JPS takes it when it is
  /// collision-free, within the limits, and its shape moved by at most reallocation_tolerance
  /// (optimize::shapeChange(); only the first and last three knot spans can move, not at all
  /// between states at rest); otherwise the spline is refitted through its knots
  /// (optimize::reallocateTime()) and optimized again
  int max_reallocations = 3;
  /// m, >= 0. The shape change an M-JPS reallocation may make without a re-optimization (plus
  /// 1 nm for rounding). 0: only rescales that keep the shape exactly, between states at rest
  /// (a plan from hover to hover); flights, whose ends move, re-optimize. In forest sweeps
  /// 0.02 m let more trajectories pass close to pillars (planner/optimize/README.md)
  double reallocation_tolerance = 0.0;
};
/// Declares LocalPlannerParams' fields (common/fields.hpp).
void describeFields(LocalPlannerParams& p, FieldList& f);

enum class LocalPlanStatus {
  kSuccess,
  kStartOccupied,  ///< the start is inside the inflated map
  kGoalOccupied,   ///< the goal is inside the inflated map
  kNoPath,         ///< the front end found no path (or ran out of budget)
  kCollision,      ///< every attempt left the trajectory in collision
  kInfeasible,     ///< collision-free, but not within the limits after reallocation
};
const char* toString(LocalPlanStatus s);

/// Outcome of one plan, with the statistics of Table I.
struct LocalPlanResult {
  LocalPlanStatus status = LocalPlanStatus::kNoPath;
  std::optional<trajectory::UniformBspline> spline;  ///< on success; on kCollision / kInfeasible
                                                     ///< the last attempt's (not to be flown)
  std::vector<Eigen::Vector3d> guide;                ///< the last front-end path(s), m
  int attempts = 0;                                  ///< back-end attempts made
  int reallocations = 0;                             ///< time reallocations made
  int reoptimizations = 0;  ///< of those, the ones followed by a re-optimization
  int iterations = 0;       ///< solver iterations, all attempts
  int escalations = 0;      ///< times the collision weight was raised, all attempts
  double lambda = 0;        ///< M-JPS: λ of the last front-end search
  /// wall times, ms. total_ms covers the whole plan; frontend_ms the path searches, optimizer_ms
  /// the back end, esdf_ms building the distance field over the plan's grid (planners with a
  /// field only, and only without one from the caller: in flight the manager builds it after
  /// each map update, UpdateReport::esdf_ms; the paper's Table I counts it as mapping time)
  double frontend_ms = 0, optimizer_ms = 0, esdf_ms = 0, total_ms = 0;
  /// M-JPS: jump point runs its searches computed, not found in the jump point table (the
  /// table's work saved shows as fewer of them)
  long runs_computed = 0;
  /// set by the trajectory manager: the plan's grid was the one kept from an earlier plan,
  /// updated where the map changed (ManagerParams::grid_slack_m)
  bool grid_reused = false;
  /// M-JPS: the last optimization (terms, status); its spline is `spline` before the time
  /// reallocations that followed it without a re-optimization
  std::optional<optimize::OptimizerResult> last;
};

/// One local planner: front end + back end. Plans from `start` to `end` (both states held
/// exactly: position, velocity and acceleration) on `grid` (the inflated occupancy; everything
/// outside it is blocked), placed in the world by `frame`. `initial`, when given, is the
/// trajectory to start from (for example the colliding part of the global trajectory); each
/// planner says what it does with it. On kSuccess, `spline` is collision-free on the grid (its
/// control points and its curve sampled every optimizer.guide_step of the control polygon) and
/// within the limits on every axis. Implementations may keep memory across plans (M-JPS's
/// tables); they need not be thread-safe.
class Planner {
 public:
  virtual ~Planner() = default;
  /// The registry name.
  virtual std::string name() const = 0;
  virtual LocalPlanResult plan(const search::Grid3& grid, const GridFrame& frame,
                               const trajectory::BoundaryState& start,
                               const trajectory::BoundaryState& end,
                               const std::optional<trajectory::UniformBspline>& initial) = 0;
  /// Whether the planner optimizes on a Euclidean distance field kept by its caller (eni, ei).
  /// The trajectory manager then rebuilds one after each map update over a box round the
  /// vehicle (ManagerParams::esdf_half_extent_m) and hands it over with useDistanceField().
  virtual bool usesDistanceField() const { return false; }
  /// The field plan() reads from now on; nullptr: plan() builds one over each plan's own grid
  /// (a plan on its own, as in `bench optimizer`).
  virtual void useDistanceField(std::shared_ptr<const map::Esdf> field) { (void)field; }
  /// The caller changed the voxels of `grid` within [lo, hi] (inclusive) since the planner last
  /// saw it, and nothing else: a planner that keeps tables on a grid updates them there only
  /// (M-JPS: its obstacle and jump point tables), so the next plan on the grid reuses the rest.
  /// The default does nothing (tables keyed on the grid's version are then rebuilt).
  virtual void mapChanged(const search::Grid3& grid, const search::Index& lo,
                          const search::Index& hi) {
    (void)grid;
    (void)lo;
    (void)hi;
  }
};

/// Makes a planner from the parameters (throws std::invalid_argument for bad ones).
using PlannerFactory = std::function<std::unique_ptr<Planner>(const LocalPlannerParams&)>;

/// A registry entry.
struct PlannerInfo {
  std::string name;         ///< [a-z0-9_]+, unique
  std::string description;  ///< one line
  PlannerFactory make;
};

/// Adds a planner to the registry (process-wide). Throws std::invalid_argument for an empty or
/// malformed name, a name already taken, or no factory.
void registerPlanner(PlannerInfo info);
/// The registered planners, the built-in ones first (mjps, ego, eni, ei).
std::vector<PlannerInfo> registeredPlanners();
/// The registered names, comma-separated ("mjps, ego, eni, ei").
std::string plannerNameList();
/// Whether `name` is registered.
bool isRegisteredPlanner(const std::string& name);
/// Makes the planner `name`. Throws std::invalid_argument naming the registered planners when
/// there is none of that name, and whatever the factory throws for bad parameters.
std::unique_ptr<Planner> makePlanner(const std::string& name, const LocalPlannerParams& params);

}  // namespace quadsim::planner::manager
