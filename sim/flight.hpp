#pragma once
// One simulated flight: Start -> TakeOff -> Hover -> Mission -> Hover -> Land -> Landed under the
// flight state machine, with the PID cascade inside the physics loop.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "controllers/flight_state_machine.hpp"
#include "planner/manager/trajectory_manager.hpp"
#include "planner/map/voxel_map.hpp"
#include "sim/config.hpp"
#include "sim/mujoco_world.hpp"
#include "worlds/world.hpp"

namespace quadsim::sim {

/// Which reference the Mission state tracks.
enum class ReferenceKind { kHover, kFigure8, kWaypoints, kPlanner };
const char* toString(ReferenceKind kind);
/// Parses "hover", "figure8", "waypoints" or "planner" (the autonomous mission: the trajectory
/// manager flies a minimum-snap trajectory through the world's waypoints to its goal and
/// replans around what the depth camera maps); throws InputError otherwise.
ReferenceKind parseReferenceKind(const std::string& text);

/// One row of timeline.csv.
struct TimelineRow {
  double time = 0;
  controllers::FlightState state = controllers::FlightState::kStart;
  Eigen::Vector3d position, velocity, reference;
  Eigen::Vector3d rpy_deg;  ///< roll, pitch, yaw of the vehicle, deg
  double tracking_error = 0;
  double clearance = 0;
  std::vector<double> thrusts;
};

/// What a frame callback sees (for video rendering).
struct FrameContext {
  const MujocoWorld* world = nullptr;
  double time = 0;
  controllers::FlightState state = controllers::FlightState::kStart;
  const std::vector<Eigen::Vector3d>* reference_path = nullptr;  ///< whole planned path
  const std::vector<Eigen::Vector3d>* flown_path = nullptr;      ///< flown so far
  const planner::map::VoxelMap* map = nullptr;  ///< the voxel map, when perception is on
  /// autonomous missions: the trajectory flown now, its local (replaced) parts, guide paths
  const std::vector<Eigen::Vector3d>* planned_path = nullptr;
  const std::vector<std::vector<Eigen::Vector3d>>* local_paths = nullptr;
  const std::vector<std::vector<Eigen::Vector3d>>* guide_paths = nullptr;
  const std::vector<double>* local_path_times = nullptr;  ///< s, when each part was spliced in
  /// the last manager update that did something other than find the way clear (empty: none yet)
  std::string planner_outcome;
  double planner_outcome_time = -1;  ///< s, sim time of that update
};

/// Everything a flight needs.
struct FlightSetup {
  worlds::World world;
  Config config;
  ReferenceKind reference = ReferenceKind::kFigure8;
  double duration_s = 0;  ///< s, mission duration for hover; <= 0: from the config
  std::uint64_t seed = 1;
  std::string model_path = defaultModelPath();
  bool measure_clearance = true;  ///< FCL clearance sampling (off only in benchmarks)
  /// count, per voxel of the map grid, the depth frames with a return inside it (for map
  /// evaluation: the voxels the camera really saw)
  bool record_depth_returns = false;
  double frame_rate_hz = 0;  ///< calls of on_frame per simulated second (0: none)
  std::function<void(const FrameContext&)> on_frame;
  /// autonomous missions: called with the local problem of every manager update whose local
  /// plan failed (diagnostics)
  std::function<void(double, const planner::manager::LocalProblem&)> on_plan_failure;
  /// called once at the end of the run, with the world still there (for a final top view)
  std::function<void(const FrameContext&)> on_finish;
  /// called about once per simulated second with (time, planned end time, state)
  std::function<void(double, double, controllers::FlightState)> on_progress;
};

/// Why a flight failed.
enum class FailureReason {
  kNone,                     ///< it did not
  kSelfCheckFailed,          ///< the pre-flight self-check refused to take off
  kCollision,                ///< a contact other than the legs on the ground
  kOutOfBounds,              ///< the vehicle's centre left the world's bounds
  kEmergencyNonfiniteState,  ///< emergency: the state became NaN or infinite
  kEmergencyTilt,            ///< emergency: tilted beyond loop.max_tilt_deg
  kEmergencyTrackingError,   ///< emergency: too far from the reference
  kNoPlan,                   ///< an autonomous mission held for want of a plan until the end
  kTimeout,                  ///< not landed within the time limit
  kNotAtGoal,                ///< landed more than 0.5 m from the goal
};
/// As summary.json writes it: "" (kNone), "self_check_failed", "collision", "out_of_bounds",
/// "emergency_nonfinite_state", "emergency_tilt", "emergency_tracking_error", "no_plan",
/// "timeout", "not_at_goal".
const char* toString(FailureReason r);

/// Outcome and metrics of a flight.
struct FlightResult {
  bool success = false;
  FailureReason failure_reason = FailureReason::kNone;
  std::string failure_detail;  ///< autonomous missions: the last planner problem, if any
  double sim_time_s = 0;       ///< simulated time until the run ended
  double flight_time_s = 0;    ///< take-off to landed
  double tracking_rms_m = 0;   ///< position error during Mission, RMS
  double tracking_max_m = 0;   ///< position error during Mission, max
  double min_clearance_m = 0;  ///< FCL distance of the vehicle envelope to any obstacle, min
  std::string min_clearance_obstacle;
  bool collided = false;
  std::string collision_with;  ///< obstacle source of the first collision
  double collision_time_s = -1;
  double out_of_bounds_time_s = -1;  ///< first time the vehicle's centre left the world's bounds
  Eigen::Vector3d out_of_bounds_position = Eigen::Vector3d::Zero();  ///< ... and where
  double max_speed_mps = 0;
  double path_length_m = 0;  ///< flown while airborne
  double avg_speed_mps = 0;  ///< path length / flight time
  /// where the Mission's time goes: its duration, path length / duration, and the time the
  /// vehicle spent braking (the manager stopped, speed >= 0.1 m/s), holding (stopped, slower)
  /// and below half the speed limit (reference.waypoint_max_speed_mps), s
  double mission_time_s = 0;
  double avg_mission_speed_mps = 0;
  double time_braking_s = 0;
  double time_holding_s = 0;
  double time_below_half_speed_s = 0;
  /// s: the longest single stop of the autonomous mission (the manager braking and holding
  /// until it goes on); loop.max_hold_s ends the mission there
  double longest_hold_s = 0;
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();
  double wall_time_s = 0;  ///< wall-clock time of the run (not part of summary.json)
  std::vector<TimelineRow> timeline;
  std::vector<controllers::FlightEvent> events;
  std::vector<Eigen::Vector3d> reference_path;
  std::vector<Eigen::Vector3d> flown_path;
  // perception (when enabled): wall times per frame and the final map
  long depth_frames = 0;       ///< depth frames captured and integrated
  long depth_frames_lost = 0;  ///< depth frames lost (perception.camera.frame_loss)
  /// faults.estimate / faults.odometry: the largest distance of the position estimate from the
  /// true position while airborne (m), and the odometry jumps
  double estimate_error_max_m = 0;
  int odometry_jumps = 0;
  std::vector<double> depth_render_ms;   ///< rendering + readback (+ noise) per frame
  std::vector<double> map_integrate_ms;  ///< ray casting + log-odds + inflation per frame
  std::shared_ptr<planner::map::VoxelMap> map;
  /// with record_depth_returns: packed voxel index (see packIndex) -> frames with a return in it
  std::unordered_map<std::uint64_t, int> depth_return_frames;
  /// autonomous missions: every manager update that did something other than find the way clear
  struct PlannerEvent {
    double time = 0;             ///< s, sim time of the update
    std::string outcome;         ///< replanned, replan_failed, emergency_stop, resumed, holding
    std::string detail;          ///< local planner status (or why no plan was tried)
    double collision_time = -1;  ///< s, sim time of the collision found ahead (-1: none)
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< vehicle position
    int attempts = 0;                                    ///< back-end attempts of the local plan
    double update_ms = 0;  ///< wall time of the manager's update (check and plans)
    /// the local plan tried (the last try), if any: where it starts and ends (the joints on
    /// the trajectory) and the length of its front-end path (0 when none was found)
    bool planned = false;
    Eigen::Vector3d plan_from = Eigen::Vector3d::Zero(), plan_to = Eigen::Vector3d::Zero();
    double guide_length_m = 0;
  };
  std::vector<PlannerEvent> planner_events;
  // autonomous missions: replans (local parts spliced in) and wall times per local plan
  int replans = 0;
  int emergency_stops = 0;
  /// updates with no plan that kept a trajectory crossing only the inflated margin
  /// (planner.brake_clearance_m) instead of braking
  int margin_keeps = 0;
  std::vector<double> frontend_ms, optimizer_ms;
  std::vector<double> esdf_ms;  ///< per map update: rebuilding the distance field (eni / ei)
  /// wall time of each manager update that planned: the trajectory check, the local search
  /// grids read from the voxel map, and the local plans (front and back end, all tries)
  std::vector<double> replan_ms;
  /// per manager update that planned: M-JPS's jump point runs computed (not in its table)
  std::vector<double> runs_computed;
  long local_plans = 0;  ///< local plans made (every try of every update)
  long grid_reuses = 0;  ///< of those, on the search grid kept from an earlier plan
  std::vector<Eigen::Vector3d> global_path;               ///< the global trajectory, sampled
  std::vector<std::vector<Eigen::Vector3d>> local_paths;  ///< each spliced local part, sampled
  std::vector<std::vector<Eigen::Vector3d>> guide_paths;  ///< their front-end paths
  std::vector<double> local_path_times;                   ///< s, when each was spliced in
};

/// Packs a voxel index into 64 bits (21 bits per axis, offset by 2^20).
inline std::uint64_t packIndex(const planner::map::Index& i) {
  constexpr std::int64_t kOffset = 1 << 20;
  return (static_cast<std::uint64_t>(i.x() + kOffset) << 42) |
         (static_cast<std::uint64_t>(i.y() + kOffset) << 21) |
         static_cast<std::uint64_t>(i.z() + kOffset);
}

/// Flies the mission. Throws InputError for setups that cannot be flown (waypoints
/// reference without waypoints or goal), std::runtime_error for model errors.
FlightResult fly(const FlightSetup& setup);

}  // namespace quadsim::sim
