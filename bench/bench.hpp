#pragma once
// The benchmark harness behind `quadsim bench ...`. Each benchmark writes JSON with the
// machine, the commit and its figures.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace quadsim::bench {

/// Machine and build preamble: CPU model, cores, commit, build type.
nlohmann::json preamble(const std::string& name);

/// Writes a benchmark's JSON to `path` and prints it; returns the exit code (2 when the file
/// cannot be written).
int writeReport(const std::string& path, const nlohmann::json& report);

/// `quadsim bench sim`: real-time factor of the flight loop, physics + control without camera
/// (figure-8 flight in the default world, as flown and without FCL clearance), and video frames
/// per wall second at the configured size. Returns the process exit code.
int runSimBenchmark(const std::string& json_path);

/// `quadsim bench map`: median wall time of rendering one 640x480 depth frame and of
/// integrating it into the voxel map, in a 200-pillar random forest.
int runMapBenchmark(const std::string& json_path);

/// `quadsim bench search`: A* and JPS side by side, on a Moving AI scenario file (all its
/// problems, or the first `limit` > 0) when `scen_path` is not empty, and on 50 seeded forest
/// local maps. Reports medians and cost mismatches against optimal_length.
int runSearchBenchmark(const std::string& scen_path, const std::string& json_path, int limit);

/// `quadsim bench optimizer`: `trials` seeded plans at each of three cylinder densities (10, 20,
/// 30 on a 6 m x 6 m patch) by each of `planners` (registry names) on the same worlds: success
/// rate and median / p90 times of front end, optimizer, ESDF, plan, and M-JPS's ratios to the
/// others.
int runOptimizerBenchmark(const std::string& json_path, int trials,
                          const std::vector<std::string>& planners);

}  // namespace quadsim::bench
