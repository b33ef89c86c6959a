#include "sim/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "planner/manager/planner.hpp"
#include "render/video_encoder.hpp"
#include "sim/child_jobs.hpp"
#include "sim/cli_args.hpp"
#include "sim/config.hpp"
#include "sim/flight.hpp"
#include "sim/flight_video.hpp"
#include "sim/outputs.hpp"
#include "sim/progress.hpp"
#include "worlds/forest.hpp"
#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// the Table I columns summarized over runs in sweep.json
const char* const kColumns[] = {
    "path_length_m",         "avg_speed_mps",     "max_speed_mps",    "optimize_ms_median",
    "frontend_ms_median",    "mapping_ms_median", "esdf_ms_median",   "replans",
    "min_clearance_m",       "tracking_rms_m",    "replan_ms_median", "mission_time_s",
    "avg_mission_speed_mps", "time_braking_s",    "time_holding_s",   "time_below_half_speed_s",
    "emergency_stops",       "margin_keeps",      "grid_reuse_share", "jps_runs_computed_median"};
// m: a flight whose envelope came nearer an obstacle than this is a close pass (sweep.json)
constexpr double kClosePassM = 0.10;

using RunKey = std::pair<long, std::string>;  // seed, planner
RunKey keyOf(const json& run) { return {run.at("seed").get<long>(), run.at("planner")}; }

// the run lines of DIR/runs.jsonl (none when it is absent)
std::vector<json> readRuns(const fs::path& dir) {
  std::vector<json> runs;
  std::ifstream in(dir / "runs.jsonl");
  int line_number = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_number;
    if (line.empty()) continue;
    try {
      runs.push_back(json::parse(line));
      keyOf(runs.back());
    } catch (const std::exception&) {
      throw InputError((dir / "runs.jsonl").string() + ":" + std::to_string(line_number) +
                       ": not a run of quadsim sweep");
    }
  }
  return runs;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// seeds as the shortest list text: "1-3,7"
std::string seedListText(const std::vector<long>& seeds) {
  std::ostringstream text;
  for (size_t i = 0; i < seeds.size();) {
    size_t j = i;
    while (j + 1 < seeds.size() && seeds[j + 1] == seeds[j] + 1) ++j;
    if (i > 0) text << ',';
    text << seeds[i];
    if (j > i) text << '-' << seeds[j];
    i = j + 1;
  }
  return text.str();
}

// per planner: success rate with its Wilson interval, failures, medians over runs
json statistics(const std::vector<json>& runs, const std::vector<std::string>& planners) {
  json results = json::object();
  for (const std::string& name : planners) {
    int n = 0, successes = 0, envelope_touches = 0, collisions = 0;
    std::map<std::string, int> failures;
    std::map<std::string, std::vector<double>> values;
    std::vector<double> per_replan;
    for (const json& r : runs) {
      if (r.at("planner") != name) continue;
      ++n;
      if (r.value("success", false))
        ++successes;
      else
        ++failures[r.value("failure_reason", std::string("unknown"))];
      // the vehicle's envelope reached an obstacle (FCL clearance <= 0), whether or not MuJoCo
      // saw a contact: a success that touched counts here too
      if (r.contains("min_clearance_m") && r["min_clearance_m"].is_number() &&
          r["min_clearance_m"].get<double>() <= 0)
        ++envelope_touches;
      if (r.value("failure_reason", std::string()) == "collision") ++collisions;
      for (const char* c : kColumns)
        if (r.contains(c) && r[c].is_number()) values[c].push_back(r[c].get<double>());
      if (r.contains("optimize_ms_per_replan"))
        for (const json& v : r["optimize_ms_per_replan"]) per_replan.push_back(v.get<double>());
    }
    const auto [lo, hi] = wilsonInterval(successes, n);
    json block{{"runs", n},
               {"successes", successes},
               {"success_rate", n ? double(successes) / n : 0.0},
               {"success_rate_ci95", {lo, hi}},
               {"failures", failures},
               {"collisions", collisions},
               {"envelope_touches", envelope_touches}};
    for (const char* c : kColumns) block[std::string(c) + "_median_of_runs"] = median(values[c]);
    // safety beside the medians: the close passes and the low tail of the minimum clearance
    const std::vector<double>& clearance = values["min_clearance_m"];
    block["close_passes"] =
        std::count_if(clearance.begin(), clearance.end(), [](double c) { return c < kClosePassM; });
    block["close_pass_m"] = kClosePassM;
    block["min_clearance_m_p5_of_runs"] = percentile(clearance, 5);
    block["optimize_ms_per_replan"] = per_replan;
    results[name] = block;
  }
  return results;
}

// the planners of `runs` in the order of `first`, then any others in the order met
std::vector<std::string> plannersOf(const std::vector<json>& runs, std::vector<std::string> first) {
  for (const json& r : runs) {
    const std::string p = r.at("planner");
    if (std::find(first.begin(), first.end(), p) == first.end()) first.push_back(p);
  }
  return first;
}

// DIR/sweep.json from every run in DIR/runs.jsonl, and one line per planner on stdout
void writeStatistics(const fs::path& dir, const std::vector<json>& runs,
                     const std::vector<std::string>& planners, json meta) {
  const json results = statistics(runs, planners);
  for (const std::string& name : planners) {
    const json& b = results[name];
    const int n = b["runs"], k = b["successes"];
    std::printf("sweep %s: %d/%d successes (%.1f %%, 95%% CI %.1f-%.1f %%)\n", name.c_str(), k, n,
                n ? 100.0 * k / n : 0.0, 100 * b["success_rate_ci95"][0].get<double>(),
                100 * b["success_rate_ci95"][1].get<double>());
  }
  std::set<long> seeds;
  for (const json& r : runs) seeds.insert(r.at("seed").get<long>());
  meta["planners"] = planners;
  meta["seeds"] = seedListText(std::vector<long>(seeds.begin(), seeds.end()));
  meta["runs"] = runs.size();
  meta["ci_method"] = "Wilson score interval";
  meta["results"] = results;
  writeJson((dir / "sweep.json").string(), meta);
  std::printf("runs in %s, statistics in %s\n", (dir / "runs.jsonl").c_str(),
              (dir / "sweep.json").c_str());
}

// an earlier sweep in `dir`: refused unless resumed or replaced; replaced: its files removed
bool holdsSweep(const fs::path& dir) {
  return fs::exists(dir / "runs.jsonl") || fs::exists(dir / "sweep.json");
}
void removeSweep(const fs::path& dir) {
  std::error_code ec;
  for (const char* f : {"runs.jsonl", "sweep.json", "config.yaml", "jobs"})
    fs::remove_all(dir / f, ec);
  for (const auto& p : planner::manager::registeredPlanners()) fs::remove_all(dir / p.name, ec);
}

// one flight of the sweep: its run line, and its replay folder when it failed
json flyOne(long seed, const std::string& name, double density, const Config& config,
            const fs::path& out, const std::string& commit) {
  const auto t0 = std::chrono::steady_clock::now();
  worlds::ForestParams forest;
  forest.seed = static_cast<std::uint64_t>(seed);
  forest.density = density;
  FlightSetup setup;
  setup.world = worlds::randomForest(forest);
  setup.config = config;
  setup.config.planner.name = name;
  setup.reference = ReferenceKind::kPlanner;
  setup.seed = static_cast<std::uint64_t>(seed);
  render::Image topview;
  setup.on_finish = [&](const FrameContext& f) {
    topview = renderTopView(setup.world, f, 1600, 900);
  };
  const FlightResult r = fly(setup);
  json j =
      summaryJson(r, RunInfo{"forest_seed" + std::to_string(seed), "planner", setup.seed, name});
  j["density"] = density;
  if (!r.success) {
    // what is needed to replay it: quadsim fly --world DIR/PLANNER/seed_N/world.yaml --planner P
    const fs::path dir = out / name / ("seed_" + std::to_string(seed));
    makeDirectory(dir.string());
    std::ofstream(dir / "world.yaml") << worlds::toYaml(setup.world);
    writeJson((dir / "summary.json").string(), j);
    writeTimeline((dir / "timeline.csv").string(), r);
    writeEvents((dir / "events.jsonl").string(), r);
    render::writePng((dir / "topview.png").string(), topview);
  }
  j["optimize_ms_per_replan"] = r.optimizer_ms;
  j["replan_ms_per_replan"] = r.replan_ms;
  j["commit"] = commit;
  j["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return j;
}

// copies the replay folders of `from` (DIR/PLANNER/seed_N) into `to`
void copyReplays(const fs::path& from, const fs::path& to, const std::set<RunKey>& keep) {
  for (const RunKey& k : keep) {
    const fs::path rel = fs::path(k.second) / ("seed_" + std::to_string(k.first));
    if (!fs::exists(from / rel)) continue;
    makeDirectory((to / rel).string());
    std::error_code ec;
    fs::copy(from / rel, to / rel,
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
    if (ec) throw std::runtime_error((to / rel).string() + ": cannot copy: " + ec.message());
  }
}

}  // namespace

// the seeds of --seeds, only those of --shard K/N when given
std::vector<long> sweepSeeds(const SweepOptions& o) {
  std::vector<long> seeds = parseSeedList(o.seeds);
  if (o.shard.empty()) return seeds;
  const auto [k, n] = parseShard(o.shard);
  std::vector<long> mine;
  for (size_t i = static_cast<size_t>(k - 1); i < seeds.size(); i += static_cast<size_t>(n))
    mine.push_back(seeds[i]);
  return mine;
}

// --out made ready (an earlier sweep kept, continued with --resume or replaced with --force)
// with the configuration recorded; the earlier runs that --resume continues
std::vector<json> prepareSweepDirectory(const SweepOptions& o, const std::string& config_yaml) {
  const fs::path out(o.out);
  std::vector<json> runs;
  if (holdsSweep(out)) {
    if (!o.resume && !o.force)
      throw InputError(o.out + ": holds an earlier sweep (--resume to continue it, " +
                       "--force to replace it, or another --out)");
    if (o.resume) {
      runs = readRuns(out);
      if (fs::exists(out / "config.yaml") && readText(out / "config.yaml") != config_yaml)
        throw InputError(o.out + "/config.yaml: --resume with another configuration " +
                         "than the sweep's (give the same --config and --set)");
      for (const json& r : runs)
        if (r.value("density", o.density) != o.density)
          throw InputError("--density: the sweep in " + o.out + " has density " +
                           std::to_string(r.value("density", 0.0)));
    }
  }
  if (o.force) removeSweep(out);
  makeDirectory(out.string());
  {
    std::ofstream cfg(out / "config.yaml");
    cfg << config_yaml;
    if (!cfg) throw InputError(o.out + "/config.yaml: cannot write");
  }
  return runs;
}

// child sweeps of every N-th seed left, each in DIR/jobs/job_K with the recorded config; their
// runs (those not in runs.jsonl yet) and replay folders into DIR. Returns the failed children.
int runChildSweeps(const SweepOptions& o, const std::string& self, const std::set<long>& todo_seeds,
                   std::set<RunKey>& done, std::ofstream& lines) {
  const fs::path out(o.out);
  const int n = std::min<int>(o.jobs, static_cast<int>(todo_seeds.size()));
  const std::vector<long> left(todo_seeds.begin(), todo_seeds.end());
  std::vector<Job> queue;
  for (int k = 0; k < n; ++k) {
    std::vector<long> mine;
    for (size_t i = static_cast<size_t>(k); i < left.size(); i += static_cast<size_t>(n))
      mine.push_back(left[i]);
    const fs::path dir = out / "jobs" / ("job_" + std::to_string(k + 1));
    makeDirectory(dir.string());
    queue.push_back(Job{"seeds " + seedListText(mine),
                        {"sweep", "--seeds", seedListText(mine), "--planner", o.planner,
                         "--density", std::to_string(o.density), "--out", dir.string(), "--config",
                         (out / "config.yaml").string(), "--force", "--quiet"},
                        (dir.string() + ".log"),
                        true});
  }
  const auto progress = [&] {
    size_t flown = 0;
    for (int k = 0; k < n; ++k)
      flown += readRuns(out / "jobs" / ("job_" + std::to_string(k + 1))).size();
    return std::to_string(flown) + " flights done";
  };
  const std::vector<std::string> failed = runJobs(queue, n, self, o.quiet, "sweep", progress);
  for (const std::string& f : failed) std::fprintf(stderr, "sweep: failed: %s\n", f.c_str());
  const int failed_jobs = static_cast<int>(failed.size());
  // the children's runs (those not in runs.jsonl yet) and replay folders into DIR
  for (int k = 0; k < n; ++k) {
    const fs::path dir = out / "jobs" / ("job_" + std::to_string(k + 1));
    std::set<RunKey> added;
    for (const json& r : readRuns(dir))
      if (done.insert(keyOf(r)).second) {
        lines << r.dump() << "\n";
        added.insert(keyOf(r));
      }
    copyReplays(dir, out, added);
  }
  lines.flush();
  if (failed_jobs == 0) {
    std::error_code ec;
    fs::remove_all(out / "jobs", ec);
  }
  return failed_jobs;
}

// the runs left, one after another in this process, each appended to runs.jsonl at once
void flyHere(const SweepOptions& o, const std::vector<RunKey>& todo, const Config& config,
             const std::string& commit, std::ofstream& lines) {
  const fs::path out(o.out);
  size_t flown = 0;
  for (const auto& [seed, name] : todo) {
    const json j = flyOne(seed, name, o.density, config, out, commit);
    lines << j.dump() << "\n";
    lines.flush();
    if (!lines) throw std::runtime_error(o.out + "/runs.jsonl: write failed");
    ++flown;
    if (!o.quiet) {
      std::ostringstream line;
      line << "[sweep] " << flown << "/" << todo.size() << " runs  (seed " << seed << ", " << name
           << ": "
           << (j.value("success", false) ? "success" : j.value("failure_reason", std::string()))
           << ")            ";
      printProgress(line.str());
    }
  }
  endProgressLine();
}

namespace {

std::string densityDirName(double density) {
  std::ostringstream name;
  name << "density_" << std::fixed << std::setprecision(2) << density;
  return name.str();
}

// one sweep per density in DIR/density_D, then DIR/densities.json from their sweep.json files
int runDensitySweeps(const SweepOptions& o, const std::string& self) {
  const std::vector<double> densities = parseDensityList(o.densities);
  std::set<std::string> names;
  for (double d : densities)
    if (!names.insert(densityDirName(d)).second)
      throw InputError("--densities: " + densityDirName(d) +
                       " twice (densities are told apart to 0.01)");
  // every density's directory checked before the first flight
  const fs::path out(o.out);
  for (double d : densities)
    if (holdsSweep(out / densityDirName(d)) && !o.resume && !o.force)
      throw InputError((out / densityDirName(d)).string() +
                       ": holds an earlier sweep (--resume to continue it, --force to "
                       "replace it, or another --out)");
  int status = 0;
  std::vector<std::string> flown;  // only these: not earlier density folders in the same --out
  for (double d : densities) {
    SweepOptions one = o;
    one.densities.clear();
    one.density = d;
    one.out = (out / densityDirName(d)).string();
    if (!o.quiet)
      std::fprintf(stderr, "[sweep] density %.2f pillars/m² in %s\n", d, one.out.c_str());
    status = std::max(status, runSweep(one, self));
    flown.push_back(one.out);
  }
  writeDensitySummary(flown, (out / "densities.json").string());
  std::printf("success against density in %s\n", (out / "densities.json").c_str());
  return status;
}

}  // namespace

std::vector<std::string> densityFolders(const std::string& dir) {
  std::vector<std::string> folders;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_directory() && entry.path().filename().string().rfind("density_", 0) == 0 &&
        fs::exists(entry.path() / "sweep.json"))
      folders.push_back(entry.path().string());
  return folders;
}

void writeDensitySummary(const std::vector<std::string>& sweeps, const std::string& json_path) {
  // the sweeps, by density
  std::vector<std::pair<double, fs::path>> folders;
  for (const std::string& f : sweeps) {
    json sweep;
    try {
      sweep = json::parse(readText(fs::path(f) / "sweep.json"));
    } catch (const json::exception&) {
      throw InputError((fs::path(f) / "sweep.json").string() + ": not JSON");
    }
    folders.push_back({sweep.value("density", -1.0), fs::path(f)});
  }
  if (folders.empty()) throw InputError(json_path + ": no density sweep to summarize");
  std::sort(folders.begin(), folders.end());
  json rows = json::array(), densities = json::array();
  std::set<std::string> seeds, commits, planners;
  for (const auto& [d, folder] : folders) {
    const json sweep = json::parse(readText(folder / "sweep.json"));
    if (!sweep.contains("results") || !sweep["results"].is_object())
      throw InputError((folder / "sweep.json").string() + ": no results");
    densities.push_back(d);
    seeds.insert(sweep.value("seeds", std::string("?")));
    commits.insert(sweep.value("commit", std::string("unknown")));
    for (const auto& [planner, b] : sweep["results"].items()) {
      planners.insert(planner);
      rows.push_back(
          {{"density", d},
           {"planner", planner},
           {"runs", b.at("runs")},
           {"successes", b.at("successes")},
           {"success_rate", b.at("success_rate")},
           {"success_rate_ci95", b.at("success_rate_ci95")},
           {"collisions", b.at("collisions")},
           {"envelope_touches", b.at("envelope_touches")},
           {"avg_mission_speed_mps_median_of_runs", b.at("avg_mission_speed_mps_median_of_runs")},
           {"sweep", folder.string()}});
    }
  }
  std::string seed_text;
  for (const std::string& s : seeds) seed_text += (seed_text.empty() ? "" : " / ") + s;
  writeJson(json_path, {{"type", "forest"},
                        {"densities", densities},
                        {"seeds", seed_text},
                        {"planners", std::vector<std::string>(planners.begin(), planners.end())},
                        {"commit", commits.size() == 1 ? *commits.begin() : std::string("mixed")},
                        {"ci_method", "Wilson score interval"},
                        {"results", rows}});
}

int runSweep(const SweepOptions& o, const std::string& self) {
  if (!o.densities.empty()) return runDensitySweeps(o, self);
  // every input checked before anything is written
  if (o.type != "forest") throw InputError("--type: only 'forest' is available");
  const std::vector<std::string> planners = parsePlannerList(o.planner);
  const std::vector<long> seeds = sweepSeeds(o);
  if (o.jobs < 1 || o.jobs > 64) throw InputError("--jobs: must be in [1, 64]");
  if (o.resume && o.force) throw InputError("--resume and --force: choose one");
  checkForestDensity(o.density);
  Config config = loadConfig(o.config, o.sets);
  validate(config);
  const std::string config_yaml = configYaml(config);
  const fs::path out(o.out);
  const std::vector<json> runs = prepareSweepDirectory(o, config_yaml);
  std::set<RunKey> done;
  for (const json& r : runs) done.insert(keyOf(r));
  std::vector<RunKey> todo;
  for (long seed : seeds)
    for (const std::string& p : planners)
      if (!done.count({seed, p})) todo.push_back({seed, p});
  std::ofstream lines(out / "runs.jsonl", std::ios::app);
  if (!lines) throw InputError(o.out + "/runs.jsonl: cannot write");
  const std::string commit = sourceCommit();
  int failed_jobs = 0;

  std::set<long> todo_seeds;
  for (const RunKey& k : todo) todo_seeds.insert(k.first);
  if (o.jobs > 1 && todo_seeds.size() > 1)
    failed_jobs = runChildSweeps(o, self, todo_seeds, done, lines);
  else
    flyHere(o, todo, config, commit, lines);
  lines.close();
  const std::vector<json> all = readRuns(out);
  json sets = o.sets;
  std::map<std::string, std::string> fields;
  for (const ConfigField& f : listFields(config)) fields[f.key] = f.value;
  writeStatistics(out, all, plannersOf(all, planners),
                  {{"type", o.type},
                   {"density", o.density},
                   {"commit", commit},
                   {"config_file", o.config},
                   {"sets", sets},
                   {"config", fields}});
  return failed_jobs == 0 ? 0 : 1;
}

int mergeSweeps(const std::vector<std::string>& dirs, const std::string& out_dir, bool force,
                bool quiet) {
  if (dirs.empty()) throw InputError("sweep merge: name the sweep directories to merge");
  const fs::path out(out_dir);
  std::vector<json> all;
  std::set<RunKey> seen;
  std::string config_yaml;
  double density = -1;
  std::vector<std::pair<fs::path, std::set<RunKey>>> replays;
  for (const std::string& d : dirs) {
    const fs::path dir(d);
    if (!fs::exists(dir / "runs.jsonl"))
      throw InputError(d + ": no runs.jsonl (not a quadsim sweep directory)");
    std::error_code same_ec;
    if (fs::equivalent(dir, out, same_ec)) throw InputError(d + ": is the --out directory");
    const std::string yaml = fs::exists(dir / "config.yaml") ? readText(dir / "config.yaml") : "";
    if (!config_yaml.empty() && !yaml.empty() && yaml != config_yaml)
      throw InputError(d + "/config.yaml: another configuration than " + dirs.front() + "'s");
    if (config_yaml.empty()) config_yaml = yaml;
    std::set<RunKey> keys;
    for (const json& r : readRuns(dir)) {
      const double rd = r.value("density", 0.0);
      if (density >= 0 && rd != density)
        throw InputError(d + "/runs.jsonl: density " + std::to_string(rd) + " against " +
                         std::to_string(density));
      density = rd;
      if (!seen.insert(keyOf(r)).second)
        throw InputError(d + "/runs.jsonl: seed " + std::to_string(keyOf(r).first) + " with " +
                         keyOf(r).second + " is in another sweep too");
      keys.insert(keyOf(r));
      all.push_back(r);
    }
    replays.push_back({dir, keys});
  }
  if (holdsSweep(out) && !force)
    throw InputError(out_dir + ": holds an earlier sweep (--force to replace it)");
  if (force) removeSweep(out);
  makeDirectory(out.string());
  std::sort(all.begin(), all.end(),
            [](const json& a, const json& b) { return keyOf(a) < keyOf(b); });
  {
    std::ofstream lines(out / "runs.jsonl");
    for (const json& r : all) lines << r.dump() << "\n";
    if (!lines) throw InputError(out_dir + "/runs.jsonl: cannot write");
  }
  if (!config_yaml.empty()) std::ofstream(out / "config.yaml") << config_yaml;
  for (const auto& [dir, keys] : replays) copyReplays(dir, out, keys);
  if (!quiet)
    std::fprintf(stderr, "[sweep merge] %zu runs from %zu sweeps\n", all.size(), dirs.size());
  std::vector<std::string> sources(dirs.begin(), dirs.end());
  std::set<std::string> commits;
  for (const json& r : all) commits.insert(r.value("commit", std::string("unknown")));
  writeStatistics(out, all, plannersOf(all, {}),
                  {{"type", "forest"},
                   {"density", density},
                   {"commit", commits.size() == 1 ? *commits.begin() : std::string("mixed")},
                   {"merged_from", sources}});
  return 0;
}

}  // namespace quadsim::sim
