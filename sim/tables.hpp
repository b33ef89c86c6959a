#pragma once
// `quadsim tables`: the paper's Tables I and II, regenerated on this testbed. Table I flies one
// long mission (worlds/table1_forest.yaml: a 56 m forest) with each planner; Table II sweeps the
// random forests over seeds with each planner. The flights run as child processes of this
// program (`quadsim fly`, `quadsim sweep`), `jobs` at a time; then the tables are written.

#include <string>
#include <vector>

namespace quadsim::sim {

struct TablesOptions {
  std::string out = "out/tables";  ///< output directory
  std::string seeds = "1-40";      ///< Table II seed range A-B (1-40: about 25 min on 2 cores)
  double density = 0.28;           ///< Table II forests, pillars per m²
  std::string planners = "mjps,ego,eni,ei";  ///< comma-separated registry names
  std::string world;              ///< Table I mission ("": the shipped worlds/table1_forest.yaml)
  int jobs = 2;                   ///< child processes at once, >= 1
  std::string config;             ///< YAML config for every flight ("": none)
  std::vector<std::string> sets;  ///< --set overrides for every flight
  bool quiet = false;             ///< no progress lines
  bool force = false;  ///< replace an earlier run in `out` (else such a directory is refused)
};

/// Checks the options (throws InputError before anything is written), runs the
/// flights with `self` (the path of this program) and writes DIR/table1.md, DIR/table2.md,
/// DIR/tables.json and DIR/tables.png and .svg (with gnuplot), keeping every flight's outputs under
/// DIR/table1/PLANNER and DIR/table2/shard_K and their logs under DIR/logs. Returns 0, or 1
/// when a child process failed (its log is named).
int runTables(const TablesOptions& options, const std::string& self);

}  // namespace quadsim::sim
