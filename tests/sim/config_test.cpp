#include "sim/config.hpp"

#include <gtest/gtest.h>

#include "worlds/yaml_util.hpp"

namespace quadsim::sim {
namespace {

std::string errorOf(const std::string& text) {
  Config c;
  try {
    applyConfigText(c, text, "cfg.yaml");
  } catch (const worlds::InputError& e) {
    return e.what();
  }
  return "";
}

std::string setError(const std::string& assignment) {
  Config c;
  try {
    applySet(c, assignment);
  } catch (const worlds::InputError& e) {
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
  EXPECT_THROW(applyConfigFile(c, "/nonexistent/config.yaml"), worlds::InputError);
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
                  "planner:\n  horizon_s: 4\n  max_attempts: 6\n  frontend: {lambda: 2}\n"
                  "  optimizer: {solver: gradient_descent, d_safe_m: 0.1}\n",
                  "cfg.yaml");
  EXPECT_DOUBLE_EQ(c.planner.horizon_s, 4);
  EXPECT_EQ(c.planner.local.max_attempts, 6);
  EXPECT_DOUBLE_EQ(c.planner.local.frontend.lambda, 2);
  EXPECT_EQ(c.planner.local.optimizer.solver, planner::optimize::Solver::kGradientDescent);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.d_safe, 0.1);
  EXPECT_NE(errorOf("planner: {z_min_m: 2, z_max_m: 1}\n").find("need z_min_m < z_max_m"),
            std::string::npos);
  EXPECT_NE(errorOf("planner: {frontend: {lambda: 5}}\n").find("lambda <= lambda_max"),
            std::string::npos);
  EXPECT_NE(errorOf("planner: {optimizer: {solver: newton}}\n")
                .find("cfg.yaml:1:31: planner.optimizer.solver: must be one of"),
            std::string::npos)
      << errorOf("planner: {optimizer: {solver: newton}}\n");
  EXPECT_NE(setError("planner.max_attempts=0").find("must be in [1, 20]"), std::string::npos);
  // the settings that once had no key
  applyConfigText(c,
                  "loop: {replan_period_s: 0.2}\nplanner:\n  check_step_s: 0.05\n"
                  "  frontend: {max_expansions: 1000}\n"
                  "  optimizer: {velocity_weight: 2, acceleration_weight: 3, elastic: 0.8, "
                  "guide_step_m: 0.01}\n",
                  "cfg.yaml");
  EXPECT_DOUBLE_EQ(c.loop.replan_period_s, 0.2);
  EXPECT_DOUBLE_EQ(c.planner.check_step_s, 0.05);
  EXPECT_EQ(c.planner.local.search.max_expansions, 1000);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.velocity_weight, 2);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.acceleration_weight, 3);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.elastic, 0.8);
  EXPECT_DOUBLE_EQ(c.planner.local.optimizer.guide_step, 0.01);
  EXPECT_NE(setError("planner.optimizer.elastic=1").find("must be in [0.01, 0.99]"),
            std::string::npos)
      << setError("planner.optimizer.elastic=1");
  EXPECT_NE(setError("planner.frontend.max_expansions=0").find("must be in"), std::string::npos);
}

// the planner by name, and the baselines' own settings
TEST(Config, PlannerNameAndBaselineSettings) {
  Config c;
  applySet(c, "planner.name=ego");
  applySet(c, "planner.ego.dist0_m=0.3");
  applySet(c, "planner.esdf.lambda_distance=7");
  EXPECT_EQ(c.planner.planner, "ego");
  EXPECT_DOUBLE_EQ(c.planner.local.ego.dist0, 0.3);
  EXPECT_DOUBLE_EQ(c.planner.local.esdf.lambda_distance, 7);
  const std::string unknown = setError("planner.name=nope");
  EXPECT_NE(unknown.find("must be one of: mjps, ego, eni, ei"), std::string::npos) << unknown;
  EXPECT_NE(setError("planner.esdf.dist0_m=0").find("must be in"), std::string::npos);
}

}  // namespace
}  // namespace quadsim::sim
