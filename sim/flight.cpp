#include "sim/flight.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>

#include "controllers/cascade.hpp"
#include "planner/manager/trajectory_manager.hpp"
#include "planner/manager/voxel_map_view.hpp"
#include "sim/depth_camera.hpp"
#include "sim/faults.hpp"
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

// the autonomous mission's setpoints: the manager's trajectory, in sim time from t0; with a
// planner latency (faults.planner.*), the trajectory the manager had when its last update's plan
// took effect
class ManagerReference final : public Reference {
 public:
  ManagerReference(const planner::manager::TrajectoryManager& m, double yaw, bool delayed)
      : m_(m), delayed_(delayed), published_{m.timeline(), m.braking()}, yaw0_(yaw), yaw_(yaw) {}
  /// The mission starts at sim time t0; the yaw profile starts again (sampling for drawing may
  /// have run it before).
  void setStart(double t0) {
    t0_ = t0;
    yaw_ = yaw0_;
    last_t_ = 0;
    pending_.clear();
    published_ = {m_.timeline(), m_.braking()};
  }
  /// After a manager update at sim time t that changed the trajectory: with a delay, it takes
  /// effect at `ready` (sim time).
  void updated(double ready) {
    if (delayed_) pending_.push_back({ready, {m_.timeline(), m_.braking()}});
  }
  /// Sim time t: the plans ready by then take effect.
  void advance(double t) {
    for (; !pending_.empty() && pending_.front().first <= t; pending_.pop_front())
      published_ = std::move(pending_.front().second);
  }
  /// Braking or holding after an emergency stop.
  bool braking() const { return delayed_ ? published_.braking : m_.braking(); }
  controllers::Setpoint sample(double t) const override {
    const planner::manager::Timeline& m = timeline();
    controllers::Setpoint sp;
    sp.position = m.evaluate(t0_ + t, 0);
    sp.velocity = m.evaluate(t0_ + t, 1);
    sp.acceleration = m.evaluate(t0_ + t, 2);
    sp.jerk = m.evaluate(t0_ + t, 3);
    // face where the trajectory goes 0.5 s from now, so that the depth camera (fixed to the
    // body) sees the space the vehicle is about to fly through; unwrapped, turning at most
    // kYawRate from the last sample
    const Eigen::Vector3d ahead = m.evaluate(t0_ + t + 0.5, 1);
    const double dt = std::clamp(t - last_t_, 0.0, 0.1);
    last_t_ = t;
    if (ahead.head<2>().norm() > 0.3) {
      double target = std::atan2(ahead.y(), ahead.x());
      while (target - yaw_ > std::numbers::pi) target -= 2 * std::numbers::pi;
      while (target - yaw_ < -std::numbers::pi) target += 2 * std::numbers::pi;
      yaw_ += std::clamp(target - yaw_, -kYawRate * dt, kYawRate * dt);
    } else if (braking()) {
      // held after an emergency stop: turn slowly to map the space around (unknown space near
      // the vehicle counts as blocked, so a vehicle that only looked ahead can be boxed in)
      yaw_ += kScanRate * dt;
    }
    sp.yaw = yaw_;
    return sp;
  }
  double duration() const override { return timeline().endTime() - t0_; }

 private:
  struct Published {
    planner::manager::Timeline timeline;
    bool braking = false;
  };
  const planner::manager::Timeline& timeline() const {
    return delayed_ ? published_.timeline : m_.timeline();
  }
  static constexpr double kYawRate = 2.5;   // rad/s
  static constexpr double kScanRate = 0.8;  // rad/s, while held
  const planner::manager::TrajectoryManager& m_;
  const bool delayed_;
  Published published_;                               // what the controller flies (delayed)
  std::deque<std::pair<double, Published>> pending_;  // ... and what it will, from when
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
        throw InputError("--reference waypoints: world '" + s.world.name +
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
  throw InputError("--reference: must be hover, figure8, waypoints or planner (got '" + text +
                   "')");
}

namespace {

const Config& validated(const Config& c) {
  validate(c);
  return c;
}

planner::manager::ManagerParams managerParams(const Config& cfg) {
  planner::manager::ManagerParams p = cfg.planner;
  p.local.optimizer.max_velocity = cfg.reference.waypoint_max_speed_mps;
  p.local.optimizer.max_acceleration = cfg.reference.waypoint_max_accel_mps2;
  return p;
}

// One flight, in stages: each physics step runs the control tick (at the control rate), the
// ground-truth clearance, the timeline, perception, planning and the callbacks, then steps the
// physics; finish() turns the loop's state into the outcome.
class Flight {
 public:
  explicit Flight(const FlightSetup& s);
  FlightResult run();

 private:
  using State = controllers::VehicleState;
  // the take-off, mission and landing references, and the time limit
  void prepareReferences();
  // safety checks, state machine, setpoint, cascade, disturbance and metrics; false when the
  // state is no longer finite (the physics cannot continue)
  bool controlTick(double t, const State& st);
  void advanceStateMachine(double t, const State& st, double tracking_error);
  // a landing or emergency descent that ended in the air goes on until touchdown
  void continueDescent(double t);
  // landing, or descending in an emergency (loop.emergency_action "descend")
  bool descending() const;
  // landing with the legs on the ground: no horizontal position control (see the definition)
  void holdOnGround(const State& est);
  // the rotors' thrusts as the motors deliver them (faults.motor.*)
  const std::vector<double>& deliveredThrusts(double t);
  // gusts (loop.disturbance_*) and steady wind (faults.wind.*)
  void applyExternalForce();
  void recordControlMetrics(double t, const State& st, bool airborne);
  void sampleClearance(double t, const State& st);
  void recordTimeline(double t, const State& st);
  // depth frames at the camera's rate, registered with the estimated pose, into the voxel map
  // after faults.camera.latency_s
  void perceive(double t, const State& st);
  void integrate(DepthFrame& frame, const State& st);
  void countDepthReturns(const DepthFrame& frame);
  // the trajectory manager at 10 Hz and after each map update, during the mission
  void plan(double t, const State& st);
  // loop.max_hold_s: a stop with no plan to go on that lasts this long ends the mission
  void giveUpAfterLongHold(double t);
  void recordPlannerReport(double t, const State& st, const planner::manager::UpdateReport& report,
                           double update_ms);
  void callbacks(double t);
  FrameContext frameContext(double t) const;
  // a collision after the physics step ends the run
  bool collided(long step);
  FlightResult finish(long step, long max_steps);

  void enter(FlightState to, double t, const std::string& why, const Reference* ref);
  void enterEmergency(double t, FailureReason why, const State& st);

  // the setup, the world and what flies in it
  const FlightSetup& s_;
  const std::chrono::steady_clock::time_point wall_start_ = std::chrono::steady_clock::now();
  const Config& cfg_;
  const LoopConfig& loop_;
  const Eigen::AlignedBox3d world_bounds_, planning_bounds_;
  MujocoWorld mw_;
  const controllers::VehicleParams vehicle_;
  controllers::CascadeController controller_;
  std::unique_ptr<worlds::ClearanceQuery> clearance_;
  controllers::FlightStateMachine fsm_;
  FlightResult result_;
  const bool autonomous_;
  std::unique_ptr<DepthCamera> camera_;
  std::deque<std::pair<double, DepthFrame>> frames_;  // captured, integrated from the time given
  std::vector<DepthFrame> spare_frames_;  // integrated (their storage reused frame after frame)
  StateEstimator estimator_;
  const Eigen::Vector3d wind_force_;

  // the plan: take-off, mission, landing
  const double dt_;
  const int control_every_;
  const double control_dt_, yaw_;
  const Eigen::Vector3d start_, hover_point_;
  const double ground_z_;  // slightly below the ground, to touch down
  std::unique_ptr<Reference> takeoff_, mission_, landing_;
  planner::manager::TrajectoryManager manager_;
  ManagerReference* manager_reference_ = nullptr;
  std::optional<planner::trajectory::PiecewisePolynomial> global_;
  Eigen::Vector3d mission_end_ = Eigen::Vector3d::Zero();
  double planned_end_ = 0, time_limit_ = 0;

  // planning state
  std::vector<Eigen::Vector3d> planned_path_;
  std::string last_plan_problem_;
  double next_replan_ = 0;
  double planner_busy_until_ = 0;          // faults.planner.latency_s: no update before then
  std::uint64_t planned_map_version_ = 0;  // the map version the manager last checked

  // loop state
  std::unique_ptr<Reference> held_;  // hold or emergency references created on the way
  const Reference* active_ = nullptr;
  double phase_start_ = 0, hover_until_ = 0, slow_on_ground_since_ = -1, landed_time_ = -1;
  double on_ground_since_ = -1;  // s: since when the legs touch the ground without a break
  double takeoff_time_ = -1;
  double held_since_ = -1;  // s: start of the current stop of the autonomous mission, -1: none
  bool mission_done_ = false, emergency_ = false;
  bool descent_continued_ = false;  // continueDescent() has begun in this phase
  FailureReason emergency_reason_ = FailureReason::kNone;
  double error_sq_sum_ = 0, mission_path_m_ = 0;
  long error_count_ = 0;
  std::vector<double> thrusts_, delivered_;  // commanded, and as the motors deliver them
  const std::vector<double>* delivered_now_ = &thrusts_;  // one of them
  controllers::Setpoint setpoint_;
  double last_clearance_ = std::numeric_limits<double>::infinity();
  std::mt19937_64 rng_;
  // lost depth frames: a stream of their own, so that the other random draws stay the same
  std::mt19937_64 frame_loss_rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d disturbance_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_position_;
  double next_timeline_ = 0, next_clearance_ = 0, next_frame_ = 0, next_progress_ = 0;
  double next_depth_ = 0;
};

Flight::Flight(const FlightSetup& s)
    : s_(s),
      cfg_(validated(s.config)),
      loop_(cfg_.loop),
      world_bounds_(s.world.bounds_min, s.world.bounds_max),
      planning_bounds_(s.world.bounds_min + Eigen::Vector3d::Constant(loop_.bounds_margin_m),
                       s.world.bounds_max - Eigen::Vector3d::Constant(loop_.bounds_margin_m)),
      mw_(s.world, s.model_path, loop_.physics_rate_hz),
      vehicle_(mw_.vehicleParams()),
      controller_(vehicle_, cfg_.controller, controllers::Mixer(mw_.rotors())),
      autonomous_(s.reference == ReferenceKind::kPlanner),
      estimator_(cfg_.faults.estimate, cfg_.faults.odometry, s.seed ^ 0x3c6ef372fe94f82bULL),
      wind_force_(windForce(cfg_.faults.wind)),
      dt_(mw_.model()->opt.timestep),
      control_every_(static_cast<int>(std::lround(loop_.physics_rate_hz / loop_.control_rate_hz))),
      control_dt_(dt_ * control_every_),
      yaw_(s.world.start_yaw_deg * std::numbers::pi / 180.0),
      // where the vehicle believes it starts (the true start without estimate faults): the
      // references are flown in the estimate's frame
      start_(estimator_.estimate(mw_.state(), 0).position),
      hover_point_(start_ + Eigen::Vector3d(0, 0, loop_.takeoff_altitude_m)),
      ground_z_(mw_.restHeight() - 0.1),
      manager_(managerParams(cfg_)),
      thrusts_(static_cast<size_t>(mw_.model()->nu), 0.0),
      rng_(s.seed),
      frame_loss_rng_(s.seed ^ 0x6a09e667f3bcc909ULL),
      last_position_(start_) {
  if (s.measure_clearance)
    clearance_ = std::make_unique<worlds::ClearanceQuery>(s.world, cfg_.vehicle.envelope);
  // perception: depth camera and voxel map
  if (cfg_.perception.enabled || autonomous_) {
    camera_ =
        std::make_unique<DepthCamera>(mw_, cfg_.perception.camera, s.seed ^ 0x9e3779b97f4a7c15ULL);
    result_.map =
        std::make_shared<planner::map::VoxelMap>(mapParams(cfg_.perception), mw_.state().position);
  }
  prepareReferences();
  setpoint_.position = start_;
  setpoint_.yaw = yaw_;
  result_.min_clearance_m = std::numeric_limits<double>::infinity();
}

void Flight::prepareReferences() {
  takeoff_ = makeRestToRest({start_, hover_point_}, yaw_, loop_.takeoff_speed_mps, 2.0);
  // the autonomous mission: a minimum-snap global trajectory through the waypoints to the goal,
  // flown by the trajectory manager, which replans what the map shows in collision
  if (autonomous_) {
    std::vector<Eigen::Vector3d> points{hover_point_};
    for (const auto& p : worlds::missionPoints(s_.world)) points.push_back(p);
    if (points.size() < 2)
      throw InputError("--reference planner: world '" + s_.world.name +
                       "' has neither waypoints nor a goal");
    const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
    global_ = planner::trajectory::minimumSnap(points, {hover_point_, zero, zero},
                                               cfg_.reference.waypoint_max_speed_mps,
                                               cfg_.reference.waypoint_max_accel_mps2);
    manager_.setGlobal(*global_, 0.0);
    const bool delayed = cfg_.faults.planner.latency_s > 0 || cfg_.faults.planner.measured_latency;
    auto r = std::make_unique<ManagerReference>(manager_, yaw_, delayed);
    manager_reference_ = r.get();
    mission_ = std::move(r);
    result_.global_path = samplePiece(*manager_.global());
  } else {
    mission_ = makeMission(s_, hover_point_, yaw_);
  }
  planned_path_ = result_.global_path;
  mission_end_ = mission_->sample(mission_->duration()).position;
  landing_ =
      makeRestToRest({mission_end_, Eigen::Vector3d(mission_end_.x(), mission_end_.y(), ground_z_)},
                     yaw_, loop_.land_speed_mps, 1.0);
  planned_end_ = takeoff_->duration() + 0.5 + 2 * loop_.hover_time_s + mission_->duration() +
                 landing_->duration() + 1.0;
  time_limit_ = std::min(planned_end_ + loop_.extra_time_s,
                         std::max(s_.world.time_limit_s, planned_end_ + 5.0));
  appendSamples(result_.reference_path, *takeoff_);
  appendSamples(result_.reference_path, *mission_);
  appendSamples(result_.reference_path, *landing_);
}

FlightResult Flight::run() {
  const long max_steps = static_cast<long>(std::ceil(time_limit_ / dt_));
  long step = 0;
  for (; step <= max_steps; ++step) {
    const double t = step * dt_;
    const State st = mw_.state();
    if (step % control_every_ == 0 && !controlTick(t, st)) break;
    sampleClearance(t, st);
    recordTimeline(t, st);
    perceive(t, st);
    plan(t, st);
    callbacks(t);
    // end of the run: landed, or a failure found by the state machine
    if (landed_time_ >= 0 && t >= landed_time_ + 0.5) break;
    if (result_.failure_reason != FailureReason::kNone) break;
    mj_step(mw_.model(), mw_.data());
    if (collided(step)) break;
  }
  if (s_.on_finish) s_.on_finish(frameContext(std::min(step, max_steps) * dt_));
  return finish(step, max_steps);
}

void Flight::enter(FlightState to, double t, const std::string& why, const Reference* ref) {
  if (fsm_.request(to, t, why)) {
    active_ = ref;
    phase_start_ = t;
    descent_continued_ = false;
    controller_.reset();
  }
}

void Flight::enterEmergency(double t, FailureReason why, const State& st) {
  emergency_ = true;
  emergency_reason_ = why;
  const Eigen::Vector3d p = st.position.allFinite() ? st.position : setpoint_.position;
  if (loop_.emergency_action == "hover") {
    held_ = makeHold(p, yaw_, loop_.hover_time_s);
  } else {
    held_ = makeRestToRest({p, Eigen::Vector3d(p.x(), p.y(), ground_z_)}, yaw_,
                           loop_.land_speed_mps, 1.0);
  }
  // the event names the cause: the reason without its "emergency_" prefix
  enter(FlightState::kEmergency, t, std::string(toString(why)).substr(10), held_.get());
}

bool Flight::controlTick(double t, const State& st) {
  // what the vehicle knows of its state: the estimate (the true state without estimate faults)
  const State est = estimator_.estimate(st, control_dt_);
  // safety checks
  const FlightState state = fsm_.state();
  const bool airborne = state == FlightState::kTakeOff || state == FlightState::kHover ||
                        state == FlightState::kMission || state == FlightState::kLand;
  const double tracking_error = (setpoint_.position - est.position).norm();
  const double tilt =
      std::acos(std::clamp(est.attitude.toRotationMatrix()(2, 2), -1.0, 1.0)) * kRadToDeg;
  if (!finite(st)) {
    if (airborne) enterEmergency(t, FailureReason::kEmergencyNonfiniteState, st);
    return false;
  } else if (airborne && tilt > loop_.safety.max_tilt_deg) {
    enterEmergency(t, FailureReason::kEmergencyTilt, est);
  } else if (airborne && state != FlightState::kLand &&
             tracking_error > loop_.safety.max_tracking_error_m) {
    enterEmergency(t, FailureReason::kEmergencyTrackingError, est);
  }
  if (airborne && estimator_.active())
    result_.estimate_error_max_m =
        std::max(result_.estimate_error_max_m, (est.position - st.position).norm());
  advanceStateMachine(t, est, tracking_error);

  // setpoint and control
  if (manager_reference_) manager_reference_->advance(t);
  if (active_) setpoint_ = active_->sample(t - phase_start_);
  continueDescent(t);
  holdOnGround(est);
  if (fsm_.state() == FlightState::kStart || fsm_.state() == FlightState::kLanded) {
    std::fill(thrusts_.begin(), thrusts_.end(), 0.0);
  } else {
    thrusts_ = controller_.update(est, setpoint_, control_dt_).rotor_thrusts;
  }
  delivered_now_ = &deliveredThrusts(t);
  mw_.setThrusts(*delivered_now_);
  applyExternalForce();
  recordControlMetrics(t, st, airborne);
  return true;
}

bool Flight::descending() const {
  const FlightState state = fsm_.state();
  return state == FlightState::kLand ||
         (state == FlightState::kEmergency && loop_.emergency_action == "descend");
}

void Flight::continueDescent(double t) {
  // a descent that ended above the ground (an estimate whose height is off) goes on at half the
  // landing speed until the legs touch
  if (!descending() || !active_) return;
  const double over = t - phase_start_ - active_->duration();
  if (over <= 0) return;
  // once begun it goes on (stopping at each touch would let the vehicle hop)
  if (!descent_continued_ && mw_.legsOnGround()) return;
  descent_continued_ = true;
  setpoint_.position.z() -= 0.5 * loop_.land_speed_mps * over;
  setpoint_.velocity.z() = -0.5 * loop_.land_speed_mps;
  setpoint_.acceleration.z() = 0;
}

void Flight::holdOnGround(const State& est) {
  // the legs on the ground hold the vehicle where it is: correcting a horizontal error (of the
  // estimate, or a wind's drift) by tilting would pivot it on a leg, the velocity loop's
  // integral growing while the ground keeps it from moving, until a propeller strikes the
  // ground. So, landing, the horizontal setpoint is wherever the vehicle is (as a flight
  // controller's land detector switches off horizontal control on ground contact)
  if (!descending() || !mw_.legsOnGround()) return;
  setpoint_.position.head<2>() = est.position.head<2>();
  setpoint_.velocity.head<2>().setZero();
  setpoint_.acceleration.head<2>().setZero();
  setpoint_.jerk.head<2>().setZero();
}

const std::vector<double>& Flight::deliveredThrusts(double t) {
  const FaultConfig& f = cfg_.faults;
  if (f.motor.thrust_factor >= 1 || t < f.motor.at_s) return thrusts_;
  delivered_ = thrusts_;
  delivered_[static_cast<size_t>(f.motor.index)] *= f.motor.thrust_factor;
  return delivered_;
}

void Flight::advanceStateMachine(double t, const State& st, double tracking_error) {
  const bool slow_on_ground = mw_.legsOnGround() && st.velocity.norm() < loop_.landed_speed_mps;
  switch (fsm_.state()) {
    case FlightState::kStart: {
      const double hover_fraction =
          vehicle_.mass * vehicle_.gravity /
          (controller_.mixer().rotors().size() * controller_.mixer().rotors()[0].max_thrust);
      const std::string problem = controllers::selfCheck(finite(st), vehicle_.mass, hover_fraction);
      if (problem.empty()) {
        enter(FlightState::kTakeOff, t, "self-check passed", takeoff_.get());
        takeoff_time_ = t;
      } else {
        result_.failure_reason = FailureReason::kSelfCheckFailed;
        fsm_.request(FlightState::kTakeOff, t, "self-check failed: " + problem);
      }
      break;
    }
    case FlightState::kTakeOff:
      if (t - phase_start_ >= takeoff_->duration() + 0.5 && tracking_error < 0.15) {
        held_ = makeHold(hover_point_, yaw_, loop_.hover_time_s);
        enter(FlightState::kHover, t, "take-off altitude reached", held_.get());
        hover_until_ = t + loop_.hover_time_s;
      }
      break;
    case FlightState::kHover:
      if (t >= hover_until_ && !mission_done_) {
        if (manager_reference_) {
          manager_.setGlobal(*global_, t);
          manager_reference_->setStart(t);
        }
        enter(FlightState::kMission, t, std::string("start ") + toString(s_.reference),
              mission_.get());
      } else if (t >= hover_until_ && mission_done_) {
        enter(FlightState::kLand, t, "mission complete", landing_.get());
      }
      break;
    case FlightState::kMission:
      if (t - phase_start_ >= mission_->duration() &&
          !(manager_reference_ && manager_reference_->braking())) {
        mission_done_ = true;
        held_ = makeHold(mission_end_, yaw_, loop_.hover_time_s);
        enter(FlightState::kHover, t, "reference finished", held_.get());
        hover_until_ = t + loop_.hover_time_s;
      }
      break;
    case FlightState::kLand:
    case FlightState::kEmergency:
      if (fsm_.state() == FlightState::kEmergency && loop_.emergency_action == "hover" &&
          t - phase_start_ >= loop_.hover_time_s && !mw_.legsOnGround()) {
        // emergency hover done: land where we are
        held_ = makeRestToRest(
            {st.position, Eigen::Vector3d(st.position.x(), st.position.y(), ground_z_)}, yaw_,
            loop_.land_speed_mps, 1.0);
        enter(FlightState::kLand, t, "emergency hover finished", held_.get());
        break;
      }
      // touched down: on the ground and slow for 0.3 s, or on the ground for 1 s whatever the
      // speed estimate says (a noisy estimate may never read slow for long: the vehicle would
      // sit on its legs with the motors on)
      if (mw_.legsOnGround()) {
        if (on_ground_since_ < 0) on_ground_since_ = t;
      } else {
        on_ground_since_ = -1;
      }
      if (slow_on_ground) {
        if (slow_on_ground_since_ < 0) slow_on_ground_since_ = t;
      } else {
        slow_on_ground_since_ = -1;
      }
      if ((slow_on_ground_since_ >= 0 && t - slow_on_ground_since_ >= 0.3) ||
          (on_ground_since_ >= 0 && t - on_ground_since_ >= 1.0)) {
        enter(FlightState::kLanded, t, "touched down", nullptr);
        landed_time_ = t;
      }
      break;
    case FlightState::kLanded:
      break;
  }
}

void Flight::applyExternalForce() {
  // seeded random disturbance force (Ornstein-Uhlenbeck) and the steady wind's, acting once off
  // the ground (on the ground, friction and the legs would hold the vehicle against them)
  const bool gusts = loop_.disturbance_force_std_n > 0;
  if (!gusts && wind_force_.isZero()) return;
  if (gusts) {
    const double decay = std::exp(-control_dt_ / loop_.disturbance_time_constant_s);
    const double kick = loop_.disturbance_force_std_n * std::sqrt(1 - decay * decay);
    for (int i = 0; i < 3; ++i) disturbance_[i] = decay * disturbance_[i] + kick * normal_(rng_);
  }
  mw_.setExternalForce(mw_.legsOnGround() ? Eigen::Vector3d::Zero()
                                          : Eigen::Vector3d(disturbance_ + wind_force_));
}

void Flight::recordControlMetrics(double t, const State& st, bool airborne) {
  if (fsm_.state() == FlightState::kMission) {
    const double e = (setpoint_.position - st.position).norm();
    error_sq_sum_ += e * e;
    ++error_count_;
    result_.tracking_max_m = std::max(result_.tracking_max_m, e);
    // where the mission's time goes
    const double speed = st.velocity.norm();
    result_.mission_time_s += control_dt_;
    mission_path_m_ += (st.position - last_position_).norm();
    if (manager_reference_ && manager_reference_->braking())
      (speed >= 0.1 ? result_.time_braking_s : result_.time_holding_s) += control_dt_;
    if (speed < 0.5 * cfg_.reference.waypoint_max_speed_mps)
      result_.time_below_half_speed_s += control_dt_;
  }
  if (airborne && result_.out_of_bounds_time_s < 0 && !world_bounds_.contains(st.position)) {
    result_.out_of_bounds_time_s = t;
    result_.out_of_bounds_position = st.position;
  }
  if (airborne) {
    result_.path_length_m += (st.position - last_position_).norm();
    result_.max_speed_mps = std::max(result_.max_speed_mps, st.velocity.norm());
  }
  last_position_ = st.position;
}

void Flight::sampleClearance(double t, const State& st) {
  if (!clearance_ || t < next_clearance_) return;
  const worlds::ClearanceResult c = clearance_->vehicle(st.position, st.attitude);
  last_clearance_ = c.distance;
  // vehicle-obstacle contacts only while an obstacle could be reached before the next sample
  // (the envelope moves at most speed x sample period plus its rotation); this keeps MuJoCo
  // from testing every obstacle geom against every vehicle geom at every step
  const worlds::VehicleEnvelope& env = cfg_.vehicle.envelope;
  const double arm = std::hypot(env.radius, std::abs(env.z_offset) + env.half_height);
  const double reach = (st.velocity.norm() + arm * st.body_rates.norm()) / loop_.clearance_rate_hz;
  mw_.setObstacleContacts(c.distance < kContactActivationDistance + 2 * reach);
  if (c.distance < result_.min_clearance_m) {
    result_.min_clearance_m = c.distance;
    result_.min_clearance_obstacle = c.nearest;
  }
  // sample at the configured rate near obstacles; farther away, wait as long as the clearance
  // cannot drop below kDenseClearance (speed bound: current speed and rotation of the
  // envelope plus 5 m/s of margin for acceleration, at most 0.5 s)
  double wait = 1.0 / loop_.clearance_rate_hz;
  if (c.distance > kDenseClearance) {
    const double bound = st.velocity.norm() + arm * st.body_rates.norm() + 5.0;
    wait = std::max(wait, std::min(0.5, (c.distance - kDenseClearance) / bound));
  }
  next_clearance_ = t + wait;
}

void Flight::recordTimeline(double t, const State& st) {
  if (t < next_timeline_) return;
  TimelineRow row;
  row.time = t;
  row.state = fsm_.state();
  row.position = st.position;
  row.velocity = st.velocity;
  row.reference = setpoint_.position;
  row.rpy_deg = rollPitchYawDeg(st.attitude);
  row.tracking_error = (setpoint_.position - st.position).norm();
  row.clearance = last_clearance_;
  row.thrusts = *delivered_now_;
  result_.timeline.push_back(row);
  if (fsm_.state() != FlightState::kStart && fsm_.state() != FlightState::kLanded)
    result_.flown_path.push_back(st.position);
  next_timeline_ += 1.0 / loop_.timeline_rate_hz;
}

void Flight::perceive(double t, const State& st) {
  if (!camera_) return;
  if (t >= next_depth_) {
    next_depth_ += 1.0 / cfg_.perception.camera.rate_hz;
    const double p_lost = cfg_.perception.camera.frame_loss;
    if (p_lost > 0 && std::uniform_real_distribution<double>(0, 1)(frame_loss_rng_) < p_lost) {
      ++result_.depth_frames_lost;
    } else {
      DepthFrame frame;
      if (!spare_frames_.empty()) {
        frame = std::move(spare_frames_.back());
        spare_frames_.pop_back();
      }
      camera_->capture(frame);
      // registered with the estimated pose (the true one without estimate faults)
      frame.world_from_optical = estimator_.poseError() * frame.world_from_optical;
      frames_.emplace_back(t + cfg_.faults.camera.latency_s, std::move(frame));
    }
  }
  for (; !frames_.empty() && frames_.front().first <= t; frames_.pop_front()) {
    integrate(frames_.front().second, st);
    spare_frames_.push_back(std::move(frames_.front().second));
  }
}

void Flight::integrate(DepthFrame& frame, const State& st) {
  result_.map->recenter(estimator_.poseError() * st.position);
  const auto integrate_start = std::chrono::steady_clock::now();
  result_.map->integrate(frame.image, frame.intrinsics, frame.world_from_optical);
  result_.map_integrate_ms.push_back(
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - integrate_start)
          .count());
  result_.depth_render_ms.push_back(frame.render_ms);
  if (s_.record_depth_returns) countDepthReturns(frame);
  ++result_.depth_frames;
}

void Flight::countDepthReturns(const DepthFrame& frame) {
  // the voxels that returns of this frame fall in, each counted once per frame
  std::unordered_set<std::uint64_t> seen;
  const auto& k = frame.intrinsics;
  for (int v = 0; v < frame.image.height; ++v)
    for (int u = 0; u < frame.image.width; ++u) {
      const float z = frame.image.at(u, v);
      if (!(z >= cfg_.perception.camera.min_range_m)) continue;
      const Eigen::Vector3d p = frame.world_from_optical *
                                Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      const std::uint64_t key = packIndex(result_.map->toIndex(p));
      if (seen.insert(key).second) ++result_.depth_return_frames[key];
    }
}

void Flight::plan(double t, const State& st) {
  if (!autonomous_ || fsm_.state() != FlightState::kMission || !result_.map ||
      (t < next_replan_ && result_.map->version() == planned_map_version_) ||
      t < planner_busy_until_)
    return;
  planned_map_version_ = result_.map->version();
  // unknown space counts as free (optimistic) except near the vehicle (ManagerParams::
  // unknown_near_m): the check at 10 Hz replans it once seen
  // ... and the world's bounds, less the vehicle's radius, are blocked
  const planner::manager::VoxelMapView view(*result_.map, planning_bounds_);
  const auto update_start = std::chrono::steady_clock::now();
  const auto report = manager_.update(t, view);
  const double update_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - update_start)
          .count();
  recordPlannerReport(t, st, report, update_ms);
  next_replan_ = t + loop_.replan_period_s;
  giveUpAfterLongHold(t);
  // faults.planner.*: a changed plan takes effect when it would have been ready
  if (report.outcome != planner::manager::UpdateOutcome::kClear) {
    const FaultConfig& f = cfg_.faults;
    const double latency =
        f.planner.latency_s + (f.planner.measured_latency ? update_ms / 1000 : 0.0);
    manager_reference_->updated(t + latency);
    planner_busy_until_ = t + latency;
  }
}

void Flight::giveUpAfterLongHold(double t) {
  if (!manager_.braking()) {
    held_since_ = -1;
    return;
  }
  if (held_since_ < 0) held_since_ = t;
  result_.longest_hold_s = std::max(result_.longest_hold_s, t - held_since_);
  if (loop_.max_hold_s > 0 && t - held_since_ >= loop_.max_hold_s) {
    std::ostringstream why;
    why << "held " << loop_.max_hold_s << " s with no plan to go on";
    if (!last_plan_problem_.empty()) why << " (last: " << last_plan_problem_ << ")";
    result_.failure_reason = FailureReason::kNoPlan;
    result_.failure_detail = why.str();
  }
}

void Flight::recordPlannerReport(double t, const State& st,
                                 const planner::manager::UpdateReport& report, double update_ms) {
  using planner::manager::UpdateOutcome;
  // the distance field of eni / ei: rebuilt after each map update (mapping time)
  if (report.esdf_built) result_.esdf_ms.push_back(report.esdf_ms);
  if (report.plan) {
    result_.frontend_ms.push_back(report.plan->frontend_ms);
    result_.optimizer_ms.push_back(report.plan->optimizer_ms);
    // the whole step: the check, the local grids read from the map, front and back end
    result_.replan_ms.push_back(update_ms);
    result_.runs_computed.push_back(static_cast<double>(report.plan->runs_computed));
    result_.local_plans = manager_.localPlans();
    result_.grid_reuses = manager_.gridReuses();
  }
  if (report.outcome == UpdateOutcome::kReplanned || report.outcome == UpdateOutcome::kResumed ||
      report.outcome == UpdateOutcome::kRepositioned) {
    // the part just spliced in (earlier ones are drawn already)
    result_.local_paths.push_back(samplePiece(*planner::manager::makePiece(*report.plan->spline)));
    result_.guide_paths.push_back(report.plan->guide);
    result_.local_path_times.push_back(t);
    ++result_.replans;
    last_plan_problem_.clear();
  } else if (report.outcome == UpdateOutcome::kEmergencyStop) {
    ++result_.emergency_stops;
    last_plan_problem_ = report.detailText();
  } else if (report.outcome == UpdateOutcome::kKeptInMargin) {
    ++result_.margin_keeps;
    last_plan_problem_ = report.detailText();
  } else if (report.outcome != UpdateOutcome::kClear) {
    last_plan_problem_ = report.detailText();
  }
  if (s_.on_plan_failure && report.plan &&
      report.plan->status != planner::manager::LocalPlanStatus::kSuccess && manager_.lastProblem())
    s_.on_plan_failure(t, *manager_.lastProblem());
  if (report.outcome != UpdateOutcome::kClear) {
    FlightResult::PlannerEvent e{t,
                                 toString(report.outcome),
                                 report.detailText(),
                                 report.collision_time,
                                 st.position,
                                 report.plan ? report.plan->attempts : 0,
                                 update_ms};
    if (report.plan && manager_.lastProblem()) {
      e.planned = true;
      e.plan_from = manager_.lastProblem()->start.position;
      e.plan_to = manager_.lastProblem()->end.position;
      const std::vector<Eigen::Vector3d>& guide = report.plan->guide;
      for (size_t i = 1; i < guide.size(); ++i)
        e.guide_length_m += (guide[i] - guide[i - 1]).norm();
    }
    result_.planner_events.push_back(std::move(e));
    planned_path_.clear();
    for (double u = t; u < std::min(manager_.endTime(), t + 60.0); u += 0.05)
      planned_path_.push_back(manager_.evaluate(u, 0));
  }
}

FrameContext Flight::frameContext(double t) const {
  FrameContext frame;
  frame.world = &mw_;
  frame.time = t;
  frame.state = fsm_.state();
  frame.reference_path = &result_.reference_path;
  frame.flown_path = &result_.flown_path;
  frame.map = result_.map.get();
  if (autonomous_) {
    frame.planned_path = &planned_path_;
    frame.local_paths = &result_.local_paths;
    frame.guide_paths = &result_.guide_paths;
    frame.local_path_times = &result_.local_path_times;
    if (!result_.planner_events.empty()) {
      frame.planner_outcome = result_.planner_events.back().outcome;
      frame.planner_outcome_time = result_.planner_events.back().time;
    }
  }
  return frame;
}

void Flight::callbacks(double t) {
  if (s_.on_frame && s_.frame_rate_hz > 0 && t >= next_frame_) {
    s_.on_frame(frameContext(t));
    next_frame_ += 1.0 / s_.frame_rate_hz;
  }
  if (s_.on_progress && t >= next_progress_) {
    s_.on_progress(t, planned_end_, fsm_.state());
    next_progress_ += 1.0;
  }
}

bool Flight::collided(long step) {
  const auto c = mw_.collision();
  if (!c) return false;
  result_.collided = true;
  result_.collision_with = c->obstacle;
  result_.collision_time_s = (step + 1) * dt_;
  fsm_.request(FlightState::kEmergency, result_.collision_time_s,
               "collision of " + c->vehicle_geom + " with " + c->obstacle);
  return true;
}

FlightResult Flight::finish(long step, long max_steps) {
  const State final_state = mw_.state();
  FlightResult& r = result_;
  r.sim_time_s = std::min(step, max_steps) * dt_;
  r.final_position = final_state.position;
  r.events = fsm_.events();
  r.odometry_jumps = estimator_.jumps();
  r.tracking_rms_m = error_count_ ? std::sqrt(error_sq_sum_ / error_count_) : 0.0;
  if (takeoff_time_ >= 0)
    r.flight_time_s = (landed_time_ >= 0 ? landed_time_ : r.sim_time_s) - takeoff_time_;
  r.avg_speed_mps = r.flight_time_s > 0 ? r.path_length_m / r.flight_time_s : 0;
  r.avg_mission_speed_mps = r.mission_time_s > 0 ? mission_path_m_ / r.mission_time_s : 0;
  const bool failed_before = r.failure_reason != FailureReason::kNone;
  if (r.collided) {
    r.failure_reason = FailureReason::kCollision;
  } else if (r.out_of_bounds_time_s >= 0) {
    r.failure_reason = FailureReason::kOutOfBounds;
  } else if (emergency_) {
    r.failure_reason = emergency_reason_;
  } else if (!failed_before && fsm_.state() != FlightState::kLanded) {
    // an autonomous mission stopped for want of a plan ends as no_plan
    r.failure_reason = autonomous_ && manager_reference_->braking() ? FailureReason::kNoPlan
                                                                    : FailureReason::kTimeout;
    if (autonomous_ && !last_plan_problem_.empty()) r.failure_detail = last_plan_problem_;
  } else if (!failed_before) {
    const Eigen::Vector2d landed_xy = final_state.position.head<2>();
    if ((landed_xy - mission_end_.head<2>()).norm() > 0.5)
      r.failure_reason = FailureReason::kNotAtGoal;
  }
  r.success = r.failure_reason == FailureReason::kNone;
  r.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start_).count();
  return std::move(result_);
}

}  // namespace

FlightResult fly(const FlightSetup& s) { return Flight(s).run(); }

}  // namespace quadsim::sim
