#pragma once
// The benchmark harness behind `quadsim bench ...`. Each benchmark writes JSON with the
// machine, the commit and its figures.

#include <nlohmann/json.hpp>
#include <string>

namespace quadsim::bench {

/// Machine and build preamble: CPU model, cores, commit, build type.
nlohmann::json preamble(const std::string& name);

/// `quadsim bench sim`: real-time factor of the flight loop, physics + control without camera
/// (figure-8 flight in the default world, as flown and without FCL clearance), and video frames
/// per wall second at the configured size. Returns the process exit code.
int runSimBenchmark(const std::string& json_path);

/// `quadsim bench map`: median wall time of rendering one 640x480 depth frame and of
/// integrating it into the voxel map, in a 200-pillar random forest.
int runMapBenchmark(const std::string& json_path);

}  // namespace quadsim::bench
