// A scripted scan flight through the default forest: the voxel map built from the simulated
// depth camera against the true world.

#include <gtest/gtest.h>

#include "sim/flight.hpp"
#include "sim/map_evaluation.hpp"
#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

TEST(MapAccuracy, ScanFlightThroughTheDefaultForest) {
  FlightSetup s;
  s.world = worlds::loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  s.reference = ReferenceKind::kWaypoints;
  s.config.perception.enabled = true;
  s.record_depth_returns = true;
  const FlightResult r = fly(s);
  ASSERT_TRUE(r.success) << toString(r.failure_reason);
  ASSERT_TRUE(r.map);
  EXPECT_NEAR(r.depth_frames, r.sim_time_s * 15.0, 2.0);  // 15 Hz
  const MapEvaluation e = evaluateMap(*r.map, s.world, r.depth_return_frames);
  EXPECT_GT(e.map_occupied, 1000);
  EXPECT_GT(e.observed_surface, 1000);
  EXPECT_GE(e.precision, 0.95) << e.true_positives << " of " << e.map_occupied;
  EXPECT_GE(e.recall, 0.90) << e.detected_surface << " of " << e.observed_surface;
}

}  // namespace
}  // namespace quadsim::sim
