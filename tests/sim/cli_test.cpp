// The quadsim program: exit codes and messages for bad input (DESIGN.md: 0 success, 2 bad
// input, 3 mission failed, 1 internal error).

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string output;  // stdout and stderr
};

CliRun quadsim(const std::string& args) {
  const std::string cmd = std::string(QUADSIM_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  CliRun r;
  char buf[4096];
  while (p && std::fgets(buf, sizeof(buf), p)) r.output += buf;
  const int status = p ? pclose(p) : -1;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("quadsim_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::string world(const std::string& name) {
    return std::string(QUADSIM_SOURCE_DIR) + "/worlds/" + name;
  }
  fs::path dir_;
};

TEST_F(Cli, MissingWorldFileIsBadInput) {
  const CliRun r = quadsim("fly --world /nonexistent.yaml --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent.yaml: cannot open file"), std::string::npos) << r.output;
}

TEST_F(Cli, MalformedWorldNamesFileLineAndKey) {
  const std::string w =
      write("bad.yaml", "name: bad\ncylinders:\n  - {center: [1, 2], radius: 0.3, hieght: 2}\n");
  const CliRun r = quadsim("fly --world " + w + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.yaml:3:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cylinders[0].hieght: unknown key"), std::string::npos) << r.output;
}

TEST_F(Cli, StartInsideAnObstacleIsBadInput) {
  const std::string w =
      write("blocked.yaml", "goal: [3, 0, 1]\ncylinders: [{center: [0, 0], radius: 0.5}]\n");
  const CliRun r = quadsim("fly --world " + w + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("start pose overlaps obstacle cylinders[0]"), std::string::npos)
      << r.output;
}

TEST_F(Cli, BadConfigAndSetAreBadInput) {
  const std::string c = write("cfg.yaml", "controller:\n  max_tilt_deg: 120\n");
  CliRun r = quadsim("fly --world " + world("empty.yaml") + " --config " + c + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("cfg.yaml:2:17: controller.max_tilt_deg: must be in [1, 80]"),
            std::string::npos)
      << r.output;
  r = quadsim("fly --world " + world("empty.yaml") + " --set loop.nothing=1 --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--set loop.nothing: unknown key"), std::string::npos) << r.output;
  r = quadsim("fly --world " + world("empty.yaml") + " --reference circle --quiet");
  EXPECT_EQ(r.code, 2);
}

TEST_F(Cli, UnknownOptionIsBadInput) {
  EXPECT_EQ(quadsim("fly --wrold x.yaml").code, 2);
  EXPECT_EQ(quadsim("teleport").code, 2);
  EXPECT_EQ(quadsim("--help").code, 0);
}

TEST_F(Cli, SuccessfulFlightWritesOutputs) {
  const std::string out = (dir_ / "run").string();
  const CliRun r = quadsim("fly --world " + world("empty.yaml") +
                           " --reference hover --duration 2 --out " + out + " --quiet");
  EXPECT_EQ(r.code, 0) << r.output;
  for (const char* f : {"summary.json", "timeline.csv", "events.jsonl", "timing.json"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  std::ifstream in(fs::path(out) / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("\"success\": true"), std::string::npos);
}

TEST_F(Cli, FailedMissionExitsWith3) {
  const std::string out = (dir_ / "crash").string();
  const CliRun r = quadsim("fly --world " + world("wall.yaml") + " --reference waypoints --out " +
                           out + " --quiet");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("collision"), std::string::npos);
}

TEST_F(Cli, TheClearanceEnvelopeComesFromTheConfiguration) {
  // the start 0.45 m from a pillar's surface
  const std::string w = (dir_ / "pillar_near.yaml").string();
  std::ofstream(w) << "name: pillar_near\nground: true\n"
                      "bounds: {min: [-3, -3, 0], max: [3, 3, 3]}\n"
                      "start: {position: [0, 0, 0], yaw_deg: 0}\n"
                      "cylinders:\n  - {center: [0.7, 0], radius: 0.25, z_max: 3}\n";
  EXPECT_EQ(quadsim("world check " + w).code, 0);
  const CliRun big = quadsim("world check " + w + " --set vehicle.envelope.radius_m=0.5");
  EXPECT_EQ(big.code, 2) << big.output;
  EXPECT_NE(big.output.find("start pose overlaps obstacle cylinders[0]"), std::string::npos)
      << big.output;
  // the flight's clearance is measured from the configured envelope
  auto clearance = [&](const std::string& radius, const std::string& name) {
    const std::string out = (dir_ / name).string();
    const CliRun r = quadsim("fly --world " + w + " --reference hover --duration 1 --quiet --out " +
                             out + " --set vehicle.envelope.radius_m=" + radius);
    EXPECT_EQ(r.code, 0) << r.output;
    std::ifstream in(fs::path(out) / "summary.json");
    return nlohmann::json::parse(in).at("min_clearance_m").get<double>();
  };
  EXPECT_NEAR(clearance("0.19", "env19") - clearance("0.29", "env29"), 0.10, 0.01);
}

TEST_F(Cli, RandomWorldIsValidAndSeeded) {
  const std::string a = (dir_ / "a.yaml").string(), b = (dir_ / "b.yaml").string();
  ASSERT_EQ(quadsim("world random --type forest --seed 5 --density 0.3 --out " + a).code, 0);
  ASSERT_EQ(quadsim("world random --type forest --seed 5 --density 0.3 --out " + b).code, 0);
  EXPECT_EQ(quadsim("world check " + a).code, 0);
  std::ifstream ia(a), ib(b);
  std::stringstream sa, sb;
  sa << ia.rdbuf();
  sb << ib.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  EXPECT_EQ(quadsim("world random --type forest --density -1").code, 2);
  EXPECT_EQ(quadsim("world random --type maze").code, 2);
}

}  // namespace

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// the autonomous mission: perception -> map -> trajectory manager -> cascade, default world
TEST_F(Cli, AutonomousMissionThroughTheDefaultWorld) {
  const std::string out = (dir_ / "auto").string();
  const CliRun r =
      quadsim("fly --world " + world("default.yaml") + " --planner mjps --out " + out + " --quiet");
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string summary = readFile(fs::path(out) / "summary.json");
  EXPECT_NE(summary.find("\"success\": true"), std::string::npos) << summary;
  for (const char* key : {"\"replans\"", "\"frontend_ms_median\"", "\"optimize_ms_median\"",
                          "\"mapping_ms_median\"", "\"esdf_ms_median\""})
    EXPECT_NE(summary.find(key), std::string::npos) << key;
  EXPECT_NE(summary.find("\"planner\": \"mjps\""), std::string::npos) << summary;
  // an unknown planner, or a list where one is expected: one line naming the planners, exit 2
  for (const char* bad : {"nope", "mjps,ego", "''", "mjps,"}) {
    const CliRun b =
        quadsim("fly --world " + world("default.yaml") + " --planner " + bad + " --quiet");
    EXPECT_EQ(b.code, 2) << bad << ": " << b.output;
  }
  const CliRun nope = quadsim("fly --world " + world("default.yaml") + " --planner nope --quiet");
  EXPECT_NE(nope.output.find("mjps, ego, eni, ei"), std::string::npos) << nope.output;
  // bench optimizer takes a list too, and writes nothing for a bad one
  const fs::path json = dir_ / "optimizer.json";
  EXPECT_EQ(quadsim("bench optimizer --planner mjps,nope --json " + json.string()).code, 2);
  EXPECT_FALSE(fs::exists(json));
}

TEST_F(Cli, SweepRejectsBadInputAndWritesItsOutputs) {
  EXPECT_EQ(quadsim("sweep --seeds 5-1 --quiet --out " + (dir_ / "s0").string()).code, 2);
  EXPECT_EQ(quadsim("sweep --seeds x --quiet --out " + (dir_ / "s0").string()).code, 2);
  EXPECT_EQ(quadsim("sweep --type maze --quiet --out " + (dir_ / "s0").string()).code, 2);
  EXPECT_EQ(quadsim("sweep --density -1 --seeds 1-1 --quiet --out " + (dir_ / "s0").string()).code,
            2);
  // bad planner lists: exit 2 before any file is written
  for (const char* bad : {"nope", "mjps,nope", "mjps,mjps", "''"}) {
    const fs::path none = dir_ / "s_bad";
    const CliRun b = quadsim("sweep --seeds 1-1 --quiet --planner " + std::string(bad) + " --out " +
                             none.string());
    EXPECT_EQ(b.code, 2) << bad << ": " << b.output;
    EXPECT_FALSE(fs::exists(none)) << bad;
  }
  // two planners on the same seed: one block each in sweep.json, one line each in runs.jsonl
  const fs::path out = dir_ / "sweep";
  const CliRun r = quadsim("sweep --seeds 1-1 --planner mjps,ego --quiet --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string sweep = readFile(out / "sweep.json");
  EXPECT_NE(sweep.find("\"mjps\": {"), std::string::npos) << sweep;
  EXPECT_NE(sweep.find("\"ego\": {"), std::string::npos) << sweep;
  EXPECT_NE(sweep.find("\"runs\": 1"), std::string::npos) << sweep;
  EXPECT_NE(sweep.find("\"success_rate_ci95\""), std::string::npos) << sweep;
  const std::string runs = readFile(out / "runs.jsonl");
  EXPECT_NE(runs.find("\"planner\":\"mjps\""), std::string::npos) << runs;
  EXPECT_NE(runs.find("\"planner\":\"ego\""), std::string::npos) << runs;
  EXPECT_NE(runs.find("\"seed\":1"), std::string::npos);
  EXPECT_NE(sweep.find("\"envelope_touches\": 0"), std::string::npos) << sweep;
  // a flight whose envelope reached an obstacle counts in envelope_touches (success or not)
  const fs::path touched = dir_ / "touched";
  fs::copy(out, touched, fs::copy_options::recursive);
  std::string edited = runs;
  const size_t at = edited.find("\"min_clearance_m\":");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, edited.find(',', at) - at, "\"min_clearance_m\":-0.01");
  std::ofstream(touched / "runs.jsonl") << edited;
  const fs::path merged = dir_ / "merged";
  const CliRun m =
      quadsim("sweep merge " + touched.string() + " --out " + merged.string() + " --quiet");
  ASSERT_EQ(m.code, 0) << m.output;
  const std::string merged_sweep = readFile(merged / "sweep.json");
  EXPECT_NE(merged_sweep.find("\"envelope_touches\": 1"), std::string::npos);
  // ... and is a close pass, the low tail of the clearance
  EXPECT_NE(merged_sweep.find("\"close_passes\": 1"), std::string::npos) << merged_sweep;
  EXPECT_NE(merged_sweep.find("\"min_clearance_m_p5_of_runs\": -0.01"), std::string::npos);
}

// seed lists, shards, refusing to overwrite, resuming, merging: every bad value is exit 2 before
// anything is written; shards merged hold the same flights as one sweep of their seeds
TEST_F(Cli, SweepSeedListsShardsResumeAndMerge) {
  const fs::path none = dir_ / "none";
  for (const char* bad : {"--seeds 1-1x", "--seeds 1,1", "--seeds -1", "--seeds 1,,2",
                          "--seeds 1 --shard 0/2", "--seeds 1 --shard 3/2", "--seeds 1 --shard x",
                          "--seeds 1 --jobs 0", "--seeds 1 --resume --force"}) {
    const CliRun b = quadsim("sweep --quiet " + std::string(bad) + " --out " + none.string());
    EXPECT_EQ(b.code, 2) << bad << ": " << b.output;
    EXPECT_FALSE(fs::exists(none)) << bad;
  }
  const fs::path s1 = dir_ / "s1", s2 = dir_ / "s2", merged = dir_ / "merged";
  ASSERT_EQ(quadsim("sweep --quiet --seeds 1,2 --shard 1/2 --out " + s1.string()).code, 0);
  ASSERT_EQ(quadsim("sweep --quiet --seeds 1,2 --shard 2/2 --out " + s2.string()).code, 0);
  const std::string runs1 = readFile(s1 / "runs.jsonl"), runs2 = readFile(s2 / "runs.jsonl");
  EXPECT_NE(runs1.find("\"seed\":1,"), std::string::npos) << runs1;
  EXPECT_EQ(runs1.find("\"seed\":2,"), std::string::npos) << runs1;
  EXPECT_NE(runs2.find("\"seed\":2,"), std::string::npos) << runs2;
  EXPECT_NE(runs1.find("\"wall_s\":"), std::string::npos) << runs1;
  EXPECT_NE(runs1.find("\"commit\":"), std::string::npos) << runs1;
  const std::string sweep1 = readFile(s1 / "sweep.json");
  for (const char* key : {"\"commit\"", "\"config\"", "\"sets\"", "\"seeds\": \"1\""})
    EXPECT_NE(sweep1.find(key), std::string::npos) << key << " in " << sweep1;
  // an earlier sweep is kept: exit 2, runs.jsonl unchanged
  CliRun again = quadsim("sweep --quiet --seeds 1 --out " + s1.string());
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("--resume"), std::string::npos) << again.output;
  EXPECT_EQ(readFile(s1 / "runs.jsonl"), runs1);
  // merging the shards: both runs, and refusals
  CliRun m = quadsim("sweep merge " + s1.string() + " " + s2.string() + " --quiet --out " +
                     merged.string());
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(readFile(merged / "runs.jsonl"), runs1 + runs2);
  EXPECT_NE(readFile(merged / "sweep.json").find("\"runs\": 2"), std::string::npos);
  EXPECT_TRUE(fs::exists(merged / "config.yaml"));
  EXPECT_EQ(quadsim("sweep merge " + s1.string() + " --quiet --out " + merged.string()).code, 2);
  EXPECT_EQ(quadsim("sweep merge " + s1.string() + " " + s1.string() + " --quiet --force --out " +
                    (dir_ / "twice").string())
                .code,
            2);
  // resuming with another configuration is refused; with the same one only seed 2 is flown,
  // the same flight as in the shard
  EXPECT_EQ(
      quadsim("sweep --quiet --resume --seeds 1,2 --set planner.horizon_s=2.5 --out " + s1.string())
          .code,
      2);
  ASSERT_EQ(quadsim("sweep --quiet --resume --seeds 1,2 --out " + s1.string()).code, 0);
  const std::string resumed = readFile(s1 / "runs.jsonl");
  ASSERT_EQ(resumed.substr(0, runs1.size()), runs1);
  const auto field = [](const std::string& line, const std::string& key) {
    const size_t at = line.find("\"" + key + "\":");
    return at == std::string::npos ? std::string("?") : line.substr(at, line.find(',', at) - at);
  };
  const std::string added = resumed.substr(runs1.size());
  for (const char* key : {"seed", "path_length_m", "flight_time_s", "min_clearance_m", "success"})
    EXPECT_EQ(field(added, key), field(runs2, key)) << key;
}

// the world's bounds: the autonomous mission takes the longer way round a wall inside them
// (the shorter one, round the wall's near end, lies beyond them), and a flight that leaves
// them fails as out_of_bounds with the time and position
TEST_F(Cli, TheMissionKeepsWithinTheWorldsBoundsAndLeavingThemFails) {
  const fs::path out = dir_ / "bounded";
  const CliRun r = quadsim("fly --world " + world("bounded_wall.yaml") +
                           " --planner mjps --quiet --out " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::istringstream rows(readFile(out / "timeline.csv"));
  std::string row;
  std::getline(rows, row);  // header: t,state,x,y,z,...
  double y_min = 1e9, y_max = -1e9;
  while (std::getline(rows, row)) {
    std::istringstream cells(row);
    std::string t, state, x, y;
    std::getline(cells, t, ',');
    std::getline(cells, state, ',');
    std::getline(cells, x, ',');
    std::getline(cells, y, ',');
    y_min = std::min(y_min, std::stod(y));
    y_max = std::max(y_max, std::stod(y));
  }
  EXPECT_GE(y_min, -1.5) << "left the bounds round the wall's near end";
  EXPECT_GT(y_max, 4.0) << "round the wall's far end";
  // a figure-8 (6 m x 2 m) in bounds of 4 m x 4 m
  const std::string small =
      write("small.yaml", "bounds: {min: [-2, -2, 0], max: [2, 2, 3]}\ngoal: [1, 0, 1]\n");
  const fs::path out8 = dir_ / "figure8";
  const CliRun f =
      quadsim("fly --world " + small + " --reference figure8 --quiet --out " + out8.string());
  EXPECT_EQ(f.code, 3) << f.output;
  const std::string summary = readFile(out8 / "summary.json");
  EXPECT_NE(summary.find("\"failure_reason\": \"out_of_bounds\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"out_of_bounds_time_s\""), std::string::npos) << summary;
  EXPECT_NE(readFile(out8 / "events.jsonl").find("\"type\":\"out_of_bounds\""), std::string::npos);
}

// the demo's world: the mission sees the pillars on its way and replans round them
TEST_F(Cli, TheDemoMissionReplansRoundThePillarsOnItsWay) {
  const fs::path out = dir_ / "demo";
  const CliRun r = quadsim("fly --world " + world("demo.yaml") + " --planner mjps --quiet --out " +
                           out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string summary = readFile(out / "summary.json");
  EXPECT_NE(summary.find("\"collided\": false"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"replans\": 0,"), std::string::npos) << summary;
  // each replan's event says where its local part starts and ends, and its guide's length
  std::istringstream events(readFile(out / "events.jsonl"));
  int replans = 0;
  for (std::string line; std::getline(events, line);) {
    const nlohmann::json e = nlohmann::json::parse(line);
    if (e.value("outcome", "") != "replanned") continue;
    ++replans;
    ASSERT_TRUE(e.contains("plan_from") && e.contains("plan_to")) << line;
    double apart2 = 0;
    for (int i = 0; i < 3; ++i) {
      const double d = e["plan_to"][i].get<double>() - e["plan_from"][i].get<double>();
      apart2 += d * d;
    }
    EXPECT_GT(apart2, 0.5 * 0.5) << line;
    EXPECT_GE(e["guide_length_m"].get<double>(), std::sqrt(apart2) - 1e-6) << line;
  }
  EXPECT_GT(replans, 0);
}

// values a user cannot mean: exit 2 with the flag named, before anything runs
TEST_F(Cli, NumbersOutOfRangeAreBadInput) {
  const std::string empty = world("empty.yaml");
  const std::string out = " --out " + (dir_ / "none").string();
  for (const std::string& args :
       {"fly --world " + empty + " --reference hover --duration inf --quiet" + out,
        "fly --world " + empty + " --reference hover --duration nan --quiet" + out,
        "fly --world " + empty + " --reference hover --duration 1e6 --quiet" + out,
        "fly --world " + empty + " --seed -1 --quiet" + out, std::string("world random --seed -1"),
        "bench search --limit -5 --json " + (dir_ / "none.json").string(),
        "tables --seeds 9223372036854775806-9223372036854775807 --quiet" + out,
        "tables --seeds 1-1x --quiet" + out}) {
    const CliRun r = quadsim(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_TRUE(r.output.find("--duration") != std::string::npos ||
                r.output.find("--seed") != std::string::npos ||
                r.output.find("--limit") != std::string::npos)
        << args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "none"));
  EXPECT_FALSE(fs::exists(dir_ / "none.json"));
  // output that cannot be written is not lost silently
  EXPECT_EQ(quadsim("world random --seed 3 > /dev/full").code, 2);
}

// user errors that once ended as internal errors (exit 1), hung or were read wrongly: each is
// one line, exit 2, with nothing written
TEST_F(Cli, BadModelsVideosMapsAndFilesAreBadInput) {
  const std::string empty = world("empty.yaml");
  const std::string out = " --out " + (dir_ / "none").string();
  std::ifstream model_in(std::string(QUADSIM_SOURCE_DIR) + "/models/quadrotor.xml");
  const std::string model((std::istreambuf_iterator<char>(model_in)), {});
  const auto replaced = [&](const std::string& from, const std::string& to) {
    std::string m = model;
    for (size_t at = m.find(from); at != std::string::npos; at = m.find(from, at + to.size()))
      m.replace(at, from.size(), to);
    return m;
  };
  const std::string truncated = write("truncated.xml", model.substr(0, 500));
  const std::string no_body = write("no_body.xml", replaced("name=\"quadrotor\"", "name=\"q\""));
  const std::string no_depth = write("no_depth.xml", replaced("name=\"depth\"", "name=\"d\""));
  const std::string no_chase = write("no_chase.xml", replaced("name=\"chase\"", "name=\"c\""));
  const std::string no_joint = write("no_joint.xml", replaced("<freejoint name=\"root\"/>", ""));
  write("bad.3dmap", "voxel 3 3\n");
  const std::string scen = write("bad.3dmap.3dscen", "version 1\nbad.3dmap\n1 1 1 2 2 2 1.7 1\n");
  const std::string dup = write("dup.yaml", "goal: [4, 0, 1]\ngoal: [3, 0, 1]\n");
  const std::string docs = write("docs.yaml", "goal: [4, 0, 1]\n---\ngoal: [3, 0, 1]\n");
  const std::string cfg_dup = write("cfg.yaml", "loop:\n  extra_time_s: 5\n  extra_time_s: 6\n");
  const struct {
    std::string args, message;
  } cases[] = {
      {"fly --world " + empty + " --model " + truncated, "truncated.xml: unsuitable vehicle model"},
      {"fly --world " + empty + " --model " + no_body, "no body named 'quadrotor'"},
      {"fly --world " + empty + " --model " + no_joint, "must have a free joint"},
      {"fly --world " + empty + " --model " + no_depth, "no camera named 'depth'"},
      {"fly --world " + empty + " --model " + no_chase + " --video " + (dir_ / "v.mp4").string(),
       "no camera named 'chase'"},
      {"fly --world " + empty + " --video " + dir_.string(), "is a directory, not a file"},
      {"fly --world " + empty + " --video /proc/none/v.mp4", "--video /proc/none/v.mp4: "},
      {"fly --world " + empty + " --set perception.map.resolution_m=0.01",
       "perception.map: voxel map: the window"},
      {"fly --world " + empty + " --config " + dir_.string(), "is a directory, not a file"},
      {"fly --world " + empty + " --config " + cfg_dup, "loop.extra_time_s: duplicate key"},
      {"fly --world " + dup, "goal: duplicate key"},
      {"fly --world " + docs, "a second YAML document"},
      {"world check /dev/zero", "/dev/zero: not a regular file"},
      {"bench search --movingai " + scen + " --json " + (dir_ / "none.json").string(),
       "bad.3dmap:1: expected 'voxel X Y Z'"},
  };
  for (const auto& c : cases) {
    const CliRun r = quadsim(c.args + (c.args.rfind("fly", 0) == 0 ? " --quiet" + out : ""));
    EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
    // one line, the error itself first
    EXPECT_EQ(r.output.rfind("quadsim: error: ", 0), 0u) << c.args << ": " << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << c.args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "none"));
  EXPECT_FALSE(fs::exists(dir_ / "none.json"));
  EXPECT_FALSE(fs::exists(dir_ / "v.mp4"));
}

// perception.camera.frame_loss: whole depth frames lost, seeded; 0 loses none, 1 every one
TEST_F(Cli, DepthFramesAreLostAtTheConfiguredRate) {
  const auto frames = [&](const std::string& loss, const std::string& name) {
    const fs::path out = dir_ / name;
    const CliRun r = quadsim("fly --world " + world("empty.yaml") +
                             " --reference hover --duration 2 --quiet --set perception.enabled=true"
                             " --set perception.camera.frame_loss=" +
                             loss + " --out " + out.string());
    EXPECT_EQ(r.code, 0) << r.output;
    const std::string t = readFile(out / "timing.json");
    const auto value = [&t](const std::string& key) {
      const size_t at = t.find("\"" + key + "\": ");
      return at == std::string::npos ? -1L : std::stol(t.substr(at + key.size() + 4));
    };
    return std::make_pair(value("depth_frames"), value("depth_frames_lost"));
  };
  const auto none = frames("0", "none"), half = frames("0.5", "half"), all = frames("1", "all");
  EXPECT_GT(none.first, 50);
  EXPECT_EQ(none.second, 0);
  EXPECT_EQ(all.first, 0);
  EXPECT_EQ(all.second, none.first);
  EXPECT_EQ(half.first + half.second, none.first);
  EXPECT_GT(half.second, none.first / 4);
  EXPECT_LT(half.second, 3 * none.first / 4);
  EXPECT_EQ(frames("0.5", "again"), half);  // seeded
}

// quadsim config --yaml writes the whole configuration, numbers exactly, as YAML that --config
// loads back to the same configuration
TEST_F(Cli, ConfigYamlLoadsBackToTheSameConfiguration) {
  const std::string sets =
      " --set planner.name=ego --set loop.disturbance_force_std_n=0.123456789012 "
      "--set perception.enabled=true";
  const CliRun yaml = quadsim("config --yaml" + sets);
  ASSERT_EQ(yaml.code, 0) << yaml.output;
  const std::string file = write("all.yaml", yaml.output);
  const CliRun direct = quadsim("config" + sets), loaded = quadsim("config --config " + file);
  ASSERT_EQ(loaded.code, 0) << loaded.output;
  EXPECT_EQ(loaded.output, direct.output);
  EXPECT_NE(direct.output.find("0.123456789012"), std::string::npos) << direct.output;
}
}  // namespace

namespace {

// a regression flight (not the success-rate criterion, which `quadsim sweep` measures):
// the autonomous mission through the random forest of seed 2 reaches the goal without contact,
// replanning on the way
TEST_F(Cli, AutonomousMissionThroughARandomForest) {
  const std::string world = (dir_ / "forest.yaml").string();
  ASSERT_EQ(quadsim("world random --type forest --seed 2 --out " + world).code, 0);
  const std::string out = (dir_ / "forest_run").string();
  const CliRun r = quadsim("fly --world " + world + " --planner mjps --quiet --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string summary = readFile(fs::path(out) / "summary.json");
  EXPECT_NE(summary.find("\"collided\": false"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("\"replans\": 0,"), std::string::npos) << summary;
  EXPECT_TRUE(fs::exists(fs::path(out) / "topview.png"));
}

}  // namespace

namespace {

// the criterion: the autonomous mission over a fixed set of 20 seeded random forests
// at the default density (0.28 pillars/m²) succeeds in at least 90 % of them. One sweep with two
// flights at a time (--jobs 2: child processes); a failure lists the failed seeds and reasons.
TEST_F(Cli, TwentySeededForestsSucceedAtLeastNinetyPercent) {
  const fs::path a = dir_ / "seeds_1_20";
  const CliRun r = quadsim(
      "sweep --type forest --density 0.28 --planner mjps --quiet --seeds 1-20 "
      "--jobs 2 --out " +
      a.string());
  EXPECT_EQ(r.code, 0) << r.output;
  const std::string output = r.output;
  EXPECT_FALSE(fs::exists(a / "jobs")) << "the children's folders are removed once merged";
  int runs = 0, successes = 0;
  std::string failed;
  for (const fs::path& dir : {a}) {
    std::istringstream lines(readFile(dir / "runs.jsonl"));
    for (std::string line; std::getline(lines, line);) {
      ++runs;
      if (line.find("\"success\":true") != std::string::npos) {
        ++successes;
      } else {
        const size_t seed = line.find("\"seed\":"), reason = line.find("\"failure_reason\":");
        failed += line.substr(seed, line.find(',', seed) - seed) + " " +
                  line.substr(reason, line.find(',', reason) - reason) + "; ";
      }
    }
  }
  EXPECT_EQ(runs, 20) << output;
  EXPECT_GE(successes, 18) << successes << "/" << runs << " succeeded; failed: " << failed;
}

}  // namespace

namespace {

// quadsim tables at its smallest: Table I's mission and two forests per planner; well-formed
// files, and bad input refused before anything is written
TEST_F(Cli, TablesWritesBothTablesTheirJsonAndTheFigure) {
  for (const char* bad : {"--planner nope", "--planner ''", "--planner mjps,", "--seeds 3-1",
                          "--jobs 0", "--density -1", "--world missing.yaml"}) {
    const fs::path none = dir_ / "tables_bad";
    const CliRun b = quadsim("tables --quiet " + std::string(bad) + " --out " + none.string());
    EXPECT_EQ(b.code, 2) << bad << ": " << b.output;
    EXPECT_FALSE(fs::exists(none)) << bad;
  }
  const fs::path out = dir_ / "tables";
  const CliRun r = quadsim("tables --seeds 1-2 --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string t1 = readFile(out / "table1.md"), t2 = readFile(out / "table2.md");
  for (const char* row :
       {"| Proposed (`mjps`) |", "| EGO (`ego`) |", "| ENI (`eni`) |", "| EI (`ei`) |"}) {
    EXPECT_NE(t1.find(row), std::string::npos) << row << "\n" << t1;
    EXPECT_NE(t2.find(row), std::string::npos) << row << "\n" << t2;
  }
  EXPECT_NE(t1.find("The paper's Table I"), std::string::npos);
  EXPECT_NE(t2.find("| Proposed | 0.9201 |"), std::string::npos) << t2;
  const std::string json = readFile(out / "tables.json");
  for (const char* key :
       {"\"table1\"", "\"table2\"", "\"paper\"", "\"success_rate_ci95\"", "\"mapping_ms_median\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_NE(json.find("\"runs\": 2"), std::string::npos) << json;
  const std::string png = readFile(out / "tables.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // a second run into the same directory is refused, and the first run's files are kept
  const CliRun again = quadsim("tables --seeds 1-1 --quiet --out " + out.string());
  EXPECT_EQ(again.code, 2) << again.output;
  EXPECT_NE(again.output.find("--force"), std::string::npos) << again.output;
  EXPECT_EQ(readFile(out / "tables.json"), json);
}

}  // namespace

namespace {
bool isPng(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in && std::string(magic + 1, 3) == "PNG";
}
}  // namespace

// sweep --densities: one sweep per density and densities.json; report: figures of flights,
// sweeps and density sweeps, and a clear exit 2 for folders that are none of them
TEST_F(Cli, ReportDrawsFiguresOfAFlightASweepAndADensitySweep) {
  // bad densities: exit 2 before anything is written
  const fs::path none = dir_ / "none";
  for (const char* bad : {"0.1,x", "0.1,0.1", "-1", "0.1,", "' 0.1'", "nan", "0.1 --density 0.2"}) {
    const CliRun b = quadsim("sweep --seeds 1-1 --quiet --densities " + std::string(bad) +
                             " --out " + none.string());
    EXPECT_EQ(b.code, 2) << bad << ": " << b.output;
    EXPECT_FALSE(fs::exists(none)) << bad;
  }
  const fs::path d = dir_ / "densities";
  const CliRun s = quadsim("sweep --seeds 1-1 --densities 0.1,0.12 --quiet --out " + d.string());
  ASSERT_EQ(s.code, 0) << s.output;
  const std::string densities = readFile(d / "densities.json");
  EXPECT_NE(densities.find("\"density\": 0.12"), std::string::npos) << densities;
  EXPECT_NE(densities.find("\"success_rate_ci95\""), std::string::npos) << densities;
  EXPECT_TRUE(fs::exists(d / "density_0.10" / "sweep.json"));
  EXPECT_TRUE(fs::exists(d / "density_0.12" / "runs.jsonl"));
  // a second run refuses the earlier sweeps before flying
  EXPECT_EQ(quadsim("sweep --seeds 1-1 --densities 0.1 --quiet --out " + d.string()).code, 2);
  // another density into the same folder: densities.json tells of the densities flown only
  const fs::path again = dir_ / "densities_again";
  fs::copy(d, again, fs::copy_options::recursive);
  ASSERT_EQ(quadsim("sweep --seeds 1-1 --densities 0.14 --quiet --out " + again.string()).code, 0);
  const std::string only = readFile(again / "densities.json");
  EXPECT_NE(only.find("\"density\": 0.14"), std::string::npos) << only;
  EXPECT_EQ(only.find("\"density\": 0.12"), std::string::npos) << only;

  const CliRun rd = quadsim("report " + d.string());
  ASSERT_EQ(rd.code, 0) << rd.output;
  EXPECT_TRUE(isPng(d / "report" / "success_vs_density.png"));
  EXPECT_TRUE(fs::exists(d / "report" / "success_vs_density.svg"));
  // density sweeps flown in shards and merged per density: the figure from the folders alone
  const fs::path merged = dir_ / "merged_densities";
  for (const char* f : {"density_0.10", "density_0.12"})
    ASSERT_EQ(
        quadsim("sweep merge " + (d / f).string() + " --out " + (merged / f).string() + " --quiet")
            .code,
        0);
  const CliRun rm = quadsim("report " + merged.string());
  ASSERT_EQ(rm.code, 0) << rm.output;
  EXPECT_TRUE(isPng(merged / "report" / "success_vs_density.png"));
  EXPECT_NE(readFile(merged / "report" / "data" / "densities.json").find("\"density\": 0.12"),
            std::string::npos);
  const fs::path one = d / "density_0.10";
  const CliRun rs = quadsim("report " + one.string() + " --out " + (dir_ / "figs").string());
  ASSERT_EQ(rs.code, 0) << rs.output;
  for (const char* f : {"success", "per_replan", "runs"}) {
    EXPECT_TRUE(isPng(dir_ / "figs" / (std::string(f) + ".png"))) << f;
    EXPECT_TRUE(fs::exists(dir_ / "figs" / (std::string(f) + ".svg"))) << f;
  }
  // a flight folder
  const fs::path flight = dir_ / "flight";
  ASSERT_EQ(quadsim("fly --world " + world("empty.yaml") +
                    " --reference hover --duration 1 --quiet --out " + flight.string())
                .code,
            0);
  const CliRun rf = quadsim("report " + flight.string());
  ASSERT_EQ(rf.code, 0) << rf.output;
  EXPECT_TRUE(isPng(flight / "report" / "flight.png"));

  // what is not a report's folder, or is broken, is bad input naming the file and line
  EXPECT_EQ(quadsim("report " + (dir_ / "missing").string()).code, 2);
  const CliRun empty = quadsim("report " + none.string() + "_x");
  EXPECT_EQ(empty.code, 2);
  fs::create_directories(dir_ / "empty");
  const CliRun e = quadsim("report " + (dir_ / "empty").string());
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.output.find("not a flight, sweep or density-sweep folder"), std::string::npos)
      << e.output;
  const fs::path broken = dir_ / "broken";
  fs::copy(one, broken, fs::copy_options::recursive);
  std::ofstream(broken / "runs.jsonl", std::ios::app) << "{not json\n";
  const CliRun b = quadsim("report " + broken.string());
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.output.find("runs.jsonl:2: not a JSON line"), std::string::npos) << b.output;
  std::ofstream(flight / "timeline.csv", std::ios::app) << "1.0,hover,2\n";
  const CliRun bt = quadsim("report " + flight.string());
  EXPECT_EQ(bt.code, 2);
  EXPECT_NE(bt.output.find("timeline.csv:"), std::string::npos) << bt.output;
}
