#pragma once
// `quadsim sweep`: the autonomous mission over seeded random forests, once per planner and seed,
// on one core or several (--jobs), as one shard of a larger sweep (--shard), resumable
// (--resume), and `quadsim sweep merge` to join shards swept apart.

#include <string>
#include <vector>

namespace quadsim::sim {

struct SweepOptions {
  std::string type = "forest";
  std::string seeds = "1-20";    ///< seed list: "1-100,205,300-310" (parseSeedList())
  std::string planner = "mjps";  ///< comma-separated registry names
  std::string out = "out/sweep";
  std::string config;             ///< YAML config file ("": none)
  std::vector<std::string> sets;  ///< --set overrides
  double density = 0.28;          ///< pillars per m²
  /// "0.1,0.2,0.3": one sweep per density in DIR/density_D, and DIR/densities.json ("": only
  /// `density`)
  std::string densities;
  std::string shard;    ///< "K/N": every N-th seed of the list from the K-th ("": all)
  int jobs = 1;         ///< flights at once, as child processes of this program
  bool resume = false;  ///< skip the runs already in DIR/runs.jsonl, add the rest
  bool force = false;   ///< replace an earlier sweep in DIR
  bool quiet = false;   ///< no progress line
};

/// Checks every option (InputError before anything is written: an earlier sweep in
/// `out` is refused unless --resume or --force), flies the runs and writes DIR/runs.jsonl (one
/// summary per run, with its planner, commit and wall time), DIR/sweep.json (statistics of all
/// runs in runs.jsonl, per planner; the commit, seeds, --set values and full configuration),
/// DIR/config.yaml (the configuration, loadable with --config) and DIR/PLANNER/seed_N/ for
/// each failed run. `self` is this program's path (for --jobs). Returns 0, or 1 when a child
/// process failed (its log is named).
/// With `densities`: every density's sweep in DIR/density_D (D with two decimals; each as
/// above, all checked for earlier sweeps before the first flight) and DIR/densities.json, the
/// success rate with its Wilson interval per density and planner.
int runSweep(const SweepOptions& options, const std::string& self);

/// The folders DIR/density_D that hold a sweep.json (sweep --densities, or shards of it merged
/// per density).
std::vector<std::string> densityFolders(const std::string& dir);

/// The success rates of the sweeps in `sweeps` (folders with a sweep.json, one density each)
/// into `json_path`: per density and planner the successes, the rate with its Wilson interval,
/// collisions, envelope touches, the median mission speed. Throws InputError when there
/// is none or one is malformed.
void writeDensitySummary(const std::vector<std::string>& sweeps, const std::string& json_path);

/// `quadsim sweep merge DIR... --out OUT`: the runs of the sweeps in `dirs` (each seed and
/// planner once over all of them) into OUT/runs.jsonl and OUT/sweep.json, their replay folders
/// copied. Refuses an earlier sweep in OUT unless `force`, sweeps of different configurations
/// (config.yaml) or densities, and a run found twice.
int mergeSweeps(const std::vector<std::string>& dirs, const std::string& out, bool force,
                bool quiet);

}  // namespace quadsim::sim
