// quadsim: the command-line program. Exit codes (DESIGN.md): 0 success, 2 bad input,
// 3 the mission ran but failed, 1 internal error.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "bench/bench.hpp"
#include "render/video_encoder.hpp"
#include "sim/cli_args.hpp"
#include "sim/config.hpp"
#include "sim/flight.hpp"
#include "sim/flight_video.hpp"
#include "sim/map_evaluation.hpp"
#include "sim/mujoco_world.hpp"
#include "sim/outputs.hpp"
#include "sim/progress.hpp"
#include "sim/report.hpp"
#include "sim/sweep.hpp"
#include "sim/tables.hpp"
#include "worlds/clearance.hpp"
#include "worlds/forest.hpp"
#include "worlds/loader.hpp"

namespace {

using namespace quadsim;
namespace fs = std::filesystem;

constexpr int kExitOk = 0, kExitInternal = 1, kExitBadInput = 2, kExitMissionFailed = 3;

// a seed or a count: digits only (CLI11 would wrap -1 round to 2^64 - 1 for unsigned options)
const CLI::Validator kWholeNumber(
    [](std::string& text) {
      const bool digits =
          !text.empty() && text.size() <= 19 &&
          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      return digits ? std::string() : "must be a whole number >= 0 (got '" + text + "')";
    },
    "UINT");

struct FlyOptions {
  std::string world, reference = "waypoints", video, out = "out/fly", config, model, planner;
  bool planner_given = false;  // --planner was given (possibly empty)
  std::vector<std::string> sets;
  double duration = 0;
  std::uint64_t seed = 1;
  bool quiet = false;
};

// the flight from the options, every input checked (nothing written yet)
sim::FlightSetup flySetup(const FlyOptions& o, bool evaluate_map) {
  sim::FlightSetup setup;
  setup.world = worlds::loadWorld(o.world);
  setup.config = sim::loadConfig(o.config, o.sets);
  worlds::requireClearStartAndGoal(setup.world, o.world, setup.config.vehicle.envelope);
  if (evaluate_map) {
    setup.config.perception.enabled = true;
    setup.record_depth_returns = true;
  }
  setup.reference = sim::parseReferenceKind(o.reference);
  if (o.planner_given) {
    const std::vector<std::string> names = sim::parsePlannerList(o.planner);
    if (names.size() != 1) throw InputError("--planner: fly takes one planner");
    setup.config.planner.name = names.front();
    setup.reference = sim::ReferenceKind::kPlanner;
  }
  // (NaN fails the comparison: refused too)
  if (!(o.duration >= 0 && o.duration <= 3600))
    throw InputError("--duration: must be a number of seconds in [0, 3600] (0: config)");
  setup.duration_s = o.duration;
  setup.seed = o.seed;
  if (!o.model.empty()) setup.model_path = o.model;
  sim::checkVehicleModel(setup.model_path, !o.video.empty());

  return setup;
}

// the video, when asked for: a path it cannot write is bad input, found before anything is
// written; the flight's frames go to it
void openVideo(const FlyOptions& o, sim::FlightSetup& setup,
               std::optional<sim::FlightVideo>& video) {
  if (o.video.empty()) return;
  if (fs::is_directory(o.video))
    throw InputError("--video " + o.video + ": is a directory, not a file");
  try {
    if (fs::path(o.video).has_parent_path())
      sim::makeDirectory(fs::path(o.video).parent_path().string());
  } catch (const InputError& e) {
    throw InputError("--video " + o.video + ": " + e.what());
  }
  if (FILE* f = std::fopen(o.video.c_str(), "ab"))
    std::fclose(f);
  else
    throw InputError("--video " + o.video + ": cannot write: " + std::strerror(errno));
  video.emplace(o.video, setup.config.video, setup.world);
  setup.frame_rate_hz = setup.config.video.fps;
  setup.on_frame = [&video](const sim::FrameContext& f) { video->onFrame(f); };
}

// summary.json, timing.json, map_eval.json (with evaluate_map), timeline.csv, events.jsonl
void writeFlightOutputs(const FlyOptions& o, const sim::FlightSetup& setup,
                        const sim::FlightResult& result,
                        const std::optional<sim::FlightVideo>& video, bool evaluate_map) {
  const bool autonomous = setup.reference == sim::ReferenceKind::kPlanner;
  const sim::RunInfo info{o.world, autonomous ? "planner" : o.reference, o.seed,
                          autonomous ? setup.config.planner.name : ""};
  sim::writeJson(o.out + "/summary.json", sim::summaryJson(result, info));
  nlohmann::json timing = sim::timingJson(result);
  if (video) {
    timing["video_frames"] = video->frames();
    timing["video_top_view_draws"] = video->topViewDraws();
    timing["video_render_encode_s"] = video->renderSeconds();
    timing["video_voxels_s"] = video->split().voxels_s;
    timing["video_draw_s"] = video->split().draw_s;
    timing["video_read_s"] = video->split().read_s;
    timing["video_encode_s"] = video->split().encode_s;
    timing["video_frames_per_wall_second"] =
        video->renderSeconds() > 0 ? video->frames() / video->renderSeconds() : 0.0;
  }
  if (result.depth_frames > 0 || result.depth_frames_lost > 0) {
    timing["depth_frames"] = result.depth_frames;
    timing["depth_frames_lost"] = result.depth_frames_lost;
    timing["depth_render_ms_median"] = sim::median(result.depth_render_ms);
    timing["map_integrate_ms_median"] = sim::median(result.map_integrate_ms);
  }
  sim::writeJson(o.out + "/timing.json", timing);
  if (evaluate_map) {
    const sim::MapEvaluation e =
        sim::evaluateMap(*result.map, setup.world, result.depth_return_frames);
    const nlohmann::json j{
        {"world", o.world},
        {"precision", e.precision},
        {"recall", e.recall},
        {"map_occupied_voxels", e.map_occupied},
        {"true_positives", e.true_positives},
        {"observed_surface_voxels", e.observed_surface},
        {"detected_surface_voxels", e.detected_surface},
        {"depth_frames", result.depth_frames},
        {"integrate_ms_median", sim::median(result.map_integrate_ms)},
        {"depth_render_ms_median", sim::median(result.depth_render_ms)},
        {"flight_success", result.success},
        {"definition",
         "voxels above 0.2 m in the final map window; precision: occupied voxels whose "
         "centre is within half a voxel diagonal of an obstacle; recall: such voxels "
         "in which the camera returned depth in at least 3 frames, marked occupied"}};
    sim::writeJson(o.out + "/map_eval.json", j);
    std::printf(
        "map: precision %.3f recall %.3f (%ld occupied voxels), integrate %.2f ms, depth render "
        "%.2f ms "
        "(medians over %ld frames)\n",
        e.precision, e.recall, e.map_occupied, sim::median(result.map_integrate_ms),
        sim::median(result.depth_render_ms), result.depth_frames);
  }
  sim::writeTimeline(o.out + "/timeline.csv", result);
  sim::writeEvents(o.out + "/events.jsonl", result);
}

int runFly(const FlyOptions& o, bool evaluate_map = false) {
  sim::FlightSetup setup = flySetup(o, evaluate_map);
  std::optional<sim::FlightVideo> video;
  openVideo(o, setup, video);
  sim::makeDirectory(o.out);
  if (!o.quiet) {
    setup.on_progress = [](double t, double planned, controllers::FlightState s) {
      char line[96];
      std::snprintf(line, sizeof(line), "[fly] t = %5.1f s of ~%.0f s  state %-9s", t, planned,
                    controllers::toString(s));
      sim::printProgress(line);
    };
  }

  // autonomous missions: a top view of the whole flight (world, map, paths) at the end
  const bool autonomous = setup.reference == sim::ReferenceKind::kPlanner;
  if (autonomous) {
    setup.on_finish = [&](const sim::FrameContext& f) {
      render::writePng(o.out + "/topview.png", sim::renderTopView(setup.world, f, 1600, 900));
    };
  }
  const sim::FlightResult result = sim::fly(setup);
  if (video) video->finish();
  sim::endProgressLine();

  writeFlightOutputs(o, setup, result, video, evaluate_map);
  std::printf(
      "%s: %s%s  flight %.1f s  tracking rms %.3f m max %.3f m  min clearance %.2f m  "
      "max speed %.2f m/s\n",
      o.world.c_str(), result.success ? "success" : "FAILED ",
      result.success ? "" : ("(" + std::string(toString(result.failure_reason)) + ")").c_str(),
      result.flight_time_s, result.tracking_rms_m, result.tracking_max_m, result.min_clearance_m,
      result.max_speed_mps);
  std::printf("outputs in %s/%s\n", o.out.c_str(), video ? (" and " + o.video).c_str() : "");
  return result.success ? kExitOk : kExitMissionFailed;
}

// one subcommand: registered with its options, run when it was the one parsed
struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

// where this program lives: sweeps and tables start copies of it
std::string selfPath() {
  std::error_code ec;
  const fs::path path = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this program's path: " + ec.message());
  return path.string();
}

// the options fly and eval-map share
void addFlightOptions(CLI::App* c, FlyOptions& o) {
  c->add_option("--world", o.world, "world YAML file")->required();
  c->add_option("--video", o.video, "write an MP4 video to this file");
  c->add_option("--out", o.out, "output directory")->capture_default_str();
  c->add_option("--seed", o.seed, "random seed")->check(kWholeNumber)->capture_default_str();
  c->add_option("--config", o.config, "YAML config file (see `quadsim config`)");
  c->add_option("--set", o.sets, "override a config key: key.path=value (repeatable)");
  c->add_flag("--quiet", o.quiet, "no progress line");
}

Command flyCommand(CLI::App& app) {
  auto o = std::make_shared<FlyOptions>();
  CLI::App* c = app.add_subcommand("fly", "fly a mission in a world");
  addFlightOptions(c, *o);
  c->add_option("--reference", o->reference, "hover | figure8 | waypoints")->capture_default_str();
  c->add_option("--duration", o->duration, "mission duration for hover, s (0: config)");
  c->add_option("--model", o->model, "vehicle MJCF (default: models/quadrotor.xml)");
  c->add_option("--planner", o->planner,
                "fly the autonomous mission with this local planner (" +
                    planner::manager::plannerNameList() +
                    "; --reference planner uses planner.name)");
  return {c, [o, c] {
            o->planner_given = c->count("--planner") > 0;
            return runFly(*o);
          }};
}

Command evalMapCommand(CLI::App& app) {
  auto o = std::make_shared<FlyOptions>();
  o->out = "out/eval-map";
  CLI::App* c =
      app.add_subcommand("eval-map", "scan flight with the depth camera; map precision/recall");
  addFlightOptions(c, *o);
  c->add_option("--reference", o->reference, "scan path: waypoints | figure8 | hover")
      ->capture_default_str();
  // the map is evaluated even when the scan flight fails
  return {c, [o] { return runFly(*o, true); }};
}

Command sweepCommand(CLI::App& app, Command& merge) {
  auto o = std::make_shared<sim::SweepOptions>();
  CLI::App* c =
      app.add_subcommand("sweep", "success rate of the autonomous mission over seeded worlds");
  c->add_option("--type", o->type, "world type (forest)")->capture_default_str();
  c->add_option("--seeds", o->seeds, "seeds and ranges: 1-100,205,300-310")->capture_default_str();
  CLI::Option* density =
      c->add_option("--density", o->density, "pillars per m²")->capture_default_str();
  c->add_option("--densities", o->densities,
                "0.1,0.2,0.3: one sweep per density in DIR/density_D, DIR/densities.json")
      ->excludes(density);
  c->add_option("--planner", o->planner,
                "comma-separated planners, each flown on every seed (" +
                    planner::manager::plannerNameList() + ")")
      ->capture_default_str();
  c->add_option("--out", o->out, "output directory")->capture_default_str();
  c->add_option("--config", o->config, "YAML config file");
  c->add_option("--set", o->sets, "override a config key: key.path=value");
  c->add_flag("--quiet", o->quiet, "no progress line");
  c->add_option("--shard", o->shard, "K/N: every N-th seed of the list from the K-th");
  c->add_option("--jobs", o->jobs, "flights at once (child processes)")->capture_default_str();
  c->add_flag("--resume", o->resume, "skip the runs already in DIR/runs.jsonl");
  c->add_flag("--force", o->force, "replace an earlier sweep in DIR");

  // quadsim sweep merge
  struct MergeOptions {
    std::vector<std::string> dirs;
    std::string out = "out/sweep";
    bool force = false, quiet = false;
  };
  auto m = std::make_shared<MergeOptions>();
  CLI::App* mc = c->add_subcommand(
      "merge", "join sweeps run apart (shards) into one: runs.jsonl, sweep.json, replays");
  mc->add_option("dirs", m->dirs, "sweep directories")->required();
  mc->add_option("--out", m->out, "output directory")->capture_default_str();
  mc->add_flag("--force", m->force, "replace an earlier sweep in --out");
  mc->add_flag("--quiet", m->quiet, "no summary line on standard error");
  merge = {mc, [m] { return sim::mergeSweeps(m->dirs, m->out, m->force, m->quiet); }};

  return {c, [o] {
            try {
              return sim::runSweep(*o, selfPath());
            } catch (const std::invalid_argument& e) {
              throw InputError(e.what());
            }
          }};
}

Command tablesCommand(CLI::App& app) {
  auto o = std::make_shared<sim::TablesOptions>();
  CLI::App* c = app.add_subcommand(
      "tables", "the paper's Tables I and II for each planner (table1.md, table2.md, tables.png)");
  c->add_option("--out", o->out, "output directory")->capture_default_str();
  c->add_option("--seeds", o->seeds, "Table II forest seeds A-B")->capture_default_str();
  c->add_option("--density", o->density, "Table II forests, pillars per m²")->capture_default_str();
  c->add_option("--planner", o->planners, "comma-separated planners")->capture_default_str();
  c->add_option("--world", o->world, "Table I mission world (default: worlds/table1_forest.yaml)");
  c->add_option("--jobs", o->jobs, "flights at once (processes)")->capture_default_str();
  c->add_option("--config", o->config, "YAML config file for every flight");
  c->add_option("--set", o->sets, "override a config key for every flight");
  c->add_flag("--quiet", o->quiet, "no progress lines");
  c->add_flag("--force", o->force, "replace an earlier run in --out");
  return {c, [o] { return sim::runTables(*o, selfPath()); }};
}

Command reportCommand(CLI::App& app) {
  auto o = std::make_shared<sim::ReportOptions>();
  CLI::App* c =
      app.add_subcommand("report", "figures (PNG, SVG) of a flight, sweep or density-sweep folder");
  c->add_option("dir", o->dir, "the folder: fly --out, sweep --out, or a replay folder")
      ->required();
  c->add_option("--out", o->out, "where the figures go (default: DIR/report)");
  return {c, [o] {
            for (const std::string& f : sim::runReport(*o)) std::printf("wrote %s\n", f.c_str());
            return kExitOk;
          }};
}

int runWorldRandom(const std::string& type, const worlds::ForestParams& forest,
                   const std::string& out_file) {
  if (type != "forest") throw InputError("--type: only 'forest' is available");
  try {
    worlds::validate(forest);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const std::string yaml = worlds::toYaml(worlds::randomForest(forest));
  if (out_file.empty()) {
    std::cout << yaml << std::flush;
    if (!std::cout) throw InputError("standard output: write failed");
  } else {
    std::ofstream out(out_file);
    out << yaml;
    if (!out) throw InputError(out_file + ": cannot write");
    std::printf("wrote %s\n", out_file.c_str());
  }
  return kExitOk;
}

int runWorldCheck(const std::string& file, const std::string& config_file,
                  const std::vector<std::string>& sets) {
  const worlds::World w = worlds::loadWorld(file);
  const sim::Config config = sim::loadConfig(config_file, sets);
  worlds::requireClearStartAndGoal(w, file, config.vehicle.envelope);
  std::printf("%s: ok (%zu obstacle primitives)\n", file.c_str(), worlds::primitives(w).size());
  return kExitOk;
}

// quadsim world random | check
std::vector<Command> worldCommands(CLI::App& app) {
  CLI::App* world = app.add_subcommand("world", "make or check worlds");
  world->require_subcommand(1);
  struct RandomOptions {
    worlds::ForestParams forest;
    std::string type = "forest", out;
  };
  auto r = std::make_shared<RandomOptions>();
  CLI::App* rc = world->add_subcommand("random", "generate a seeded random world");
  rc->add_option("--type", r->type, "world type (forest)")->capture_default_str();
  rc->add_option("--seed", r->forest.seed, "random seed")
      ->check(kWholeNumber)
      ->capture_default_str();
  rc->add_option("--density", r->forest.density, "pillars per m²")->capture_default_str();
  rc->add_option("--length", r->forest.length, "forest length along x, m")->capture_default_str();
  rc->add_option("--width", r->forest.width, "forest width along y, m")->capture_default_str();
  rc->add_option("--out", r->out, "write to this file instead of standard output");
  struct CheckOptions {
    std::string file, config;
    std::vector<std::string> sets;
  };
  auto c = std::make_shared<CheckOptions>();
  CLI::App* cc = world->add_subcommand("check", "validate a world file");
  cc->add_option("file", c->file, "world YAML file")->required();
  cc->add_option("--config", c->config, "YAML configuration (vehicle.envelope_*)");
  cc->add_option("--set", c->sets, "override a config key: key.path=value (repeatable)");
  return {{rc, [r] { return runWorldRandom(r->type, r->forest, r->out); }},
          {cc, [c] { return runWorldCheck(c->file, c->config, c->sets); }}};
}

Command configCommand(CLI::App& app) {
  struct ConfigOptions {
    std::string file;
    std::vector<std::string> sets;
    bool yaml = false;
  };
  auto o = std::make_shared<ConfigOptions>();
  CLI::App* c = app.add_subcommand("config", "print every config key with its value");
  c->add_option("--config", o->file, "YAML config file to apply first");
  c->add_option("--set", o->sets, "override: key.path=value");
  c->add_flag("--yaml", o->yaml, "print the configuration as YAML that --config loads back");
  return {c, [o] {
            sim::Config config = sim::loadConfig(o->file, o->sets);
            if (o->yaml) {
              std::fputs(sim::configYaml(config).c_str(), stdout);
              return std::fflush(stdout) == 0 && !std::ferror(stdout) ? kExitOk : kExitInternal;
            }
            for (const sim::ConfigField& f : sim::listFields(config))
              std::printf("%-46s %-10s %-16s %s\n", f.key.c_str(), f.value.c_str(),
                          f.range.c_str(), f.description.c_str());
            return kExitOk;
          }};
}

// quadsim bench sim | map | search | optimizer
std::vector<Command> benchCommands(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks (JSON output)");
  bench->require_subcommand(1);
  struct BenchOptions {
    std::string json, scen, planners = "mjps";
    int limit = 0, trials = 100;
  };
  auto o = std::make_shared<BenchOptions>();
  const auto json_option = [&o](CLI::App* c) {
    c->add_option("--json", o->json, "write results to this JSON file")->required();
  };
  CLI::App* sim_cmd = bench->add_subcommand("sim", "physics + control speed, video fps");
  json_option(sim_cmd);
  CLI::App* map_cmd = bench->add_subcommand("map", "depth rendering and voxel-map integration");
  json_option(map_cmd);
  CLI::App* search = bench->add_subcommand("search", "A* and JPS on Moving AI and forest maps");
  search->add_option("--movingai", o->scen, "a Moving AI .3dscen file (its .3dmap beside it)")
      ->check(CLI::ExistingFile);
  search->add_option("--limit", o->limit, "only the first N problems (0: all)")
      ->check(kWholeNumber)
      ->capture_default_str();
  json_option(search);
  CLI::App* opt =
      bench->add_subcommand("optimizer", "front end + back end on random cylinder patches");
  opt->add_option("--trials", o->trials, "plans per density")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  json_option(opt);
  opt->add_option("--planner", o->planners,
                  "comma-separated planners, each on the same worlds (" +
                      planner::manager::plannerNameList() + ")")
      ->capture_default_str();
  return {{sim_cmd, [o] { return bench::runSimBenchmark(o->json); }},
          {map_cmd, [o] { return bench::runMapBenchmark(o->json); }},
          {search, [o] { return bench::runSearchBenchmark(o->scen, o->json, o->limit); }},
          {opt, [o] {
             return bench::runOptimizerBenchmark(o->json, o->trials,
                                                 sim::parsePlannerList(o->planners));
           }}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quadsim: M-JPS + gradient-descent B-spline planner and its MuJoCo testbed"};
  app.require_subcommand(1);
  // the subcommands; a nested one (sweep merge) before its parent, which counts as parsed too
  std::vector<Command> commands{flyCommand(app)};
  Command merge;
  const Command sweep = sweepCommand(app, merge);
  commands.push_back(merge);
  commands.push_back(sweep);
  commands.push_back(evalMapCommand(app));
  for (Command& c : worldCommands(app)) commands.push_back(std::move(c));
  commands.push_back(configCommand(app));
  commands.push_back(tablesCommand(app));
  commands.push_back(reportCommand(app));
  for (Command& c : benchCommands(app)) commands.push_back(std::move(c));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }
  try {
    for (const Command& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const InputError& e) {
    sim::endProgressLine();
    std::fprintf(stderr, "quadsim: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    sim::endProgressLine();
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitInternal;
}
