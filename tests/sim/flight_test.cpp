// Closed-loop flights: the cascade inside the MuJoCo physics loop.

#include "sim/flight.hpp"

#include <gtest/gtest.h>

#include "sim/outputs.hpp"
#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

worlds::World world(const std::string& name) {
  return worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/" + name + ".yaml");
}

TEST(Flight, HoverHoldsPositionWithin2cmAfterSettling) {
  FlightSetup s;
  s.world = world("empty");
  s.reference = ReferenceKind::kHover;
  s.duration_s = 8.0;
  s.config.loop.disturbance_force_std_n = 0.15;  // a light breeze, so that holding is work
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  // the whole Mission phase comes after take-off and 1.5 s of hover: it is settled
  double worst = 0;
  int rows = 0;
  for (const TimelineRow& row : r.timeline) {
    if (row.state != controllers::FlightState::kMission) continue;
    worst = std::max(worst, row.tracking_error);
    ++rows;
  }
  EXPECT_GT(rows, 300);
  EXPECT_LE(worst, 0.02);
  EXPECT_GT(worst, 0.0);
}

TEST(Flight, Figure8At2mpsTrackedWithin10cmRms) {
  FlightSetup s;
  s.world = world("default");
  s.reference = ReferenceKind::kFigure8;
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  EXPECT_LE(r.tracking_rms_m, 0.10);
  EXPECT_GT(r.max_speed_mps, 1.9);  // the reference really reached 2 m/s
  EXPECT_FALSE(r.collided);
  EXPECT_GT(r.min_clearance_m, 0.5);
  // landed where it took off
  EXPECT_LT(r.final_position.head<2>().norm(), 0.1);
}

TEST(Flight, WaypointsThroughTheDefaultWorld) {
  FlightSetup s;
  s.world = world("default");
  s.reference = ReferenceKind::kWaypoints;
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  EXPECT_LT((r.final_position.head<2>() - s.world.goal->head<2>()).norm(), 0.5);
  EXPECT_GT(r.min_clearance_m, 0.1);
}

TEST(Flight, FlyingIntoAWallIsACollision) {
  FlightSetup s;
  s.world = world("wall");
  s.reference = ReferenceKind::kWaypoints;
  const FlightResult r = fly(s);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.collided);
  EXPECT_EQ(r.failure_reason, FailureReason::kCollision);
  EXPECT_EQ(r.collision_with, "walls[0]");
  // the wall's face is at x = 3.85 m; the rotors reach 0.19 m ahead of the body origin
  EXPECT_NEAR(r.final_position.x(), 3.85 - 0.19, 0.1);
  EXPECT_LE(r.min_clearance_m, 0.01);
}

TEST(Flight, TrackingErrorBeyondTheLimitIsAnEmergencyThatLands) {
  FlightSetup s;
  s.world = world("empty");
  s.reference = ReferenceKind::kHover;
  s.duration_s = 5.0;
  s.config.loop.disturbance_force_std_n = 1.0;  // strong gusts
  s.config.loop.safety.max_tracking_error_m = 0.1;
  const FlightResult r = fly(s);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure_reason, FailureReason::kEmergencyTrackingError);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events.back().to, controllers::FlightState::kLanded);
  EXPECT_FALSE(r.collided);
}

// a wall from bound to bound and up to the planner's ceiling: the autonomous mission stops
// before it, finds no plan, and ends as no_plan once it has held for loop.max_hold_s
TEST(Flight, AMissionHeldWithNoPlanEndsAfterTheHoldLimit) {
  FlightSetup s;
  s.world = world("wall");
  s.world.walls[0].from = Eigen::Vector2d(4, -7);
  s.world.walls[0].to = Eigen::Vector2d(4, 7);
  s.world.walls[0].height = 4.0;
  s.reference = ReferenceKind::kPlanner;
  s.config.loop.max_hold_s = 3.0;
  const FlightResult r = fly(s);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.collided);
  EXPECT_EQ(r.failure_reason, FailureReason::kNoPlan);
  EXPECT_NE(r.failure_detail.find("held 3 s"), std::string::npos) << r.failure_detail;
  EXPECT_GE(r.longest_hold_s, 3.0);
  EXPECT_LT(r.longest_hold_s, 3.2);
  EXPECT_LT(r.final_position.x(), 4.0);
  // it ended at the limit, long before the time limit of the world
  EXPECT_LT(r.sim_time_s, 30.0);
}

TEST(Flight, WaypointsNeedAMission) {
  FlightSetup s;
  s.world = worlds::World{};
  s.reference = ReferenceKind::kWaypoints;
  EXPECT_THROW(fly(s), InputError);
}

TEST(Flight, SameSeedSameSummaryDifferentSeedDifferent) {
  FlightSetup s;
  s.world = world("empty");
  s.reference = ReferenceKind::kHover;
  s.duration_s = 3.0;
  s.config.loop.disturbance_force_std_n = 0.5;
  const RunInfo info{"empty", "hover", 7, ""};
  s.seed = 7;
  const std::string a = summaryJson(fly(s), info).dump();
  const std::string b = summaryJson(fly(s), info).dump();
  EXPECT_EQ(a, b);
  s.seed = 8;
  EXPECT_NE(a, summaryJson(fly(s), info).dump());
}

}  // namespace
}  // namespace quadsim::sim
