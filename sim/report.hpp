#pragma once
// `quadsim report DIR`: figures (PNG and SVG, drawn by gnuplot) of a flight folder (`fly --out`,
// or a sweep's replay folder), a sweep folder (`sweep --out`) or a density sweep
// (`sweep --densities`).

#include <string>
#include <vector>

namespace quadsim::sim {

struct ReportOptions {
  std::string dir;  ///< the folder to report on
  std::string out;  ///< where the figures go ("": DIR/report)
};

/// Reads DIR and draws into OUT (made if needed; earlier figures of the same names replaced):
/// - a flight folder (summary.json, timeline.csv, events.jsonl): flight.png/.svg, the speed,
///   tracking error and clearance over time with the replans and emergency stops marked;
/// - a sweep folder (sweep.json, runs.jsonl): success.png (success rate per planner with its
///   Wilson interval), per_replan.png (the distributions of the optimize time per local plan
///   and of the whole replanning step), runs.png (average mission speed and minimum clearance
///   per flight);
/// - a density sweep (densities.json, or density_D/sweep.json folders alone: shards merged per
///   density, summarized into OUT/data/densities.json): success_vs_density.png, success rate
///   against density per planner with Wilson intervals.
/// InputError (before anything is written) when DIR is none of these, a file in it is
/// malformed (named with its line) or gnuplot is missing. Returns the figures written.
std::vector<std::string> runReport(const ReportOptions& options);

}  // namespace quadsim::sim
