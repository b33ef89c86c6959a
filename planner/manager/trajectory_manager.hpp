#pragma once
// The global trajectory manager (Fig. 1-2, eq. 1-2 of the paper): flies the global trajectory,
// checks the part ahead against the map at each replan, and replaces only the colliding part
// with a local plan whose ends keep position, velocity and acceleration continuous.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "planner/manager/map_view.hpp"
#include "planner/manager/planner.hpp"
#include "planner/trajectory/min_snap.hpp"

namespace quadsim::planner::manager {

/// Anything that can be flown: a duration and derivatives 0-3 at a time in [0, duration()].
class TrajectoryPiece {
 public:
  virtual ~TrajectoryPiece() = default;
  virtual double duration() const = 0;
  virtual Eigen::Vector3d evaluate(double t, int order) const = 0;
};

/// What a stretch of the flown trajectory is.
enum class PieceKind { kGlobal, kLocal, kBrake, kHold };
const char* toString(PieceKind k);

/// One stretch of the timeline: [start, end) in manager time flies `source` from `offset`.
struct TimelinePiece {
  double start = 0, end = 0;  ///< s
  std::shared_ptr<const TrajectoryPiece> source;
  double offset = 0;  ///< source time at `start`
  PieceKind kind = PieceKind::kGlobal;
};

/// The flown trajectory: consecutive pieces. Beyond the last piece it holds the final point.
class Timeline {
 public:
  void clear() { pieces_.clear(); }
  void append(std::shared_ptr<const TrajectoryPiece> source, PieceKind kind, double offset = 0,
              double length = -1);
  /// Replaces [from, to) by `source` (its whole duration): the pieces after `to` move by
  /// source->duration() - (to - from). to = +inf drops everything after `from`.
  void replace(double from, double to, std::shared_ptr<const TrajectoryPiece> source,
               PieceKind kind);
  /// The pieces from `from` on, cut at `from` and moved to start at `at` (for resuming).
  std::vector<TimelinePiece> tail(double from) const;
  void appendPieces(const std::vector<TimelinePiece>& pieces, double at);

  Eigen::Vector3d evaluate(double t, int order) const;
  /// The piece flown at t (before the start: the first; beyond the end: the last). Not empty.
  const TimelinePiece& pieceAt(double t) const;
  /// The kind of the piece flown at t (beyond the end: the last piece's).
  PieceKind kindAt(double t) const;
  double startTime() const { return pieces_.empty() ? 0 : pieces_.front().start; }
  double endTime() const { return pieces_.empty() ? 0 : pieces_.back().end; }
  const std::vector<TimelinePiece>& pieces() const { return pieces_; }
  trajectory::BoundaryState state(double t) const {
    return {evaluate(t, 0), evaluate(t, 1), evaluate(t, 2)};
  }
  void setStart(double t0);  ///< moves every piece so that the timeline starts at t0

 private:
  std::vector<TimelinePiece> pieces_;
};

struct ManagerParams {
  /// the local planner, by registry name (makePlanner(); "mjps", "ego", "eni", "ei" or one's own)
  std::string name = "mjps";
  LocalPlannerParams local;
  double horizon_s = 3.0;      ///< s of trajectory ahead of t_cur checked at each replan
  double check_step_s = 0.02;  ///< s between collision-check samples
  double lead_s = 0.25;        ///< s: a replaced part starts at least this far ahead (latency)
  /// s of free trajectory kept before a collision, and required after it: the local part
  /// spans them, so they are its room to turn away and back at speed (README.md, "Pace")
  double margin_before_s = 1.0;
  double margin_after_s = 1.2;
  double emergency_time_s = 2.0;  ///< s: a collision this close with no plan brakes to a stop
  /// m: ... unless the trajectory, up to emergency_time_s ahead, stays this far from every
  /// occupied and every unobserved voxel (between voxel centres; MapView::blockedNearer), out
  /// of the unknown space the manager blocks and within the bounds: it only crosses the outer
  /// part of the inflated margin, as when an obstacle it was planned round is seen a voxel
  /// thicker; it is then kept (kKeptInMargin) and planned again at the next update. Above the
  /// map's inflation radius the vehicle always brakes
  double brake_clearance_m = 0.35;
  double box_margin_m = 3.5;        ///< m: the search grid spans the colliding part plus this
                                    ///< (and twice this when no path lies within)
  double z_min = 0.3, z_max = 3.0;  ///< m: altitude band of local plans (grid outside: blocked)
  /// m: unknown space (MapView::unknown) closer than this to the vehicle counts as blocked
  /// (beyond unknown_clear_m, where the camera cannot see): the vehicle never flies into space
  /// it has not seen within its stopping distance; farther away unknown counts as free
  double unknown_near_m = 1.5;
  double unknown_clear_m = 0.5;
  /// m: there, a point also counts as blocked when unknown space lies within this distance of
  /// it, so that the whole vehicle stays in space it has seen (unknown space is not inflated as
  /// obstacles are: the side of a pillar the camera never saw is unknown voxels next to free
  /// ones, and without this a trajectory may pass it closer than the vehicle's radius, 0.19 m).
  /// Approximated by a cube: unknown voxels within ceil(r / resolution) voxels of the point's
  /// voxel along every axis. 0: only the point's own voxel
  double unknown_radius_m = 0.19;
  /// m: a vehicle (or a plan's start) inside the inflated map may move this far within it, to
  /// points no closer to the obstacle than it is (MapView::clearance), so that it can leave
  double start_clear_m = 0.3;
  /// m: local search grids span the global trajectory's altitudes plus this much above and
  /// below (within [z_min, z_max]): climbing or descending far takes the vehicle out of its
  /// camera's view (±29° vertically), where it flies into space it has not seen
  double vertical_margin_m = 0.8;
  /// m: planners that optimize on a distance field (Planner::usesDistanceField(): eni, ei) get one
  /// rebuilt after each map update over the vehicle's position ± this horizontally, and the local
  /// plans' altitude band (Fast-Planner's local update range, 5.5 m)
  double esdf_half_extent_m = 5.5;
  /// m: a local plan's search grid is made this much larger than its box on each side
  /// horizontally and kept; later plans whose boxes fit it (with at most twice this to spare on
  /// each side, and the same altitudes) plan on it again, updated where the map changed, so
  /// that the planner's tables on it carry over (M-JPS's obstacle and jump point tables).
  /// 0 (the default): a new grid of the box alone for every plan. In forest flights 1 m reuses
  /// about half the grids, but the replanning step and the mission are slower with it
  /// (planner/manager/README.md)
  double grid_slack_m = 0.0;
};
/// Declares ManagerParams' fields (common/fields.hpp).
void describeFields(ManagerParams& p, FieldList& f);
/// Checks the declared ranges and z_min < z_max; throws InputError naming the first bad field.
void validate(const ManagerParams& p);

/// What one update did.
/// kRepositioned: held after a stop, the vehicle moves to a point of the remaining trajectory
/// and stops there (when rejoining at speed failed), to try to rejoin from nearer.
enum class UpdateOutcome {
  kClear,
  kReplanned,
  kReplanFailed,
  kEmergencyStop,
  kResumed,
  kHolding,
  kRepositioned,
  kKeptInMargin  ///< no plan, the collision ahead only in the inflated margin: trajectory kept
};
const char* toString(UpdateOutcome o);

/// What an update has to say beyond its outcome (UpdateReport::detail).
enum class UpdateDetail {
  kNone,                   ///< nothing (a clear check)
  kPlanStatus,             ///< the status of the local plan tried, UpdateReport::plan
  kHeldTrajectoryBlocked,  ///< held: the move under way runs into the map (braked again)
  kGoalBlocked,            ///< the end of the trajectory (the goal) is blocked
  kTooClose,               ///< the collision is too close for free joints before it
};
/// "held_trajectory_blocked", "goal_blocked", "too_close"; "" for kNone and kPlanStatus.
const char* toString(UpdateDetail d);

struct UpdateReport {
  UpdateOutcome outcome = UpdateOutcome::kClear;
  double collision_time = -1;  ///< manager time of the first collision found, -1: none
  UpdateDetail detail = UpdateDetail::kNone;
  std::optional<LocalPlanResult> plan;  ///< the local plan tried, if any
  /// The detail as events.jsonl writes it: the plan's status ("success", "no_path", ...) for
  /// kPlanStatus, else toString(detail).
  std::string detailText() const;
  /// planners with a distance field: whether this update rebuilt it (the map changed), and in how
  /// long (ms; the paper's Table I counts it as mapping time)
  bool esdf_built = false;
  double esdf_ms = 0;
};

/// One local planning problem as the manager posed it (kept for diagnostics).
struct LocalProblem {
  search::Grid3 grid;
  GridFrame frame;
  trajectory::BoundaryState start, end;
  std::optional<trajectory::UniformBspline> initial;
  std::optional<LocalPlanResult> result;
};

/// One update (call it at the replan rate and after map changes):
/// - unknown space between unknown_clear_m and unknown_near_m of the vehicle counts as blocked;
///   a vehicle inside the inflated map may only move to points no nearer the obstacle
///   (within start_clear_m), so that it can leave it;
/// - flying: the trajectory `horizon_s` ahead is checked; the first blocked sample's part is
///   replaced by a local plan between free joints margin_before_s / margin_after_s around it
///   (1 s and 2 s farther out when that fails; the far joint always on the global trajectory),
///   continuous in position, velocity and acceleration at both; with no plan and the collision
///   within emergency_time_s it brakes (harder where the brake would hit something) and holds,
///   unless the trajectory only crosses the inflated margin beyond brake_clearance_m (kept);
/// - held: rejoin tries at points 0-3 s past the blocked part of the rest of the trajectory;
///   every other round of four tries moves rest-to-rest to that point instead (kRepositioned),
///   and a move under way is checked like any trajectory and let finish.
/// Not thread-safe; the caller owns time (manager time = the caller's clock).
class TrajectoryManager {
 public:
  /// Plans with `planner`, or without one with makePlanner(params.name, params.local).
  /// Throws std::invalid_argument for out-of-range parameters or an unknown planner name.
  explicit TrajectoryManager(const ManagerParams& params = {},
                             std::unique_ptr<Planner> planner = nullptr);

  /// Starts flying `global` at time t0.
  void setGlobal(const trajectory::PiecewisePolynomial& global, double t0);
  /// The check of one replan cycle at time `now` (see the class comment and the README). For
  /// planners with a distance field, the field is rebuilt first when the map changed.
  UpdateReport update(double now, const MapView& map);

  const Timeline& timeline() const { return timeline_; }
  Eigen::Vector3d evaluate(double t, int order) const { return timeline_.evaluate(t, order); }
  double endTime() const { return timeline_.endTime(); }
  bool braking() const { return stopped_; }
  const std::shared_ptr<const TrajectoryPiece>& global() const { return global_; }
  /// The local planner.
  const Planner& planner() const { return *local_; }
  /// Local parts spliced in so far (each report with a plan carries its guide path and times).
  int replans() const { return replans_; }

  /// Local plans made so far, and how many of them reused the kept search grid (and with it
  /// the planner's tables on it; ManagerParams::grid_slack_m).
  long localPlans() const { return grid_plans_; }
  long gridReuses() const { return grid_reuses_; }

  /// The last local problem posed (grid, ends, initial guess, result), if any.
  const std::optional<LocalProblem>& lastProblem() const { return last_problem_; }

  /// The first time in [from, to] at which the timeline is blocked, or -1.
  double firstCollision(double from, double to, const MapView& map) const;

 private:
  // update() after the distance field
  UpdateReport check(double now, const MapView& map);
  // the planner's distance field over the box round the position at `now` from `map` (without
  // the manager's rules near the vehicle); the time taken, ms
  double rebuildDistanceField(double now, const MapView& map);
  UpdateReport replaceCollision(double now, double t_hit, const MapView& map);
  UpdateReport resume(double now, const MapView& map);
  void brakeAndHold(double now, const MapView& map);  // from the state at `now`
  // whether the trajectory from t_hit to now + emergency_time_s is blocked only within the
  // inflated margin beyond brake_clearance_m (MapView::blockedNearer)
  bool onlyThroughMargin(double t_hit, double now, const MapView& map) const;
  double endOfMotion() const;  // start of the final hold (or the end)
  // a local plan from a to b on a grid around `through` (positions uniform in time over
  // through_duration > 0: the initial guess; 0: the guess is fitted to the front-end path)
  LocalPlanResult planBetween(const trajectory::BoundaryState& a,
                              const trajectory::BoundaryState& b,
                              const std::vector<Eigen::Vector3d>& through, double through_duration,
                              const MapView& map);
  // the same on one grid: the part's box plus `box_margin` (planBetween tries box_margin_m,
  // then twice it when no path lies within)
  LocalPlanResult planInBox(const trajectory::BoundaryState& a, const trajectory::BoundaryState& b,
                            const std::vector<Eigen::Vector3d>& through, double through_duration,
                            const MapView& map, double box_margin);
  // the frame of a grid over [lo, hi] on the map's voxels (its origin on the map's lattice, its
  // size rounded up): `frame` set, the size returned
  static search::Index localFrame(const MapView& map, const Eigen::Vector3d& lo,
                                  const Eigen::Vector3d& hi, GridFrame& frame);
  // the search grid for a plan whose box is [lo, hi], read from `view`: the last problem's
  // when the box fits it (grid_slack_m), updated where the view changed; otherwise a new one
  search::Grid3 searchGrid(const MapView& view, const Eigen::Vector3d& lo,
                           const Eigen::Vector3d& hi, GridFrame& frame, bool& reused);
  // the search grid of `frame` from the map (MapView::blockedBox) into an empty grid
  void readGrid(const MapView& m, const GridFrame& frame, search::Grid3& grid);
  // the same into a grid read before: the voxels that differ are changed and the planner told
  void updateGrid(const MapView& m, const GridFrame& frame, search::Grid3& grid);

  ManagerParams params_;
  std::unique_ptr<Planner> local_;
  Timeline timeline_;
  std::shared_ptr<const TrajectoryPiece> global_;
  double global_z_min_ = 0, global_z_max_ = 0;  // altitudes the global trajectory spans
  bool stopped_ = false;                        // braking or holding after an emergency stop
  std::vector<TimelinePiece> suspended_;        // the rest of the trajectory while stopped
  int resume_tries_ = 0;                        // plans tried since the stop
  int replans_ = 0;
  std::optional<LocalProblem> last_problem_;
  std::vector<std::uint8_t> cells_;  // readGrid's scratch
  long grid_plans_ = 0, grid_reuses_ = 0;
  std::shared_ptr<map::Esdf> field_;  // the planner's distance field, if it uses one
  std::uint64_t field_version_ = 0;   // the map version it was built from
};

/// Adapters.
std::shared_ptr<const TrajectoryPiece> makePiece(const trajectory::PiecewisePolynomial& p);
std::shared_ptr<const TrajectoryPiece> makePiece(const trajectory::UniformBspline& s);
/// Brakes from state `s` to rest along a quintic (per axis) in the shortest time that keeps
/// the acceleration norm within `max_accel`, stopping at an altitude within [z_min, z_max]
/// (or at the current one when it is outside). With `blocked`, a brake that runs into blocked
/// space is replaced by a harder one (up to 1.7 max_accel, the per-axis limits allow √3
/// times) that does not, where one exists; otherwise the hardest is returned.
std::shared_ptr<const TrajectoryPiece> makeBrake(
    const trajectory::BoundaryState& s, double max_accel, double z_min, double z_max,
    const std::function<bool(const Eigen::Vector3d&)>& blocked = {});
std::shared_ptr<const TrajectoryPiece> makeHold(const Eigen::Vector3d& p, double duration);

}  // namespace quadsim::planner::manager
