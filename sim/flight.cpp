#include "sim/flight.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <random>

#include "controllers/cascade.hpp"
#include "planner/manager/trajectory_manager.hpp"
#include "planner/manager/voxel_map_view.hpp"
#include "sim/depth_camera.hpp"
#include "sim/reference.hpp"
#include "worlds/clearance.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::sim {

const char* toString(FailureReason r) {
  switch (r) {
    case FailureReason::kNone:
      return "";
    case FailureReason::kSelfCheckFailed:
      return "self_check_failed";
    case FailureReason::kCollision:
      return "collision";
    case FailureReason::kOutOfBounds:
      return "out_of_bounds";
    case FailureReason::kEmergencyNonfiniteState:
      return "emergency_nonfinite_state";
    case FailureReason::kEmergencyTilt:
      return "emergency_tilt";
    case FailureReason::kEmergencyTrackingError:
      return "emergency_tracking_error";
    case FailureReason::kNoPlan:
      return "no_plan";
    case FailureReason::kTimeout:
      return "timeout";
    case FailureReason::kNotAtGoal:
      return "not_at_goal";
  }
  return "?";
}
namespace {

using controllers::FlightState;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;
// m: obstacles nearer than this (plus the travel until the next clearance sample) have their
// contacts with the vehicle switched on
constexpr double kContactActivationDistance = 0.3;
// m: below this clearance it is sampled at loop.clearance_rate_hz, above it more sparsely
constexpr double kDenseClearance = 1.0;

Eigen::Vector3d rollPitchYawDeg(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return Eigen::Vector3d(roll, pitch, yaw) * kRadToDeg;
}

bool finite(const controllers::VehicleState& s) {
  return s.position.allFinite() && s.velocity.allFinite() && s.attitude.coeffs().allFinite() &&
         s.body_rates.allFinite();
}

// the autonomous mission's setpoints: the manager's trajectory, in sim time from t0
class ManagerReference final : public Reference {
 public:
  ManagerReference(const planner::manager::TrajectoryManager& m, double yaw)
      : m_(m), yaw0_(yaw), yaw_(yaw) {}
  /// The mission starts at sim time t0; the yaw profile starts again (sampling for drawing may
  /// have run it before).
  void setStart(double t0) {
    t0_ = t0;
    yaw_ = yaw0_;
    last_t_ = 0;
  }
  controllers::Setpoint sample(double t) const override {
    controllers::Setpoint sp;
    sp.position = m_.evaluate(t0_ + t, 0);
    sp.velocity = m_.evaluate(t0_ + t, 1);
    sp.acceleration = m_.evaluate(t0_ + t, 2);
    sp.jerk = m_.evaluate(t0_ + t, 3);
    // face where the trajectory goes 0.5 s from now, so that the depth camera (fixed to the
    // body) sees the space the vehicle is about to fly through; unwrapped, turning at most
    // kYawRate from the last sample
    const Eigen::Vector3d ahead = m_.evaluate(t0_ + t + 0.5, 1);
    const double dt = std::clamp(t - last_t_, 0.0, 0.1);
    last_t_ = t;
    if (ahead.head<2>().norm() > 0.3) {
      double target = std::atan2(ahead.y(), ahead.x());
      while (target - yaw_ > std::numbers::pi) target -= 2 * std::numbers::pi;
      while (target - yaw_ < -std::numbers::pi) target += 2 * std::numbers::pi;
      yaw_ += std::clamp(target - yaw_, -kYawRate * dt, kYawRate * dt);
    } else if (m_.braking()) {
      // held after an emergency stop: turn slowly to map the space around (unknown space near
      // the vehicle counts as blocked, so a vehicle that only looked ahead can be boxed in)
      yaw_ += kScanRate * dt;
    }
    sp.yaw = yaw_;
    return sp;
  }
  double duration() const override { return m_.endTime() - t0_; }

 private:
  static constexpr double kYawRate = 2.5;   // rad/s
  static constexpr double kScanRate = 0.8;  // rad/s, while held
  const planner::manager::TrajectoryManager& m_;
  double yaw0_;
  mutable double yaw_, last_t_ = 0;  // sampled forward in time by the control loop
  double t0_ = 0;
};

std::vector<Eigen::Vector3d> samplePiece(const planner::manager::TrajectoryPiece& p) {
  std::vector<Eigen::Vector3d> out;
  for (double t = 0; t < p.duration(); t += 0.05) out.push_back(p.evaluate(t, 0));
  out.push_back(p.evaluate(p.duration(), 0));
  return out;
}

std::unique_ptr<Reference> makeMission(const FlightSetup& s, const Eigen::Vector3d& hover_point,
                                       double yaw) {
  const ReferenceConfig& r = s.config.reference;
  switch (s.reference) {
    case ReferenceKind::kHover:
      return makeHold(hover_point, yaw, s.duration_s > 0 ? s.duration_s : r.hover_duration_s);
    case ReferenceKind::kFigure8:
      return makeFigure8(hover_point, r.figure8_half_length_m, r.figure8_half_width_m,
                         r.figure8_max_speed_mps, r.figure8_loops, r.figure8_ramp_s, yaw);
    case ReferenceKind::kPlanner:  // built by fly() around its trajectory manager
    case ReferenceKind::kWaypoints: {
      std::vector<Eigen::Vector3d> points{hover_point};
      for (const auto& p : worlds::missionPoints(s.world)) points.push_back(p);
      if (points.size() < 2)
        throw worlds::InputError("--reference waypoints: world '" + s.world.name +
                                 "' has neither waypoints nor a goal");
      return makeRestToRest(points, yaw, r.waypoint_max_speed_mps, r.waypoint_max_accel_mps2);
    }
  }
  throw std::logic_error("unknown reference kind");
}

void appendSamples(std::vector<Eigen::Vector3d>& path, const Reference& ref) {
  for (double t = 0; t < ref.duration(); t += 0.05) path.push_back(ref.sample(t).position);
  path.push_back(ref.sample(ref.duration()).position);
}

}  // namespace

const char* toString(ReferenceKind kind) {
  switch (kind) {
    case ReferenceKind::kHover:
      return "hover";
    case ReferenceKind::kFigure8:
      return "figure8";
    case ReferenceKind::kWaypoints:
      return "waypoints";
    case ReferenceKind::kPlanner:
      return "planner";
  }
  return "unknown";
}

ReferenceKind parseReferenceKind(const std::string& text) {
  if (text == "hover") return ReferenceKind::kHover;
  if (text == "figure8") return ReferenceKind::kFigure8;
  if (text == "waypoints") return ReferenceKind::kWaypoints;
  if (text == "planner") return ReferenceKind::kPlanner;
  throw worlds::InputError("--reference: must be hover, figure8, waypoints or planner (got '" +
                           text + "')");
}

FlightResult fly(const FlightSetup& s) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Config& cfg = s.config;
  const LoopConfig& loop = cfg.loop;
  const Eigen::AlignedBox3d world_bounds(s.world.bounds_min, s.world.bounds_max);
  const Eigen::Vector3d bounds_margin = Eigen::Vector3d::Constant(loop.bounds_margin_m);
  const Eigen::AlignedBox3d planning_bounds(s.world.bounds_min + bounds_margin,
                                            s.world.bounds_max - bounds_margin);
  validate(cfg);

  // the model, controller and ground-truth geometry
  MujocoWorld mw(s.world, s.model_path, loop.physics_rate_hz);
  const controllers::VehicleParams vehicle = mw.vehicleParams();
  controllers::CascadeController controller(vehicle, cfg.controller,
                                            controllers::Mixer(mw.rotors()));
  std::unique_ptr<worlds::ClearanceQuery> clearance;
  if (s.measure_clearance) clearance = std::make_unique<worlds::ClearanceQuery>(s.world);
  controllers::FlightStateMachine fsm;
  FlightResult result;

  // perception: depth camera and voxel map
  const bool autonomous = s.reference == ReferenceKind::kPlanner;
  std::unique_ptr<DepthCamera> camera;
  DepthFrame frame;  // the latest depth frame (its storage reused frame after frame)
  if (cfg.perception.enabled || autonomous) {
    camera =
        std::make_unique<DepthCamera>(mw, cfg.perception.camera, s.seed ^ 0x9e3779b97f4a7c15ULL);
    result.map =
        std::make_shared<planner::map::VoxelMap>(mapParams(cfg.perception), mw.state().position);
  }

  // the plan: take-off, mission, landing
  const double dt = mw.model()->opt.timestep;
  const int control_every =
      static_cast<int>(std::lround(loop.physics_rate_hz / loop.control_rate_hz));
  const double control_dt = dt * control_every;
  const double yaw = s.world.start_yaw_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d start = mw.state().position;
  const Eigen::Vector3d hover_point = start + Eigen::Vector3d(0, 0, loop.takeoff_altitude_m);
  const double ground_z = mw.restHeight() - 0.1;  // aim slightly below the ground to touch down
  auto takeoff = makeRestToRest({start, hover_point}, yaw, loop.takeoff_speed_mps, 2.0);
  // the autonomous mission: a minimum-snap global trajectory through the waypoints to the goal,
  // flown by the trajectory manager, which replans what the map shows in collision
  planner::manager::ManagerParams manager_params = cfg.planner;
  manager_params.local.optimizer.max_velocity = cfg.reference.waypoint_max_speed_mps;
  manager_params.local.optimizer.max_acceleration = cfg.reference.waypoint_max_accel_mps2;
  planner::manager::TrajectoryManager manager(manager_params);
  std::unique_ptr<Reference> mission;
  ManagerReference* manager_reference = nullptr;
  std::optional<planner::trajectory::PiecewisePolynomial> global;
  if (autonomous) {
    std::vector<Eigen::Vector3d> points{hover_point};
    for (const auto& p : worlds::missionPoints(s.world)) points.push_back(p);
    if (points.size() < 2)
      throw worlds::InputError("--reference planner: world '" + s.world.name +
                               "' has neither waypoints nor a goal");
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    global = planner::trajectory::minimumSnap(points, {hover_point, zero, zero},
                                              manager_params.local.optimizer.max_velocity,
                                              manager_params.local.optimizer.max_acceleration);
    manager.setGlobal(*global, 0.0);
    auto r = std::make_unique<ManagerReference>(manager, yaw);
    manager_reference = r.get();
    mission = std::move(r);
    result.global_path = samplePiece(*manager.global());
  } else {
    mission = makeMission(s, hover_point, yaw);
  }
  std::vector<Eigen::Vector3d> planned_path = result.global_path;
  std::string last_plan_problem;
  double next_replan = 0;
  std::uint64_t planned_map_version = 0;  // the map version the manager last checked
  const Eigen::Vector3d mission_end = mission->sample(mission->duration()).position;
  auto landing =
      makeRestToRest({mission_end, Eigen::Vector3d(mission_end.x(), mission_end.y(), ground_z)},
                     yaw, loop.land_speed_mps, 1.0);
  const double planned_end = takeoff->duration() + 0.5 + 2 * loop.hover_time_s +
                             mission->duration() + landing->duration() + 1.0;
  const double time_limit =
      std::min(planned_end + loop.extra_time_s, std::max(s.world.time_limit_s, planned_end + 5.0));

  appendSamples(result.reference_path, *takeoff);
  appendSamples(result.reference_path, *mission);
  appendSamples(result.reference_path, *landing);

  // loop state
  std::unique_ptr<Reference> held;  // hold or emergency references created on the way
  const Reference* active = nullptr;
  double phase_start = 0, hover_until = 0, slow_on_ground_since = -1, landed_time = -1;
  double takeoff_time = -1;
  bool mission_done = false, emergency = false;
  FailureReason emergency_reason = FailureReason::kNone;
  double error_sq_sum = 0;
  long error_count = 0;
  std::vector<double> thrusts(mw.model()->nu, 0.0);
  controllers::Setpoint setpoint;
  setpoint.position = start;
  setpoint.yaw = yaw;
  result.min_clearance_m = std::numeric_limits<double>::infinity();
  double last_clearance = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng(s.seed);
  // lost depth frames: a stream of their own, so that the other random draws stay the same
  std::mt19937_64 frame_loss_rng(s.seed ^ 0x6a09e667f3bcc909ULL);
  const auto frame_lost = [&] {
    const double p = cfg.perception.camera.frame_loss;
    return p > 0 && std::uniform_real_distribution<double>(0, 1)(frame_loss_rng) < p;
  };
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d disturbance = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_position = start;

  auto enter = [&](FlightState to, double t, const std::string& why, const Reference* ref) {
    if (fsm.request(to, t, why)) {
      active = ref;
      phase_start = t;
      controller.reset();
    }
  };
  auto enterEmergency = [&](double t, FailureReason why, const controllers::VehicleState& st) {
    emergency = true;
    emergency_reason = why;
    const Eigen::Vector3d p = st.position.allFinite() ? st.position : setpoint.position;
    if (loop.emergency_action == "hover") {
      held = makeHold(p, yaw, loop.hover_time_s);
    } else {
      held = makeRestToRest({p, Eigen::Vector3d(p.x(), p.y(), ground_z)}, yaw, loop.land_speed_mps,
                            1.0);
    }
    // the event names the cause: the reason without its "emergency_" prefix
    enter(FlightState::kEmergency, t, std::string(toString(why)).substr(10), held.get());
  };

  const long max_steps = static_cast<long>(std::ceil(time_limit / dt));
  double next_timeline = 0, next_clearance = 0, next_frame = 0, next_progress = 0, next_depth = 0;
  long step = 0;
  for (; step <= max_steps; ++step) {
    const double t = step * dt;
    const controllers::VehicleState st = mw.state();

    // control tick: state machine, setpoint, cascade
    if (step % control_every == 0) {
      const FlightState state = fsm.state();
      const bool airborne = state == FlightState::kTakeOff || state == FlightState::kHover ||
                            state == FlightState::kMission || state == FlightState::kLand;
      const double tracking_error = (setpoint.position - st.position).norm();
      const double tilt =
          std::acos(std::clamp(st.attitude.toRotationMatrix()(2, 2), -1.0, 1.0)) * kRadToDeg;
      if (!finite(st)) {
        if (airborne) enterEmergency(t, FailureReason::kEmergencyNonfiniteState, st);
        break;  // the physics cannot continue from a non-finite state
      } else if (airborne && tilt > loop.safety.max_tilt_deg) {
        enterEmergency(t, FailureReason::kEmergencyTilt, st);
      } else if (airborne && state != FlightState::kLand &&
                 tracking_error > loop.safety.max_tracking_error_m) {
        enterEmergency(t, FailureReason::kEmergencyTrackingError, st);
      }

      const double speed = st.velocity.norm();
      const bool slow_on_ground = mw.legsOnGround() && speed < loop.landed_speed_mps;
      switch (fsm.state()) {
        case FlightState::kStart: {
          const double hover_fraction =
              vehicle.mass * vehicle.gravity /
              (controller.mixer().rotors().size() * controller.mixer().rotors()[0].max_thrust);
          const std::string problem =
              controllers::selfCheck(finite(st), vehicle.mass, hover_fraction);
          if (problem.empty()) {
            enter(FlightState::kTakeOff, t, "self-check passed", takeoff.get());
            takeoff_time = t;
          } else {
            result.failure_reason = FailureReason::kSelfCheckFailed;
            fsm.request(FlightState::kTakeOff, t, "self-check failed: " + problem);
          }
          break;
        }
        case FlightState::kTakeOff:
          if (t - phase_start >= takeoff->duration() + 0.5 && tracking_error < 0.15) {
            held = makeHold(hover_point, yaw, loop.hover_time_s);
            enter(FlightState::kHover, t, "take-off altitude reached", held.get());
            hover_until = t + loop.hover_time_s;
          }
          break;
        case FlightState::kHover:
          if (t >= hover_until && !mission_done) {
            if (manager_reference) {
              manager.setGlobal(*global, t);
              manager_reference->setStart(t);
            }
            enter(FlightState::kMission, t, std::string("start ") + toString(s.reference),
                  mission.get());
          } else if (t >= hover_until && mission_done) {
            enter(FlightState::kLand, t, "mission complete", landing.get());
          }
          break;
        case FlightState::kMission:
          if (t - phase_start >= mission->duration() && !manager.braking()) {
            mission_done = true;
            held = makeHold(mission_end, yaw, loop.hover_time_s);
            enter(FlightState::kHover, t, "reference finished", held.get());
            hover_until = t + loop.hover_time_s;
          }
          break;
        case FlightState::kLand:
        case FlightState::kEmergency:
          if (fsm.state() == FlightState::kEmergency && loop.emergency_action == "hover" &&
              t - phase_start >= loop.hover_time_s && !mw.legsOnGround()) {
            // emergency hover done: land where we are
            held = makeRestToRest(
                {st.position, Eigen::Vector3d(st.position.x(), st.position.y(), ground_z)}, yaw,
                loop.land_speed_mps, 1.0);
            enter(FlightState::kLand, t, "emergency hover finished", held.get());
            break;
          }
          if (slow_on_ground) {
            if (slow_on_ground_since < 0) slow_on_ground_since = t;
            if (t - slow_on_ground_since >= 0.3) {
              enter(FlightState::kLanded, t, "touched down", nullptr);
              landed_time = t;
            }
          } else {
            slow_on_ground_since = -1;
          }
          break;
        case FlightState::kLanded:
          break;
      }

      // setpoint and control
      if (active) setpoint = active->sample(t - phase_start);
      if (fsm.state() == FlightState::kStart || fsm.state() == FlightState::kLanded) {
        std::fill(thrusts.begin(), thrusts.end(), 0.0);
      } else {
        thrusts = controller.update(st, setpoint, control_dt).rotor_thrusts;
      }
      mw.setThrusts(thrusts);

      // seeded random disturbance force (Ornstein-Uhlenbeck), acting once off the ground (on the
      // ground, friction and the legs would hold the vehicle against it)
      if (loop.disturbance_force_std_n > 0) {
        const double decay = std::exp(-control_dt / loop.disturbance_time_constant_s);
        const double kick = loop.disturbance_force_std_n * std::sqrt(1 - decay * decay);
        for (int i = 0; i < 3; ++i) disturbance[i] = decay * disturbance[i] + kick * normal(rng);
        mw.setExternalForce(mw.legsOnGround() ? Eigen::Vector3d::Zero() : disturbance);
      }

      // metrics
      if (fsm.state() == FlightState::kMission) {
        const double e = (setpoint.position - st.position).norm();
        error_sq_sum += e * e;
        ++error_count;
        result.tracking_max_m = std::max(result.tracking_max_m, e);
      }
      if (airborne && result.out_of_bounds_time_s < 0 && !world_bounds.contains(st.position)) {
        result.out_of_bounds_time_s = t;
        result.out_of_bounds_position = st.position;
      }
      if (airborne) {
        result.path_length_m += (st.position - last_position).norm();
        result.max_speed_mps = std::max(result.max_speed_mps, speed);
      }
      last_position = st.position;
    }

    // ground-truth clearance, timeline, frames, progress
    if (clearance && t >= next_clearance) {
      const worlds::ClearanceResult c = clearance->vehicle(st.position, st.attitude);
      last_clearance = c.distance;
      // vehicle-obstacle contacts only while an obstacle could be reached before the next sample
      // (the envelope moves at most speed x sample period plus its rotation); this keeps MuJoCo
      // from testing every obstacle geom against every vehicle geom at every step
      const double reach =
          (st.velocity.norm() + 0.2 * st.body_rates.norm()) / loop.clearance_rate_hz;
      mw.setObstacleContacts(c.distance < kContactActivationDistance + 2 * reach);
      if (c.distance < result.min_clearance_m) {
        result.min_clearance_m = c.distance;
        result.min_clearance_obstacle = c.nearest;
      }
      // sample at the configured rate near obstacles; farther away, wait as long as the clearance
      // cannot drop below kDenseClearance (speed bound: current speed and rotation of the
      // envelope plus 5 m/s of margin for acceleration, at most 0.5 s)
      double wait = 1.0 / loop.clearance_rate_hz;
      if (c.distance > kDenseClearance) {
        const double bound = st.velocity.norm() + 0.2 * st.body_rates.norm() + 5.0;
        wait = std::max(wait, std::min(0.5, (c.distance - kDenseClearance) / bound));
      }
      next_clearance = t + wait;
    }
    if (t >= next_timeline) {
      TimelineRow row;
      row.time = t;
      row.state = fsm.state();
      row.position = st.position;
      row.velocity = st.velocity;
      row.reference = setpoint.position;
      row.rpy_deg = rollPitchYawDeg(st.attitude);
      row.tracking_error = (setpoint.position - st.position).norm();
      row.clearance = last_clearance;
      row.thrusts = thrusts;
      result.timeline.push_back(row);
      if (fsm.state() != FlightState::kStart && fsm.state() != FlightState::kLanded)
        result.flown_path.push_back(st.position);
      next_timeline += 1.0 / loop.timeline_rate_hz;
    }
    if (camera && t >= next_depth && frame_lost()) {
      ++result.depth_frames_lost;
      next_depth += 1.0 / cfg.perception.camera.rate_hz;
    } else if (camera && t >= next_depth) {
      camera->capture(frame);
      result.map->recenter(st.position);
      const auto integrate_start = std::chrono::steady_clock::now();
      result.map->integrate(frame.image, frame.intrinsics, frame.world_from_optical);
      result.map_integrate_ms.push_back(std::chrono::duration<double, std::milli>(
                                            std::chrono::steady_clock::now() - integrate_start)
                                            .count());
      result.depth_render_ms.push_back(frame.render_ms);
      if (s.record_depth_returns) {
        // the voxels that returns of this frame fall in, each counted once per frame
        std::unordered_set<std::uint64_t> seen;
        const auto& k = frame.intrinsics;
        for (int v = 0; v < frame.image.height; ++v)
          for (int u = 0; u < frame.image.width; ++u) {
            const float z = frame.image.at(u, v);
            if (!(z >= cfg.perception.camera.min_range_m)) continue;
            const Eigen::Vector3d p =
                frame.world_from_optical *
                Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
            const std::uint64_t key = packIndex(result.map->toIndex(p));
            if (seen.insert(key).second) ++result.depth_return_frames[key];
          }
      }
      ++result.depth_frames;
      next_depth += 1.0 / cfg.perception.camera.rate_hz;
    }
    // the trajectory manager: at 10 Hz and after each map update, during the mission
    if (autonomous && fsm.state() == FlightState::kMission && result.map &&
        (t >= next_replan || result.map->version() != planned_map_version)) {
      planned_map_version = result.map->version();
      // unknown space counts as free (optimistic) except near the vehicle (ManagerParams::
      // unknown_near_m): the check at 10 Hz replans it once seen
      // ... and the world's bounds, less the vehicle's radius, are blocked
      const planner::manager::MapView view =
          planner::manager::voxelMapView(*result.map, planning_bounds);
      const auto update_start = std::chrono::steady_clock::now();
      const auto report = manager.update(t, view);
      using planner::manager::UpdateOutcome;
      // the distance field of eni / ei: rebuilt after each map update (mapping time)
      if (report.esdf_built) result.esdf_ms.push_back(report.esdf_ms);
      if (report.plan) {
        result.frontend_ms.push_back(report.plan->frontend_ms);
        result.optimizer_ms.push_back(report.plan->optimizer_ms);
        // the whole step: the check, the local grids read from the map, front and back end
        result.replan_ms.push_back(std::chrono::duration<double, std::milli>(
                                       std::chrono::steady_clock::now() - update_start)
                                       .count());
      }
      if (report.outcome == UpdateOutcome::kReplanned ||
          report.outcome == UpdateOutcome::kResumed ||
          report.outcome == UpdateOutcome::kRepositioned) {
        // the part just spliced in (earlier ones are drawn already)
        result.local_paths.push_back(
            samplePiece(*planner::manager::makePiece(*report.plan->spline)));
        result.guide_paths.push_back(report.plan->guide);
        ++result.replans;
        last_plan_problem.clear();
      } else if (report.outcome == UpdateOutcome::kEmergencyStop) {
        ++result.emergency_stops;
        last_plan_problem = report.detailText();
      } else if (report.outcome != UpdateOutcome::kClear) {
        last_plan_problem = report.detailText();
      }
      if (s.on_plan_failure && report.plan &&
          report.plan->status != planner::manager::LocalPlanStatus::kSuccess &&
          manager.lastProblem())
        s.on_plan_failure(t, *manager.lastProblem());
      if (report.outcome != UpdateOutcome::kClear) {
        result.planner_events.push_back({t, toString(report.outcome), report.detailText(),
                                         report.collision_time, st.position,
                                         report.plan ? report.plan->attempts : 0});
        planned_path.clear();
        for (double u = t; u < std::min(manager.endTime(), t + 60.0); u += 0.05)
          planned_path.push_back(manager.evaluate(u, 0));
      }
      next_replan = t + 0.1;
    }
    if (s.on_frame && s.frame_rate_hz > 0 && t >= next_frame) {
      FrameContext frame{
          &mw, t, fsm.state(), &result.reference_path, &result.flown_path, result.map.get()};
      if (autonomous) {
        frame.planned_path = &planned_path;
        frame.local_paths = &result.local_paths;
        frame.guide_paths = &result.guide_paths;
      }
      s.on_frame(frame);
      next_frame += 1.0 / s.frame_rate_hz;
    }
    if (s.on_progress && t >= next_progress) {
      s.on_progress(t, planned_end, fsm.state());
      next_progress += 1.0;
    }

    // end of the run: landed, or a collision
    if (landed_time >= 0 && t >= landed_time + 0.5) break;
    if (result.failure_reason != FailureReason::kNone) break;

    mj_step(mw.model(), mw.data());

    if (auto c = mw.collision()) {
      result.collided = true;
      result.collision_with = c->obstacle;
      result.collision_time_s = (step + 1) * dt;
      fsm.request(FlightState::kEmergency, result.collision_time_s,
                  "collision of " + c->vehicle_geom + " with " + c->obstacle);
      break;
    }
  }

  if (s.on_finish) {
    FrameContext frame{&mw,
                       std::min(step, max_steps) * dt,
                       fsm.state(),
                       &result.reference_path,
                       &result.flown_path,
                       result.map.get()};
    if (autonomous) {
      frame.planned_path = &planned_path;
      frame.local_paths = &result.local_paths;
      frame.guide_paths = &result.guide_paths;
    }
    s.on_finish(frame);
  }

  // outcome
  const controllers::VehicleState final_state = mw.state();
  result.sim_time_s = std::min(step, max_steps) * dt;
  result.final_position = final_state.position;
  result.events = fsm.events();
  result.tracking_rms_m = error_count ? std::sqrt(error_sq_sum / error_count) : 0.0;
  if (takeoff_time >= 0)
    result.flight_time_s = (landed_time >= 0 ? landed_time : result.sim_time_s) - takeoff_time;
  result.avg_speed_mps = result.flight_time_s > 0 ? result.path_length_m / result.flight_time_s : 0;
  const bool failed_before = result.failure_reason != FailureReason::kNone;
  if (result.collided) {
    result.failure_reason = FailureReason::kCollision;
  } else if (result.out_of_bounds_time_s >= 0) {
    result.failure_reason = FailureReason::kOutOfBounds;
  } else if (emergency) {
    result.failure_reason = emergency_reason;
  } else if (!failed_before && fsm.state() != FlightState::kLanded) {
    // an autonomous mission stopped for want of a plan ends as no_plan
    result.failure_reason =
        autonomous && manager.braking() ? FailureReason::kNoPlan : FailureReason::kTimeout;
    if (autonomous && !last_plan_problem.empty()) result.failure_detail = last_plan_problem;
  } else if (!failed_before) {
    const Eigen::Vector2d landed_xy = final_state.position.head<2>();
    if ((landed_xy - mission_end.head<2>()).norm() > 0.5)
      result.failure_reason = FailureReason::kNotAtGoal;
  }
  result.success = result.failure_reason == FailureReason::kNone;
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace quadsim::sim
