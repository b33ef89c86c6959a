// Fault models: the state estimator's error processes, and each fault's effect on a flight.

#include "sim/faults.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/flight.hpp"
#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

constexpr double kDt = 0.002;  // s, the control period

controllers::VehicleState still() {
  controllers::VehicleState s;
  s.position = Eigen::Vector3d(1, 2, 1.5);
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  return s;
}

worlds::World world(const std::string& name) {
  return worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/" + name + ".yaml");
}

FlightSetup hover(double seconds) {
  FlightSetup s;
  s.world = world("empty");
  s.reference = ReferenceKind::kHover;
  s.duration_s = seconds;
  return s;
}

TEST(StateEstimator, WithoutFaultsTheEstimateIsTheTruth) {
  StateEstimator e(EstimateFaults{}, OdometryFaults{}, 1);
  EXPECT_FALSE(e.active());
  const controllers::VehicleState s = still();
  const controllers::VehicleState est = e.estimate(s, kDt);
  EXPECT_EQ(est.position, s.position);
  EXPECT_EQ(est.attitude.coeffs(), s.attitude.coeffs());
  EXPECT_TRUE(e.poseError().isApprox(Eigen::Isometry3d::Identity()));
}

TEST(StateEstimator, NoiseHasTheConfiguredStdAndCorrelationTime) {
  EstimateFaults f;
  f.position_noise_m = 0.02;
  f.noise_time_constant_s = 0.2;
  StateEstimator e(f, {}, 7);
  const controllers::VehicleState s = still();
  const int n = 200000, lag = 100;  // 400 s; the lag is one correlation time
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = e.estimate(s, kDt).position.x() - s.position.x();
  double sum2 = 0, lagged = 0;
  for (int i = 0; i < n; ++i) sum2 += x[i] * x[i];
  for (int i = lag; i < n; ++i) lagged += x[i] * x[i - lag];
  const double var = sum2 / n;
  EXPECT_NEAR(std::sqrt(var), 0.02, 0.003);
  EXPECT_NEAR(lagged / (n - lag) / var, std::exp(-1.0), 0.1);
}

TEST(StateEstimator, BiasesAreConstantPerFlightAndSeeded) {
  EstimateFaults f;
  f.position_bias_m = 0.05;
  const controllers::VehicleState s = still();
  StateEstimator a(f, {}, 3), b(f, {}, 3), c(f, {}, 4);
  const Eigen::Vector3d bias = a.estimate(s, kDt).position - s.position;
  EXPECT_GT(bias.norm(), 1e-4);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(a.estimate(s, kDt).position - s.position, bias);
  EXPECT_EQ(b.estimate(s, kDt).position - s.position, bias);
  EXPECT_NE(c.estimate(s, kDt).position - s.position, bias);
}

TEST(StateEstimator, DriftIsAShareOfTheDistanceFlown) {
  OdometryFaults f;
  f.drift_per_m = 0.01;
  StateEstimator e({}, f, 5);
  controllers::VehicleState s = still();
  // standing still: no drift
  for (int i = 0; i < 5000; ++i) e.estimate(s, kDt);
  EXPECT_LT((e.estimate(s, kDt).position - s.position).norm(), 1e-12);
  // 100 m at 2 m/s: about 1 m (the direction wanders slowly, so a little less)
  for (int i = 0; i < 25000; ++i) {
    s.position.x() += 2.0 * kDt;
    e.estimate(s, kDt);
  }
  const double error = (e.estimate(s, kDt).position - s.position).norm();
  EXPECT_GT(error, 0.8);
  EXPECT_LE(error, 1.0 + 1e-9);
}

TEST(StateEstimator, JumpsArriveAtTheirRateWithTheirSize) {
  OdometryFaults f;
  f.jump_rate_hz = 0.5;
  f.jump_m = 0.1;
  StateEstimator e({}, f, 9);
  const controllers::VehicleState s = still();
  Eigen::Vector3d last = s.position;
  for (int i = 0; i < 500000; ++i) {  // 1000 s
    const Eigen::Vector3d p = e.estimate(s, kDt).position;
    const double step = (p - last).norm();
    EXPECT_TRUE(step < 1e-12 || std::abs(step - 0.1) < 1e-9) << step;
    last = p;
  }
  EXPECT_GT(e.jumps(), 430);  // 500 expected; Poisson std 22
  EXPECT_LT(e.jumps(), 570);
}

TEST(StateEstimator, ThePoseErrorMapsTheTruePoseOntoTheEstimate) {
  EstimateFaults f;
  f.position_noise_m = 0.05;
  f.attitude_noise_deg = 2;
  f.attitude_bias_deg = 1;
  StateEstimator e(f, {}, 11);
  const controllers::VehicleState s = still();
  const controllers::VehicleState est = e.estimate(s, kDt);
  Eigen::Isometry3d truth = Eigen::Isometry3d::Identity(), estimated = truth;
  truth.linear() = s.attitude.toRotationMatrix();
  truth.translation() = s.position;
  estimated.linear() = est.attitude.toRotationMatrix();
  estimated.translation() = est.position;
  EXPECT_TRUE((e.poseError() * truth).isApprox(estimated, 1e-9));
  EXPECT_GT(est.attitude.angularDistance(s.attitude), 1e-4);
}

TEST(Faults, WindForceIsTheDragTimesTheWindAlongItsDirection) {
  WindFaults f;
  EXPECT_EQ(windForce(f), Eigen::Vector3d::Zero());
  f.speed_mps = 2;
  f.direction_deg = 90;
  EXPECT_TRUE(windForce(f).isApprox(Eigen::Vector3d(0, 0.5, 0), 1e-12)) << windForce(f);
}

// flights under each fault: the fault acts, the vehicle copes at a realistic level

TEST(Faults, EstimateNoiseIsWhatTheControllerFlies) {
  FlightSetup s = hover(6);
  const FlightResult clean = fly(s);
  s.config.faults.estimate.position_noise_m = 0.02;
  s.config.faults.estimate.velocity_noise_mps = 0.05;
  s.config.faults.estimate.attitude_noise_deg = 0.5;
  const FlightResult noisy = fly(s);
  ASSERT_TRUE(noisy.success) << toString(noisy.failure_reason);
  EXPECT_EQ(clean.estimate_error_max_m, 0);
  EXPECT_GT(noisy.estimate_error_max_m, 0.02);
  EXPECT_LT(noisy.estimate_error_max_m, 0.15);
  // the true position follows the estimate's error: tracked worse than without it
  EXPECT_GT(noisy.tracking_rms_m, clean.tracking_rms_m + 0.005);
  EXPECT_LT(noisy.tracking_rms_m, 0.1);
  const FlightResult again = fly(s);  // seeded
  EXPECT_EQ(again.tracking_rms_m, noisy.tracking_rms_m);
}

TEST(Faults, OdometryDriftGrowsAlongTheWaypointFlight) {
  FlightSetup s;
  s.world = world("default");
  s.reference = ReferenceKind::kWaypoints;
  s.config.faults.odometry.drift_per_m = 0.01;
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  EXPECT_GT(r.estimate_error_max_m, 0.5 * 0.01 * r.path_length_m);
  EXPECT_LT(r.estimate_error_max_m, 0.01 * r.path_length_m + 1e-6);
}

TEST(Faults, OdometryJumpsMoveTheEstimate) {
  FlightSetup s = hover(10);
  s.config.faults.odometry.jump_rate_hz = 0.3;
  s.config.faults.odometry.jump_m = 0.1;
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  EXPECT_GT(r.odometry_jumps, 0);
  EXPECT_GE(r.estimate_error_max_m, 0.1 - 1e-9);
}

// a position estimate off by a bias: the flight is flown in the estimate's frame from take-off
// on, and where the height reads low the landing reference ends in the air and the descent goes
// on to touchdown (without that, such flights hovered above the ground until the time limit)
TEST(Faults, ABiasedPositionEstimateStillLands) {
  int continued = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    FlightSetup s = hover(2);
    s.seed = seed;
    s.config.faults.estimate.position_bias_m = 0.15;
    const FlightResult r = fly(s);
    EXPECT_TRUE(r.success) << "seed " << seed << ": " << toString(r.failure_reason);
    // the reference went on below the landing's end (0.1 m below the resting height)
    double lowest = 0;
    for (const TimelineRow& row : r.timeline) lowest = std::min(lowest, row.reference.z());
    continued += lowest < -0.06;
  }
  EXPECT_GT(continued, 0);
}

// landing on an estimate that jumps (odometry jumps at 3 Hz): with the legs on the ground the
// horizontal setpoint is where the vehicle is, so that the position loop does not tilt it about
// a leg towards where the estimate says it should be (its integral growing while the ground
// holds the vehicle) until a propeller strikes the ground
TEST(Faults, ALandingOnAJumpingEstimateStaysLevel) {
  double worst_tilt = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    FlightSetup s = hover(1);
    s.seed = seed;
    s.config.faults.odometry.jump_rate_hz = 3.0;
    s.config.faults.odometry.jump_m = 0.15;
    const FlightResult r = fly(s);
    // (the jumps add up to a random walk: where it lands may be off the goal)
    EXPECT_FALSE(r.collided) << "seed " << seed << ": " << r.collision_with;
    EXPECT_EQ(
        r.failure_reason == FailureReason::kNone || r.failure_reason == FailureReason::kNotAtGoal,
        true)
        << "seed " << seed << ": " << toString(r.failure_reason);
    // from 0.2 s after the first contact on (the legs' rest height is the take-off height)
    double contact = -1;
    for (const TimelineRow& row : r.timeline) {
      if (row.state != controllers::FlightState::kLand) continue;
      if (contact < 0 && row.position.z() < r.timeline.front().position.z() + 0.01)
        contact = row.time;
      if (contact >= 0 && row.time >= contact + 0.2)
        worst_tilt =
            std::max(worst_tilt, std::max(std::abs(row.rpy_deg.x()), std::abs(row.rpy_deg.y())));
    }
  }
  EXPECT_LT(worst_tilt, 20.0);
}

TEST(Faults, ANoisySpeedEstimateStillTouchesDown) {
  // 0.2 m/s of noise per axis: the estimated speed is seldom below loop.landed_speed_mps
  // (0.1 m/s) for 0.3 s, so touchdown also counts a second on the legs
  FlightSetup s = hover(1);
  s.config.faults.estimate.velocity_noise_mps = 0.2;
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  double land = -1, landed = -1;
  for (const controllers::FlightEvent& e : r.events) {
    if (e.to == controllers::FlightState::kLand) land = e.time;
    if (e.to == controllers::FlightState::kLanded) landed = e.time;
  }
  ASSERT_GT(land, 0);
  ASSERT_GT(landed, land);
  EXPECT_LT(landed - land, 15.0);
}

TEST(Faults, AMotorAt80PercentIsCompensatedAndADeadOneIsNot) {
  FlightSetup s = hover(8);  // the mission phase: 5.0-13.0 s
  s.config.faults.motor.index = 1;
  s.config.faults.motor.at_s = 5.5;
  s.config.faults.motor.thrust_factor = 0.8;
  const FlightResult weak = fly(s);
  ASSERT_TRUE(weak.success) << toString(weak.failure_reason);
  // a dip when the thrust goes, then held again (the integrators take the torque)
  double dip = 0, after = 0;
  for (const TimelineRow& row : weak.timeline) {
    if (row.state != controllers::FlightState::kMission) continue;
    dip = std::max(dip, row.tracking_error);
    if (row.time > 10.5) after = std::max(after, row.tracking_error);
  }
  EXPECT_GT(dip, 0.03);
  EXPECT_LT(dip, 0.3);
  EXPECT_LT(after, 0.04);
  s.config.faults.motor.thrust_factor = 0.0;
  const FlightResult dead = fly(s);
  EXPECT_FALSE(dead.success);
}

TEST(Faults, SteadyWindTiltsTheHoveringVehicleIntoIt) {
  FlightSetup s = hover(6);
  s.config.faults.wind.speed_mps = 2;
  s.config.faults.wind.direction_deg = 90;  // towards +y: 0.5 N
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  // the last seconds of the mission: roll to lean into the wind (thrust towards -y), by about
  // atan(0.5 N / (m g))
  double roll = 0;
  int rows = 0;
  for (const TimelineRow& row : r.timeline)
    if (row.state == controllers::FlightState::kMission && row.time > r.timeline.back().time - 8) {
      roll += row.rpy_deg.x();
      ++rows;
    }
  ASSERT_GT(rows, 50);
  roll /= rows;
  EXPECT_GT(roll, 1.5);
  EXPECT_LT(roll, 3.5);
}

TEST(Faults, CameraLatencyDelaysTheMap) {
  // the first map update after take-off's first frame: without latency at once, with 0.3 s of
  // latency 0.3 s later
  const auto first_update = [](double latency) {
    FlightSetup s = hover(1);
    s.world = world("default");
    s.config.perception.enabled = true;
    s.config.faults.camera.latency_s = latency;
    s.frame_rate_hz = 1000;
    double first = -1;
    s.on_frame = [&first](const FrameContext& f) {
      if (first < 0 && f.map && f.map->version() > 0) first = f.time;
    };
    fly(s);
    return first;
  };
  const double now = first_update(0), later = first_update(0.3);
  ASSERT_GE(now, 0);
  EXPECT_NEAR(later - now, 0.3, 0.0015);
}

TEST(Faults, PlannerLatencyKeepsThePlannerBusy) {
  FlightSetup s;
  s.world = world("demo");
  s.reference = ReferenceKind::kPlanner;
  s.config.faults.planner.latency_s = 0.3;
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  ASSERT_GE(r.planner_events.size(), 2u);
  // an update that changed the trajectory keeps the planner busy for the latency
  for (size_t i = 1; i < r.planner_events.size(); ++i)
    EXPECT_GE(r.planner_events[i].time - r.planner_events[i - 1].time, 0.3 - 1e-9);
}

}  // namespace
}  // namespace quadsim::sim
