#include "sim/tables.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "sim/child_jobs.hpp"
#include "sim/cli_args.hpp"
#include "sim/config.hpp"
#include "sim/gnuplot.hpp"
#include "sim/mujoco_world.hpp"
#include "sim/outputs.hpp"
#include "worlds/clearance.hpp"
#include "worlds/forest.hpp"
#include "worlds/loader.hpp"

namespace quadsim::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// the paper's figures (Tables I and II), by the names it gives the planners
struct PaperRow {
  const char* planner;  // registry name
  const char* label;    // the paper's name
  double path_m, avg_speed, max_speed, optimize_ms, mapping_ms, success;
};
constexpr PaperRow kPaper[] = {
    {"mjps", "Proposed", 58.487, 2.109, 2.276, 0.386, 0, 0.9201},
    {"ego", "EGO", 56.410, 2.115, 2.251, 0.426, 0, 0.8802},
    {"eni", "ENI", 43.727, 2.086, 2.237, 0.496, 5.61, 0.6807},
    {"ei", "EI", 52.203, 2.103, 2.354, 0.531, 5.70, 0.8911},
};

std::string label(const std::string& planner) {
  for (const PaperRow& r : kPaper)
    if (planner == r.planner) return std::string(r.label) + " (`" + planner + "`)";
  return "`" + planner + "`";
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": missing");
  return json::parse(in);
}

double num(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : 0.0;
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// Table II's statistics of one planner over every shard's runs
struct Tally {
  int runs = 0, successes = 0, collisions = 0;
  std::map<std::string, int> failures;
  std::vector<double> avg_speed, optimize_ms, replans, min_clearance, per_replan;
};

// an earlier run in --out is kept unless --force; the run's folders made
void prepareTablesDirectory(const TablesOptions& o) {
  const char* kParts[] = {"logs",        "table1",    "table2",    "plot",
                          "tables.json", "table1.md", "table2.md", "tables.png"};
  bool earlier = false;
  for (const char* part : kParts) earlier = earlier || fs::exists(fs::path(o.out) / part);
  if (earlier && !o.force)
    throw InputError(o.out +
                             ": holds an earlier tables run (choose another --out, or --force "
                             "to replace it)");
  std::error_code ec;
  for (const char* part : kParts) fs::remove_all(fs::path(o.out) / part, ec);
  for (const char* sub : {"logs", "table1", "table2", "plot"}) {
    fs::create_directories(fs::path(o.out) / sub, ec);
    if (ec) throw InputError(o.out + ": cannot create directory: " + ec.message());
  }
}

// the jobs: Table I's missions, then Table II's sweep in shards of consecutive seeds (their
// folders into shard_dirs)
std::vector<Job> tablesJobs(const TablesOptions& o, const std::vector<std::string>& planners,
                            long first, long last, std::vector<std::string>& shard_dirs) {
  std::vector<std::string> common;
  if (!o.config.empty()) common.insert(common.end(), {"--config", o.config});
  for (const std::string& s : o.sets) common.insert(common.end(), {"--set", s});

  std::vector<Job> queue;
  for (const std::string& p : planners) {
    Job j{"table1 " + p,
          {"fly", "--world", o.world, "--planner", p, "--out", o.out + "/table1/" + p, "--quiet"},
          o.out + "/logs/table1_" + p + ".log",
          true};
    j.args.insert(j.args.end(), common.begin(), common.end());
    queue.push_back(j);
  }
  const long seeds = last - first + 1;
  const long shards = std::min<long>(seeds, 2L * o.jobs);
  std::string planner_list;
  for (const std::string& p : planners) planner_list += (planner_list.empty() ? "" : ",") + p;
  for (long k = 0; k < shards; ++k) {
    const long a = first + seeds * k / shards, b = first + seeds * (k + 1) / shards - 1;
    const std::string dir = o.out + "/table2/shard_" + std::to_string(k);
    shard_dirs.push_back(dir);
    std::ostringstream density;
    density << o.density;
    Job j{"table2 seeds " + std::to_string(a) + "-" + std::to_string(b),
          {"sweep", "--seeds", std::to_string(a) + "-" + std::to_string(b), "--density",
           density.str(), "--planner", planner_list, "--out", dir, "--quiet"},
          o.out + "/logs/table2_shard_" + std::to_string(k) + ".log"};
    j.args.insert(j.args.end(), common.begin(), common.end());
    queue.push_back(j);
  }
  return queue;
}

// Table I: one mission per planner, its row from the mission's summary.json
json table1Rows(const TablesOptions& o, const std::vector<std::string>& planners) {
  json table1 = json::array();
  for (const std::string& p : planners) {
    const json s = readJson(o.out + "/table1/" + p + "/summary.json");
    table1.push_back({{"planner", p},
                      {"success", s["success"]},
                      {"failure_reason", s["failure_reason"]},
                      {"path_length_m", num(s, "path_length_m")},
                      {"avg_speed_mps", num(s, "avg_speed_mps")},
                      {"max_speed_mps", num(s, "max_speed_mps")},
                      {"optimize_ms_median", num(s, "optimize_ms_median")},
                      {"mapping_ms_median", num(s, "esdf_ms_median")},
                      {"map_integration_ms_median", num(s, "mapping_ms_median")},
                      {"replans", num(s, "replans")},
                      {"min_clearance_m", num(s, "min_clearance_m")}});
  }

  return table1;
}

// Table II: every shard's runs, by planner
std::map<std::string, Tally> table2Tallies(const std::vector<std::string>& shard_dirs,
                                           const std::vector<std::string>& planners) {
  std::map<std::string, Tally> tallies;
  for (const std::string& dir : shard_dirs) {
    std::ifstream runs(dir + "/runs.jsonl");
    for (std::string line; std::getline(runs, line);) {
      const json r = json::parse(line);
      Tally& t = tallies[r["planner"].get<std::string>()];
      ++t.runs;
      if (r["success"].get<bool>())
        ++t.successes;
      else
        ++t.failures[r["failure_reason"].get<std::string>()];
      if (r["collided"].get<bool>()) ++t.collisions;
      t.avg_speed.push_back(num(r, "avg_speed_mps"));
      t.optimize_ms.push_back(num(r, "optimize_ms_median"));
      t.replans.push_back(num(r, "replans"));
      if (r["min_clearance_m"].is_number()) t.min_clearance.push_back(num(r, "min_clearance_m"));
    }
    const json sweep = readJson(dir + "/sweep.json");
    for (const std::string& p : planners)
      for (const json& v : sweep["results"][p]["optimize_ms_per_replan"])
        tallies[p].per_replan.push_back(v.get<double>());
  }
  return tallies;
}

json table2Rows(const std::vector<std::string>& planners, std::map<std::string, Tally>& tallies) {
  json table2 = json::array();
  for (const std::string& p : planners) {
    const Tally& t = tallies[p];
    const auto [lo, hi] = wilsonInterval(t.successes, t.runs);
    table2.push_back({{"planner", p},
                      {"runs", t.runs},
                      {"successes", t.successes},
                      {"success_rate", t.runs ? double(t.successes) / t.runs : 0.0},
                      {"success_rate_ci95", {lo, hi}},
                      {"collisions", t.collisions},
                      {"failures", t.failures},
                      {"avg_speed_mps_median", median(t.avg_speed)},
                      {"optimize_ms_median_of_runs", median(t.optimize_ms)},
                      {"optimize_ms_per_replan_median", median(t.per_replan)},
                      {"replans_median", median(t.replans)},
                      {"min_clearance_m_median", median(t.min_clearance)}});
  }

  return table2;
}

void writeTable1Md(const TablesOptions& o, const std::string& cmd,
                   const worlds::World& table1_world, const json& table1) {
  std::ofstream md(o.out + "/table1.md");
  md << "# Table I: one mission per planner\n\n"
     << "`" << cmd << "`: the mission of `" << o.world << "` (" << table1_world.name
     << "), flown by each planner with the same camera, map, controller and limits.\n\n"
     << "| Motion planning algorithm | Path length (m) | Average speed (m/s) | Max speed (m/s) | "
        "Optimize time (ms) | Mapping time (ms) | Mission |\n|---|---|---|---|---|---|---|\n";
  for (const json& r : table1)
    md << "| " << label(r["planner"]) << " | " << fixed(r["path_length_m"], 3) << " | "
       << fixed(r["avg_speed_mps"], 3) << " | " << fixed(r["max_speed_mps"], 3) << " | "
       << fixed(r["optimize_ms_median"], 3) << " | " << fixed(r["mapping_ms_median"], 2) << " | "
       << (r["success"].get<bool>() ? std::string("success")
                                    : "failed: " + r["failure_reason"].get<std::string>())
       << " |\n";
  md << "\nOptimize time: median wall time of the back end per local plan. Mapping time: median "
        "time to rebuild the ESDF per map update (the paper's definition: the planners without "
        "an "
        "ESDF have 0). Voxel-map integration, the same for every planner, is not in it (median "
        "per depth frame: "
     << fixed(table1.empty() ? 0.0 : table1[0]["map_integration_ms_median"].get<double>(), 2)
     << " ms in the first mission). Speeds are those of the flown vehicle.\n\n"
     << "## The paper's Table I, for reference\n\n"
     << "| Motion planning algorithm | Path length (m) | Average speed (m/s) | Max speed (m/s) | "
        "Optimize time (ms) | Mapping time (ms) |\n|---|---|---|---|---|---|\n";
  for (const PaperRow& r : kPaper)
    md << "| " << r.label << " | " << fixed(r.path_m, 3) << " | " << fixed(r.avg_speed, 3) << " | "
       << fixed(r.max_speed, 3) << " | " << fixed(r.optimize_ms, 3) << " | "
       << fixed(r.mapping_ms, 2) << " |\n";
}

void writeTable2Md(const TablesOptions& o, const std::string& cmd, const json& table2) {
  std::ofstream md(o.out + "/table2.md");
  md << "# Table II: success over random forests\n\n"
     << "`" << cmd << "`: forests of seeds " << o.seeds << " at " << fixed(o.density, 2)
     << " pillars/m², each flown by every planner.\n\n"
     << "| Motion planning algorithm | Success rate | 95 % CI (Wilson) | Runs | Collisions | "
        "Median average speed (m/s) | Median optimize time per replan (ms) | Failures |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const json& r : table2) {
    std::string failures;
    for (const auto& [reason, n] : r["failures"].items())
      failures += (failures.empty() ? "" : ", ") + reason + " " + std::to_string(n.get<int>());
    md << "| " << label(r["planner"]) << " | " << fixed(r["success_rate"], 4) << " | "
       << fixed(r["success_rate_ci95"][0], 3) << "-" << fixed(r["success_rate_ci95"][1], 3) << " | "
       << r["runs"].get<int>() << " | " << r["collisions"].get<int>() << " | "
       << fixed(r["avg_speed_mps_median"], 2) << " | "
       << fixed(r["optimize_ms_per_replan_median"], 3) << " | "
       << (failures.empty() ? "-" : failures) << " |\n";
  }
  md << "\n## The paper's Table II, for reference\n\n| Motion planning algorithm | Success rate "
        "|\n|---|---|\n";
  for (const PaperRow& r : kPaper) md << "| " << r.label << " | " << fixed(r.success, 4) << " |\n";
}

// the figure: success rate with its interval, and optimize time per replan
void writeTablesPlot(const TablesOptions& o, const std::vector<std::string>& planners,
                     const json& table2, std::map<std::string, Tally>& tallies) {
  const std::string plot = o.out + "/plot";
  {
    std::ofstream dat(plot + "/success.dat");
    for (size_t k = 0; k < table2.size(); ++k)
      dat << k << " " << table2[k]["planner"].get<std::string>() << " "
          << table2[k]["success_rate"].get<double>() << " "
          << table2[k]["success_rate_ci95"][0].get<double>() << " "
          << table2[k]["success_rate_ci95"][1].get<double>() << "\n";
    for (size_t k = 0; k < planners.size(); ++k) {
      std::ofstream times(plot + "/optimize_ms_" + std::to_string(k) + ".dat");
      for (double v : tallies[planners[k]].per_replan) times << v << "\n";
    }
    std::ostringstream gp;
    gp << "set multiplot layout 1,2\n"
       << "set title 'Table II: success rate, seeds " << o.seeds << " at " << fixed(o.density, 2)
       << " pillars/m² (Wilson 95 % interval)'\n"
       << "set yrange [0:1.05]\nset xrange [-0.6:" << planners.size() - 0.4 << "]\n"
       << "set style fill solid 0.6 border -1\nset boxwidth 0.6\nunset key\nset grid ytics\n"
       << "plot '" << plot << "/success.dat' using 1:3:xtic(2) with boxes lc rgb '#4477aa', '' "
       << "using 1:3:4:5 with yerrorbars lc rgb 'black' pt 0 lw 2\n"
       << "set title 'Optimize time per local plan (ms, log scale)'\n"
       << "set logscale y\nset yrange [*:*]\nset style data boxplot\n"
       << "set style boxplot outliers pointtype 7\nset pointsize 0.3\n";
    std::string xtics, boxes;
    for (size_t k = 0; k < planners.size(); ++k) {
      const std::string i = std::to_string(k);
      xtics += (xtics.empty() ? "" : ", ") + ("'" + planners[k] + "' " + i);
      if (!tallies[planners[k]].per_replan.empty())
        boxes += (boxes.empty() ? "" : ", ") +
                 ("'" + plot + "/optimize_ms_" + i + ".dat' using (" + i + "):1 lc rgb '#cc6677'");
    }
    gp << "set xtics (" << xtics << ")\n";
    if (boxes.empty())  // no local plan in any sweep: an empty panel
      gp << "unset logscale y\nset yrange [0:1]\nplot 2 notitle\n";
    else
      gp << "plot " << boxes << "\n";
    gp << "unset multiplot\n";
    drawFigure(o.out, "tables", 1400, 560, gp.str(), plot);
  }
}

}  // namespace

int runTables(const TablesOptions& options, const std::string& self) {
  TablesOptions o = options;
  if (o.world.empty()) o.world = dataDirectory() + "/worlds/table1_forest.yaml";
  // every input checked before anything is written
  const std::vector<std::string> planners = parsePlannerList(o.planners);
  const auto [first, last] = parseSeedRange(o.seeds);
  checkForestDensity(o.density);
  const worlds::World table1_world = worlds::loadWorld(o.world);
  const Config config = loadConfig(o.config, o.sets);
  worlds::requireClearStartAndGoal(table1_world, o.world, config.vehicle.envelope);
  if (o.jobs < 1 || o.jobs > 64) throw InputError("--jobs: must be in [1, 64]");
  validate(config);
  requireGnuplot("tables");

  prepareTablesDirectory(o);
  std::vector<std::string> shard_dirs;
  std::vector<Job> queue = tablesJobs(o, planners, first, last, shard_dirs);
  const long seeds = last - first + 1;
  if (!o.quiet)
    std::fprintf(stderr,
                 "[tables] %zu planners: Table I (%s) and Table II (seeds %ld-%ld, density "
                 "%.2f): %zu jobs, %d at a time\n",
                 planners.size(), o.world.c_str(), first, last, o.density, queue.size(), o.jobs);
  // progress: the flights finished so far (Table I's summaries, the shards' runs)
  const long flights = static_cast<long>(planners.size()) * (1 + seeds);
  const auto progress = [&] {
    long finished = 0;
    for (const std::string& p : planners)
      finished += fs::exists(o.out + "/table1/" + p + "/summary.json") ? 1 : 0;
    for (const std::string& dir : shard_dirs) {
      std::ifstream runs(dir + "/runs.jsonl");
      finished +=
          std::count(std::istreambuf_iterator<char>(runs), std::istreambuf_iterator<char>(), '\n');
    }
    return std::to_string(finished) + "/" + std::to_string(flights) + " flights done";
  };
  const std::vector<std::string> failed = runJobs(queue, o.jobs, self, o.quiet, "tables", progress);
  if (!failed.empty()) {
    for (const std::string& f : failed) std::fprintf(stderr, "quadsim: error: %s\n", f.c_str());
    return 1;
  }

  const json table1 = table1Rows(o, planners);
  std::map<std::string, Tally> tallies = table2Tallies(shard_dirs, planners);
  const json table2 = table2Rows(planners, tallies);
  // the files
  std::string planner_list;
  for (const std::string& p : planners) planner_list += (planner_list.empty() ? "" : ",") + p;
  std::string cmd = "quadsim tables --out " + o.out + " --seeds " + o.seeds + " --density " +
                    fixed(o.density, 2) + " --planner " + planner_list;
  json paper = json::array();
  for (const PaperRow& r : kPaper)
    paper.push_back({{"planner", r.planner},
                     {"path_length_m", r.path_m},
                     {"avg_speed_mps", r.avg_speed},
                     {"max_speed_mps", r.max_speed},
                     {"optimize_ms", r.optimize_ms},
                     {"mapping_ms", r.mapping_ms},
                     {"success_rate", r.success}});
  writeJson(o.out + "/tables.json", {{"command", cmd},
                                     {"table1_world", o.world},
                                     {"table2_seeds", o.seeds},
                                     {"table2_density", o.density},
                                     {"table1", table1},
                                     {"table2", table2},
                                     {"paper", paper}});
  writeTable1Md(o, cmd, table1_world, table1);
  writeTable2Md(o, cmd, table2);
  writeTablesPlot(o, planners, table2, tallies);
  std::printf("tables: %s/table1.md, %s/table2.md, %s/tables.json, %s/tables.png\n", o.out.c_str(),
              o.out.c_str(), o.out.c_str(), o.out.c_str());
  return 0;
}

}  // namespace quadsim::sim
