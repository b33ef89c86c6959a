// The testbed as a library: a one-pillar world from YAML text, a hover flight of the MuJoCo
// quadrotor under the PID cascade, and the outcome. Built against the installed package by
// examples/installed/ (find_package(quadsim), quadsim::sim).

#include <cstdio>

#include "sim/flight.hpp"
#include "worlds/loader.hpp"

int main() {
  using namespace quadsim;
  sim::FlightSetup setup;
  setup.world = worlds::parseWorld(R"(
name: one_pillar
ground: true
bounds: {min: [-4, -4, 0], max: [4, 4, 3]}
start: {position: [0, 0, 0], yaw_deg: 0}
cylinders:
  - {center: [2, 0], radius: 0.3, z_max: 3}
)",
                                   "one_pillar.yaml");
  setup.reference = sim::ReferenceKind::kHover;
  setup.duration_s = 1.0;
  const sim::FlightResult r = sim::fly(setup);
  std::printf("hover: %s, flight %.1f s, tracking rms %.4f m, min clearance %.2f m (model %s)\n",
              r.success ? "success" : sim::toString(r.failure_reason), r.flight_time_s,
              r.tracking_rms_m, r.min_clearance_m, setup.model_path.c_str());
  return r.success && r.min_clearance_m > 1.0 ? 0 : 1;
}
