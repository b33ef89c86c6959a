#pragma once
// Run outputs: summary.json, timeline.csv and events.jsonl (see DESIGN.md, "Run outputs").

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/flight.hpp"

namespace quadsim::sim {

/// Identity of a run, written into summary.json.
struct RunInfo {
  std::string world_file;
  std::string reference;
  std::uint64_t seed = 0;
  std::string planner;  ///< autonomous missions: the local planner's registry name ("" otherwise)
};

/// The deterministic summary of a flight (no wall-clock figures: same seed, same file).
nlohmann::json summaryJson(const FlightResult& result, const RunInfo& info);

/// Wall-clock figures of a flight (kept out of summary.json).
nlohmann::json timingJson(const FlightResult& result);

/// The commit this program was built from: the source tree's short hash at build time, "+dirty"
/// when tracked files differed from it, "unknown" when built outside a git checkout.
std::string sourceCommit();

/// Creates `dir` and its parents. Throws InputError naming it when that fails.
void makeDirectory(const std::string& dir);

/// Median of `values` (0 for none).
double median(std::vector<double> values);
/// The p-th percentile (p in [0, 100]) of `values`, interpolated linearly between order
/// statistics (numpy's default); 0 for none.
double percentile(std::vector<double> values, double p);

/// Writes `json` to `path` (pretty-printed). Throws std::runtime_error on I/O failure.
void writeJson(const std::string& path, const nlohmann::json& json);

/// Writes timeline.csv. Throws std::runtime_error on I/O failure.
void writeTimeline(const std::string& path, const FlightResult& result);

/// Writes events.jsonl: one JSON object per state-machine event, plus the collision if any.
void writeEvents(const std::string& path, const FlightResult& result);

}  // namespace quadsim::sim
