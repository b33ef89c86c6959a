#include "sim/config.hpp"

#include <gtest/gtest.h>

#include <set>

#include "tests/common/member_count.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::sim {
namespace {

std::string errorOf(const std::string& text) {
  Config c;
  try {
    applyConfigText(c, text, "cfg.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string setError(const std::string& assignment) {
  Config c;
  try {
    applySet(c, assignment);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, FileOverridesDefaults) {
  Config c;
  applyConfigText(c,
                  "controller:\n  position_kp_xy: 1.5\n  velocity_xy: {ki: 0.5}\nvideo: {width: "
                  "640, height: 360}\n",
                  "cfg.yaml");
  EXPECT_DOUBLE_EQ(c.controller.position_kp_xy, 1.5);
  EXPECT_DOUBLE_EQ(c.controller.velocity_xy.ki, 0.5);
  EXPECT_DOUBLE_EQ(c.controller.velocity_xy.kp, controllers::CascadeParams{}.velocity_xy.kp);
  EXPECT_EQ(c.video.width, 640);
}

TEST(Config, SetOverrides) {
  Config c;
  applySet(c, "loop.emergency_action=hover");
  applySet(c, "controller.max_tilt_deg=30");
  EXPECT_EQ(c.loop.emergency_action, "hover");
  EXPECT_DOUBLE_EQ(c.controller.max_tilt_deg, 30);
}

TEST(ConfigErrors, UnknownKeyNamesLineAndKey) {
  const std::string e = errorOf("controller:\n  position_kp: 2\n");
  EXPECT_NE(e.find("cfg.yaml:2:16: controller.position_kp: unknown key"), std::string::npos) << e;
}

TEST(ConfigErrors, WrongType) {
  const std::string e = errorOf("video:\n  width: wide\n");
  EXPECT_NE(e.find("cfg.yaml:2:10: video.width: expected an integer, got 'wide'"),
            std::string::npos)
      << e;
  EXPECT_NE(errorOf("loop: [1, 2]\n").find("cfg.yaml:1:7: loop: unknown key"), std::string::npos);
}

TEST(ConfigErrors, OutOfRangeAndNaN) {
  EXPECT_NE(errorOf("controller: {max_tilt_deg: 95}\n")
                .find("controller.max_tilt_deg: must be in [1, 80], got 95"),
            std::string::npos);
  EXPECT_NE(errorOf("controller: {position_kp_z: .nan}\n")
                .find("controller.position_kp_z: must be finite"),
            std::string::npos);
  EXPECT_NE(errorOf("loop: {emergency_action: panic}\n").find("must be one of: descend, hover"),
            std::string::npos);
}

TEST(ConfigErrors, CrossFieldChecks) {
  EXPECT_NE(errorOf("loop: {control_rate_hz: 300}\n").find("must divide loop.physics_rate_hz"),
            std::string::npos);
  EXPECT_NE(errorOf("video: {width: 641}\n").find("must be even"), std::string::npos);
}

TEST(ConfigErrors, SetErrors) {
  EXPECT_NE(setError("controller.nope=1").find("--set controller.nope: unknown key"),
            std::string::npos);
  EXPECT_NE(setError("controller.max_tilt_deg").find("expected key.path=value"), std::string::npos);
  EXPECT_NE(setError("controller.max_tilt_deg=[1,2]").find("expected a single value"),
            std::string::npos);
  EXPECT_NE(setError("video.fps=fast").find("--set:"), std::string::npos);
}

TEST(ConfigErrors, MissingFile) {
  Config c;
  EXPECT_THROW(applyConfigFile(c, "/nonexistent/config.yaml"), InputError);
}

// every member of every parameter struct declared exactly once, each with one range
template <class S>
void expectEveryMemberDeclared(const char* name) {
  S s{};
  FieldList list;
  describeFields(s, list);
  EXPECT_EQ(static_cast<size_t>(list.declarations()), testing::memberCount<S>())
      << name << ": a member without a declaration, or one declared twice";
}

TEST(Config, EveryMemberOfEveryParameterStructIsDeclaredOnce) {
  expectEveryMemberDeclared<Config>("Config");
  expectEveryMemberDeclared<LoopConfig>("LoopConfig");
  expectEveryMemberDeclared<controllers::SafetyLimits>("SafetyLimits");
  expectEveryMemberDeclared<VehicleConfig>("VehicleConfig");
  expectEveryMemberDeclared<worlds::VehicleEnvelope>("VehicleEnvelope");
  expectEveryMemberDeclared<controllers::CascadeParams>("CascadeParams");
  expectEveryMemberDeclared<controllers::PidGains>("PidGains");
  expectEveryMemberDeclared<ReferenceConfig>("ReferenceConfig");
  expectEveryMemberDeclared<VideoConfig>("VideoConfig");
  expectEveryMemberDeclared<PerceptionConfig>("PerceptionConfig");
  expectEveryMemberDeclared<DepthCameraConfig>("DepthCameraConfig");
  expectEveryMemberDeclared<planner::map::VoxelMapParams>("VoxelMapParams");
  expectEveryMemberDeclared<planner::manager::ManagerParams>("ManagerParams");
  expectEveryMemberDeclared<planner::manager::LocalPlannerParams>("LocalPlannerParams");
  expectEveryMemberDeclared<planner::search::MJpsParams>("MJpsParams");
  expectEveryMemberDeclared<planner::search::SearchParams>("SearchParams");
  expectEveryMemberDeclared<planner::optimize::OptimizerParams>("OptimizerParams");
  expectEveryMemberDeclared<planner::optimize::EgoParams>("EgoParams");
  expectEveryMemberDeclared<planner::optimize::EsdfOptimizerParams>("EsdfOptimizerParams");
  expectEveryMemberDeclared<FaultConfig>("FaultConfig");
  expectEveryMemberDeclared<EstimateFaults>("EstimateFaults");
  expectEveryMemberDeclared<OdometryFaults>("OdometryFaults");
  expectEveryMemberDeclared<CameraFaults>("CameraFaults");
  expectEveryMemberDeclared<PlannerFaults>("PlannerFaults");
  expectEveryMemberDeclared<MotorFaults>("MotorFaults");
  expectEveryMemberDeclared<WindFaults>("WindFaults");

  // one key per member, no member under two keys, every range a range holding its default
  Config c;
  const std::vector<Field> fields = fieldsOf(c);
  std::set<std::string> keys;
  std::set<const void*> members;
  for (const Field& f : fields) {
    EXPECT_TRUE(keys.insert(f.key).second) << f.key << " declared twice";
    const void* member = f.number  ? static_cast<const void*>(f.number)
                         : f.int32 ? static_cast<const void*>(f.int32)
                         : f.int64 ? static_cast<const void*>(f.int64)
                         : f.flag  ? static_cast<const void*>(f.flag)
                                   : nullptr;
    if (member) {
      EXPECT_TRUE(members.insert(member).second) << f.key << ": a member with two keys";
    }
    EXPECT_LE(f.lo, f.hi) << f.key;
    EXPECT_TRUE(f.inRange()) << f.key << ": default " << f.text() << " outside " << f.rangeText();
    EXPECT_FALSE(f.meaning.empty()) << f.key;
  }
}

TEST(Config, RenamedKeysSayTheirNewName) {
  EXPECT_NE(setError("planner.knot_span_s=0.3").find("it is now planner.local.knot_span_s"),
            std::string::npos)
      << setError("planner.knot_span_s=0.3");
  EXPECT_NE(errorOf("planner: {frontend: {max_time_ms: 5}}\n")
                .find("cfg.yaml:1:35: planner.frontend.max_time_ms: unknown key: it is now "
                      "planner.local.search.max_time_ms"),
            std::string::npos)
      << errorOf("planner: {frontend: {max_time_ms: 5}}\n");
  EXPECT_NE(setError("vehicle.envelope_radius_m=0.2").find("vehicle.envelope.radius_m"),
            std::string::npos);
}

TEST(Config, VectorFieldsAreListsOfThree) {
  Config c;
  applySet(c, "perception.map.window_size_m=[12, 14, 5]");
  EXPECT_EQ(c.perception.map.window_size, Eigen::Vector3d(12, 14, 5));
  applyConfigText(c, "perception: {map: {window_size_m: [10, 11, 4]}}\n", "cfg.yaml");
  EXPECT_EQ(c.perception.map.window_size, Eigen::Vector3d(10, 11, 4));
  EXPECT_NE(setError("perception.map.window_size_m=[1, 2]").find("expected a list [x, y, z]"),
            std::string::npos);
  EXPECT_NE(setError("perception.map.window_size_m=[10, 10, 500]").find("must be in [1, 200]"),
            std::string::npos)
      << setError("perception.map.window_size_m=[10, 10, 500]");
  EXPECT_NE(configYaml(c).find("window_size_m: [10, 11, 4]"), std::string::npos);
}

TEST(Config, ACodeBuiltConfigOutOfRangeIsRefusedByName) {
  Config c;
  c.planner.local.knot_span = 5;
  try {
    validate(c);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.local.knot_span_s = 5 is outside [0.02, 2]"),
              std::string::npos)
        << e.what();
  }
}

TEST(Config, ListsEveryField) {
  Config c;
  const auto fields = listFields(c);
  EXPECT_GT(fields.size(), 50u);
  for (const auto& f : fields) EXPECT_FALSE(f.description.empty()) << f.key;
}

}  // namespace
}  // namespace quadsim::sim

namespace quadsim::sim {
namespace {

TEST(Config, PlannerSettings) {
  Config c;
  applyConfigText(c,
                  "planner:\n  horizon_s: 4\n  local:\n    max_attempts: 6\n"
                  "    frontend: {lambda: 2}\n"
                  "    optimizer: {solver: gradient_descent, d_safe_m: 0.1}\n",
                  "cfg.yaml");
  EXPECT_DOUBLE_EQ(c.planner.horizon_s, 4);
  EXPECT_EQ(c.planner.local.max_attempts, 6);
  EXPECT_DOUBLE_EQ(c.planner.local.frontend.lambda, 2);
  EXPECT_EQ(c.planner.local.optimizer.solver, planner::optimize::Solver::kGradientDescent);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.d_safe, 0.1);
  EXPECT_NE(errorOf("planner: {z_min_m: 2, z_max_m: 1}\n").find("need z_min_m < z_max_m"),
            std::string::npos);
  EXPECT_NE(errorOf("planner: {local: {frontend: {lambda: 5}}}\n").find("lambda <= lambda_max"),
            std::string::npos);
  EXPECT_NE(errorOf("planner: {local: {optimizer: {solver: newton}}}\n")
                .find("cfg.yaml:1:39: planner.local.optimizer.solver: must be one of"),
            std::string::npos)
      << errorOf("planner: {local: {optimizer: {solver: newton}}}\n");
  EXPECT_NE(setError("planner.local.max_attempts=0").find("must be in [1, 20]"), std::string::npos);
  // the settings that once had no key
  applyConfigText(c,
                  "loop: {replan_period_s: 0.2}\nplanner:\n  check_step_s: 0.05\n"
                  "  local:\n    search: {max_expansions: 1000}\n"
                  "    optimizer: {velocity_weight: 2, acceleration_weight: 3, elastic: 0.8, "
                  "guide_step_m: 0.01}\n",
                  "cfg.yaml");
  EXPECT_DOUBLE_EQ(c.loop.replan_period_s, 0.2);
  EXPECT_DOUBLE_EQ(c.planner.check_step_s, 0.05);
  EXPECT_EQ(c.planner.local.search.max_expansions, 1000);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.velocity_weight, 2);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.acceleration_weight, 3);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.elastic, 0.8);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.guide_step, 0.01);
  EXPECT_NE(setError("planner.local.optimizer.elastic=1").find("must be in [0.01, 0.99]"),
            std::string::npos)
      << setError("planner.local.optimizer.elastic=1");
  EXPECT_NE(setError("planner.local.search.max_expansions=0").find("must be in"),
            std::string::npos);
}

// the planner by name, and the baselines' own settings
TEST(Config, PlannerNameAndBaselineSettings) {
  Config c;
  applySet(c, "planner.name=ego");
  applySet(c, "planner.local.ego.dist0_m=0.3");
  applySet(c, "planner.local.esdf.lambda_distance=7");
  EXPECT_EQ(c.planner.name, "ego");
  EXPECT_DOUBLE_EQ(c.planner.local.ego.dist0, 0.3);
  EXPECT_DOUBLE_EQ(c.planner.local.esdf.lambda_distance, 7);
  const std::string unknown = setError("planner.name=nope");
  EXPECT_NE(unknown.find("must be one of: mjps, ego, eni, ei"), std::string::npos) << unknown;
  EXPECT_NE(setError("planner.local.esdf.dist0_m=0").find("must be in"), std::string::npos);
}

}  // namespace
}  // namespace quadsim::sim
