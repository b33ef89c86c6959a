// quadsim: the command-line program. Exit codes (DESIGN.md): 0 success, 2 bad input,
// 3 the mission ran but failed, 1 internal error.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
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

int runFly(const FlyOptions& o, bool evaluate_map = false) {
  sim::FlightSetup setup;
  setup.world = worlds::loadWorld(o.world);
  if (const std::string problem = worlds::startGoalProblem(setup.world); !problem.empty())
    throw worlds::InputError(o.world + ": " + problem);
  setup.config = sim::loadConfig(o.config, o.sets);
  if (evaluate_map) {
    setup.config.perception.enabled = true;
    setup.record_depth_returns = true;
  }
  setup.reference = sim::parseReferenceKind(o.reference);
  if (o.planner_given) {
    const std::vector<std::string> names = sim::parsePlannerList(o.planner);
    if (names.size() != 1) throw worlds::InputError("--planner: fly takes one planner");
    setup.config.planner.planner = names.front();
    setup.reference = sim::ReferenceKind::kPlanner;
  }
  // (NaN fails the comparison: refused too)
  if (!(o.duration >= 0 && o.duration <= 3600))
    throw worlds::InputError("--duration: must be a number of seconds in [0, 3600] (0: config)");
  setup.duration_s = o.duration;
  setup.seed = o.seed;
  if (!o.model.empty()) setup.model_path = o.model;
  sim::checkVehicleModel(setup.model_path, !o.video.empty());

  // the video first: a path it cannot write is bad input, found before anything is written
  std::optional<sim::FlightVideo> video;
  if (!o.video.empty()) {
    if (fs::is_directory(o.video))
      throw worlds::InputError("--video " + o.video + ": is a directory, not a file");
    try {
      if (fs::path(o.video).has_parent_path())
        sim::makeDirectory(fs::path(o.video).parent_path().string());
    } catch (const worlds::InputError& e) {
      throw worlds::InputError("--video " + o.video + ": " + e.what());
    }
    if (FILE* f = std::fopen(o.video.c_str(), "ab"))
      std::fclose(f);
    else
      throw worlds::InputError("--video " + o.video + ": cannot write: " + std::strerror(errno));
    video.emplace(o.video, setup.config.video, setup.world);
    setup.frame_rate_hz = setup.config.video.fps;
    setup.on_frame = [&](const sim::FrameContext& f) { video->onFrame(f); };
  }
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

  const sim::RunInfo info{o.world, autonomous ? "planner" : o.reference, o.seed,
                          autonomous ? setup.config.planner.planner : ""};
  sim::writeJson(o.out + "/summary.json", sim::summaryJson(result, info));
  nlohmann::json timing = sim::timingJson(result);
  if (video) {
    timing["video_frames"] = video->frames();
    timing["video_render_encode_s"] = video->renderSeconds();
  }
  if (result.depth_frames > 0) {
    timing["depth_frames"] = result.depth_frames;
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quadsim: M-JPS + gradient-descent B-spline planner and its MuJoCo testbed"};
  app.require_subcommand(1);

  // quadsim fly
  FlyOptions fly;
  CLI::App* fly_cmd = app.add_subcommand("fly", "fly a mission in a world");
  fly_cmd->add_option("--world", fly.world, "world YAML file")->required();
  fly_cmd->add_option("--reference", fly.reference, "hover | figure8 | waypoints")
      ->capture_default_str();
  fly_cmd->add_option("--duration", fly.duration, "mission duration for hover, s (0: config)");
  fly_cmd->add_option("--video", fly.video, "write an MP4 video to this file");
  fly_cmd->add_option("--out", fly.out, "output directory")->capture_default_str();
  fly_cmd->add_option("--seed", fly.seed, "random seed")
      ->check(kWholeNumber)
      ->capture_default_str();
  fly_cmd->add_option("--config", fly.config, "YAML config file (see `quadsim config`)");
  fly_cmd->add_option("--set", fly.sets, "override a config key: key.path=value (repeatable)");
  fly_cmd->add_option("--model", fly.model, "vehicle MJCF (default: models/quadrotor.xml)");
  fly_cmd->add_flag("--quiet", fly.quiet, "no progress line");
  fly_cmd->add_option("--planner", fly.planner,
                      "fly the autonomous mission with this local planner (" +
                          planner::manager::plannerNameList() +
                          "; --reference planner uses planner.name)");

  // quadsim sweep
  sim::SweepOptions sweep;
  CLI::App* sweep_cmd =
      app.add_subcommand("sweep", "success rate of the autonomous mission over seeded worlds");
  sweep_cmd->add_option("--type", sweep.type, "world type (forest)")->capture_default_str();
  sweep_cmd->add_option("--seeds", sweep.seeds, "seeds and ranges: 1-100,205,300-310")
      ->capture_default_str();
  sweep_cmd->add_option("--density", sweep.density, "pillars per m²")->capture_default_str();
  sweep_cmd
      ->add_option("--planner", sweep.planner,
                   "comma-separated planners, each flown on every seed (" +
                       planner::manager::plannerNameList() + ")")
      ->capture_default_str();
  sweep_cmd->add_option("--out", sweep.out, "output directory")->capture_default_str();
  sweep_cmd->add_option("--config", sweep.config, "YAML config file");
  sweep_cmd->add_option("--set", sweep.sets, "override a config key: key.path=value");
  sweep_cmd->add_flag("--quiet", sweep.quiet, "no progress line");
  sweep_cmd->add_option("--shard", sweep.shard, "K/N: every N-th seed of the list from the K-th");
  sweep_cmd->add_option("--jobs", sweep.jobs, "flights at once (child processes)")
      ->capture_default_str();
  sweep_cmd->add_flag("--resume", sweep.resume, "skip the runs already in DIR/runs.jsonl");
  sweep_cmd->add_flag("--force", sweep.force, "replace an earlier sweep in DIR");
  std::vector<std::string> merge_dirs;
  std::string merge_out = "out/sweep";
  bool merge_force = false, merge_quiet = false;
  CLI::App* merge_cmd = sweep_cmd->add_subcommand(
      "merge", "join sweeps run apart (shards) into one: runs.jsonl, sweep.json, replays");
  merge_cmd->add_option("dirs", merge_dirs, "sweep directories")->required();
  merge_cmd->add_option("--out", merge_out, "output directory")->capture_default_str();
  merge_cmd->add_flag("--force", merge_force, "replace an earlier sweep in --out");
  merge_cmd->add_flag("--quiet", merge_quiet, "no summary line on standard error");

  // quadsim eval-map
  FlyOptions eval;
  eval.out = "out/eval-map";
  CLI::App* eval_cmd =
      app.add_subcommand("eval-map", "scan flight with the depth camera; map precision/recall");
  eval_cmd->add_option("--world", eval.world, "world YAML file")->required();
  eval_cmd->add_option("--reference", eval.reference, "scan path: waypoints | figure8 | hover")
      ->capture_default_str();
  eval_cmd->add_option("--out", eval.out, "output directory (map_eval.json)")
      ->capture_default_str();
  eval_cmd->add_option("--video", eval.video, "write an MP4 video to this file");
  eval_cmd->add_option("--seed", eval.seed, "random seed")
      ->check(kWholeNumber)
      ->capture_default_str();
  eval_cmd->add_option("--config", eval.config, "YAML config file");
  eval_cmd->add_option("--set", eval.sets, "override a config key: key.path=value (repeatable)");
  eval_cmd->add_flag("--quiet", eval.quiet, "no progress line");

  // quadsim world random | check
  CLI::App* world_cmd = app.add_subcommand("world", "make or check worlds");
  world_cmd->require_subcommand(1);
  worlds::ForestParams forest;
  std::string world_type = "forest", world_out;
  CLI::App* random_cmd = world_cmd->add_subcommand("random", "generate a seeded random world");
  random_cmd->add_option("--type", world_type, "world type (forest)")->capture_default_str();
  random_cmd->add_option("--seed", forest.seed, "random seed")
      ->check(kWholeNumber)
      ->capture_default_str();
  random_cmd->add_option("--density", forest.density, "pillars per m²")->capture_default_str();
  random_cmd->add_option("--length", forest.length, "forest length along x, m")
      ->capture_default_str();
  random_cmd->add_option("--width", forest.width, "forest width along y, m")->capture_default_str();
  random_cmd->add_option("--out", world_out, "write to this file instead of standard output");
  std::string check_file;
  CLI::App* check_cmd = world_cmd->add_subcommand("check", "validate a world file");
  check_cmd->add_option("file", check_file, "world YAML file")->required();

  // quadsim config
  std::string config_file;
  std::vector<std::string> config_sets;
  CLI::App* config_cmd = app.add_subcommand("config", "print every config key with its value");
  config_cmd->add_option("--config", config_file, "YAML config file to apply first");
  config_cmd->add_option("--set", config_sets, "override: key.path=value");
  bool config_yaml = false;
  config_cmd->add_flag("--yaml", config_yaml,
                       "print the configuration as YAML that --config loads back");

  // quadsim tables
  sim::TablesOptions tables;
  CLI::App* tables_cmd = app.add_subcommand(
      "tables", "the paper's Tables I and II for each planner (table1.md, table2.md, tables.png)");
  tables_cmd->add_option("--out", tables.out, "output directory")->capture_default_str();
  tables_cmd->add_option("--seeds", tables.seeds, "Table II forest seeds A-B")
      ->capture_default_str();
  tables_cmd->add_option("--density", tables.density, "Table II forests, pillars per m²")
      ->capture_default_str();
  tables_cmd->add_option("--planner", tables.planners, "comma-separated planners")
      ->capture_default_str();
  tables_cmd->add_option("--world", tables.world,
                         "Table I mission world (default: worlds/table1_forest.yaml)");
  tables_cmd->add_option("--jobs", tables.jobs, "flights at once (processes)")
      ->capture_default_str();
  tables_cmd->add_option("--config", tables.config, "YAML config file for every flight");
  tables_cmd->add_option("--set", tables.sets, "override a config key for every flight");
  tables_cmd->add_flag("--quiet", tables.quiet, "no progress lines");
  tables_cmd->add_flag("--force", tables.force, "replace an earlier run in --out");

  // quadsim bench
  CLI::App* bench_cmd = app.add_subcommand("bench", "benchmarks (JSON output)");
  bench_cmd->require_subcommand(1);
  std::string bench_json;
  CLI::App* bench_sim = bench_cmd->add_subcommand("sim", "physics + control speed, video fps");
  bench_sim->add_option("--json", bench_json, "write results to this JSON file")->required();
  CLI::App* bench_map =
      bench_cmd->add_subcommand("map", "depth rendering and voxel-map integration");
  bench_map->add_option("--json", bench_json, "write results to this JSON file")->required();
  std::string bench_scen;
  int bench_limit = 0;
  CLI::App* bench_search =
      bench_cmd->add_subcommand("search", "A* and JPS on Moving AI and forest maps");
  bench_search
      ->add_option("--movingai", bench_scen, "a Moving AI .3dscen file (its .3dmap beside it)")
      ->check(CLI::ExistingFile);
  bench_search->add_option("--limit", bench_limit, "only the first N problems (0: all)")
      ->check(kWholeNumber)
      ->capture_default_str();
  bench_search->add_option("--json", bench_json, "write results to this JSON file")->required();
  int bench_trials = 100;
  CLI::App* bench_opt =
      bench_cmd->add_subcommand("optimizer", "front end + back end on random cylinder patches");
  bench_opt->add_option("--trials", bench_trials, "plans per density")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  bench_opt->add_option("--json", bench_json, "write results to this JSON file")->required();
  std::string bench_planners = "mjps";
  bench_opt
      ->add_option("--planner", bench_planners,
                   "comma-separated planners, each on the same worlds (" +
                       planner::manager::plannerNameList() + ")")
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitBadInput;
  }

  try {
    fly.planner_given = fly_cmd->count("--planner") > 0;
    if (fly_cmd->parsed()) return runFly(fly);
    const auto self = [] {
      std::error_code ec;
      const fs::path path = fs::read_symlink("/proc/self/exe", ec);
      if (ec) throw std::runtime_error("cannot find this program's path: " + ec.message());
      return path.string();
    };
    if (merge_cmd->parsed())
      return sim::mergeSweeps(merge_dirs, merge_out, merge_force, merge_quiet);
    if (sweep_cmd->parsed()) {
      try {
        return sim::runSweep(sweep, self());
      } catch (const std::invalid_argument& e) {
        throw worlds::InputError(e.what());
      }
    }
    if (tables_cmd->parsed()) return sim::runTables(tables, self());
    if (eval_cmd->parsed()) {
      return runFly(eval, true);  // the map is evaluated even when the scan flight fails
    }
    if (random_cmd->parsed()) {
      if (world_type != "forest") throw worlds::InputError("--type: only 'forest' is available");
      try {
        worlds::validate(forest);
      } catch (const std::invalid_argument& e) {
        throw worlds::InputError(e.what());
      }
      const std::string yaml = worlds::toYaml(worlds::randomForest(forest));
      if (world_out.empty()) {
        std::cout << yaml << std::flush;
        if (!std::cout) throw worlds::InputError("standard output: write failed");
      } else {
        std::ofstream out(world_out);
        out << yaml;
        if (!out) throw worlds::InputError(world_out + ": cannot write");
        std::printf("wrote %s\n", world_out.c_str());
      }
      return kExitOk;
    }
    if (check_cmd->parsed()) {
      const worlds::World w = worlds::loadWorld(check_file);
      if (const std::string problem = worlds::startGoalProblem(w); !problem.empty())
        throw worlds::InputError(check_file + ": " + problem);
      std::printf("%s: ok (%zu obstacle primitives)\n", check_file.c_str(),
                  worlds::primitives(w).size());
      return kExitOk;
    }
    if (config_cmd->parsed()) {
      sim::Config config = sim::loadConfig(config_file, config_sets);
      if (config_yaml) {
        std::fputs(sim::configYaml(config).c_str(), stdout);
        return std::fflush(stdout) == 0 && !std::ferror(stdout) ? kExitOk : kExitInternal;
      }
      for (const sim::ConfigField& f : sim::listFields(config))
        std::printf("%-45s %-10s %s\n", f.key.c_str(), f.value.c_str(), f.description.c_str());
      return kExitOk;
    }
    if (bench_sim->parsed()) return bench::runSimBenchmark(bench_json);
    if (bench_map->parsed()) return bench::runMapBenchmark(bench_json);
    if (bench_opt->parsed())
      return bench::runOptimizerBenchmark(bench_json, bench_trials,
                                          sim::parsePlannerList(bench_planners));
    if (bench_search->parsed())
      return bench::runSearchBenchmark(bench_scen, bench_json, bench_limit);
  } catch (const worlds::InputError& e) {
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
