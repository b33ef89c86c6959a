#include "sim/config.hpp"

#include <charconv>
#include <map>

#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "worlds/yaml_util.hpp"

namespace quadsim::sim {
namespace {

using worlds::InputError;
using worlds::YamlContext;
constexpr double kInf = std::numeric_limits<double>::infinity();

// a field: how to read it from a YAML scalar and how to print it
struct Field {
  std::string key;
  std::string description;
  std::function<void(const YAML::Node&, const YamlContext&)> read;
  std::function<std::string()> print;
};

Field number(std::string key, double* v, double lo, double hi, std::string desc) {
  return Field{
      std::move(key), std::move(desc),
      [=](const YAML::Node& n, const YamlContext& c) { *v = worlds::readNumber(n, c, lo, hi); },
      [=] {
        // the shortest text that reads back as the same number
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof(buf), *v);
        return std::string(buf, r.ptr);
      }};
}
Field integer(std::string key, int* v, int lo, int hi, std::string desc) {
  return Field{
      std::move(key), std::move(desc),
      [=](const YAML::Node& n, const YamlContext& c) { *v = worlds::readInt(n, c, lo, hi); },
      [=] { return std::to_string(*v); }};
}
Field boolean(std::string key, bool* v, std::string desc) {
  return Field{std::move(key), std::move(desc),
               [=](const YAML::Node& n, const YamlContext& c) { *v = worlds::readBool(n, c); },
               [=] { return std::string(*v ? "true" : "false"); }};
}
Field choice(std::string key, std::string* v, std::vector<std::string> options, std::string desc) {
  return Field{std::move(key), std::move(desc),
               [=](const YAML::Node& n, const YamlContext& c) {
                 const std::string s = worlds::readString(n, c);
                 for (const auto& o : options)
                   if (o == s) {
                     *v = s;
                     return;
                   }
                 std::string list;
                 for (const auto& o : options) list += (list.empty() ? "" : ", ") + o;
                 c.fail(n, "must be one of: " + list + " (got '" + s + "')");
               },
               [=] { return *v; }};
}

void addPid(std::vector<Field>& f, const std::string& k, controllers::PidGains* g,
            const std::string& unit) {
  f.push_back(number(k + ".kp", &g->kp, 0, 1e4, "proportional gain, " + unit));
  f.push_back(number(k + ".ki", &g->ki, 0, 1e4, "integral gain, " + unit + " per second"));
  f.push_back(number(k + ".kd", &g->kd, 0, 1e4, "derivative gain, " + unit + " times seconds"));
  f.push_back(number(k + ".integral_limit", &g->integral_limit, 0, 1e4,
                     "bound on the integral term's output (anti-windup)"));
  f.push_back(number(k + ".derivative_cutoff_hz", &g->derivative_cutoff_hz, 0.1, 1e4,
                     "Hz, low-pass cutoff of the derivative"));
}

std::vector<Field> fields(Config& c) {
  std::vector<Field> f;
  LoopConfig& l = c.loop;
  f.push_back(
      number("loop.physics_rate_hz", &l.physics_rate_hz, 100, 10000, "Hz, physics step rate"));
  f.push_back(number("loop.control_rate_hz", &l.control_rate_hz, 10, 10000,
                     "Hz, controller rate (divides the physics rate)"));
  f.push_back(
      number("loop.timeline_rate_hz", &l.timeline_rate_hz, 1, 1000, "Hz, timeline.csv rows"));
  f.push_back(number("loop.replan_period_s", &l.replan_period_s, 0.01, 5,
                     "s between the autonomous mission's planner updates"));
  f.push_back(
      number("loop.clearance_rate_hz", &l.clearance_rate_hz, 1, 1000, "Hz, FCL clearance samples"));
  f.push_back(
      number("loop.takeoff_altitude_m", &l.takeoff_altitude_m, 0.3, 20, "m above the start"));
  f.push_back(
      number("loop.takeoff_speed_mps", &l.takeoff_speed_mps, 0.1, 5, "m/s peak climb speed"));
  f.push_back(number("loop.land_speed_mps", &l.land_speed_mps, 0.1, 3, "m/s peak descent speed"));
  f.push_back(
      number("loop.hover_time_s", &l.hover_time_s, 0, 60, "s hover before and after the mission"));
  f.push_back(number("loop.landed_speed_mps", &l.landed_speed_mps, 0.01, 1,
                     "m/s, landed below this speed on the ground"));
  f.push_back(number("loop.extra_time_s", &l.extra_time_s, 1, 3600,
                     "s beyond the planned flight before a timeout"));
  f.push_back(
      number("loop.max_hold_s", &l.max_hold_s, 0, 3600,
             "s held in one stop with no plan before the mission ends as no_plan (0: off)"));
  f.push_back(number("loop.bounds_margin_m", &l.bounds_margin_m, 0, 5,
                     "m the planner keeps the vehicle inside the world's bounds"));
  f.push_back(number("loop.safety.max_tilt_deg", &l.safety.max_tilt_deg, 10, 90,
                     "deg, tilt that triggers Emergency"));
  f.push_back(number("loop.safety.max_tracking_error_m", &l.safety.max_tracking_error_m, 0.1, 100,
                     "m, tracking error that triggers Emergency"));
  f.push_back(choice("loop.emergency_action", &l.emergency_action, {"descend", "hover"},
                     "reaction in Emergency"));
  f.push_back(number("loop.disturbance_force_std_n", &l.disturbance_force_std_n, 0, 20,
                     "N, std of the seeded random force (0: off)"));
  f.push_back(number("loop.disturbance_time_constant_s", &l.disturbance_time_constant_s, 0.01, 100,
                     "s, correlation time of the random force"));

  controllers::CascadeParams& k = c.controller;
  f.push_back(number("controller.position_kp_xy", &k.position_kp_xy, 0, 100, "1/s"));
  f.push_back(number("controller.position_kp_z", &k.position_kp_z, 0, 100, "1/s"));
  f.push_back(number("controller.max_velocity_correction_xy", &k.max_velocity_correction_xy, 0.01,
                     50, "m/s"));
  f.push_back(number("controller.max_velocity_correction_z", &k.max_velocity_correction_z, 0.01, 50,
                     "m/s"));
  addPid(f, "controller.velocity_xy", &k.velocity_xy, "m/s² per m/s");
  addPid(f, "controller.velocity_z", &k.velocity_z, "m/s² per m/s");
  f.push_back(number("controller.max_tilt_deg", &k.max_tilt_deg, 1, 80, "deg, thrust tilt limit"));
  f.push_back(
      number("controller.min_thrust_fraction", &k.min_thrust_fraction, 0, 0.99, "of hover thrust"));
  f.push_back(
      number("controller.attitude_kp_roll_pitch", &k.attitude_kp_roll_pitch, 0, 200, "1/s"));
  f.push_back(number("controller.attitude_kp_yaw", &k.attitude_kp_yaw, 0, 200, "1/s"));
  f.push_back(number("controller.max_rate_roll_pitch", &k.max_rate_roll_pitch, 0.1, 50, "rad/s"));
  f.push_back(number("controller.max_rate_yaw", &k.max_rate_yaw, 0.1, 50, "rad/s"));
  addPid(f, "controller.rate_roll_pitch", &k.rate_roll_pitch, "rad/s² per rad/s");
  addPid(f, "controller.rate_yaw", &k.rate_yaw, "rad/s² per rad/s");
  f.push_back(boolean("controller.jerk_feedforward", &k.jerk_feedforward,
                      "body-rate feedforward from the reference jerk"));

  ReferenceConfig& r = c.reference;
  f.push_back(number("reference.hover_duration_s", &r.hover_duration_s, 0.1, 3600, "s"));
  f.push_back(number("reference.figure8_half_length_m", &r.figure8_half_length_m, 0.2, 100, "m"));
  f.push_back(number("reference.figure8_half_width_m", &r.figure8_half_width_m, 0.1, 100, "m"));
  f.push_back(number("reference.figure8_max_speed_mps", &r.figure8_max_speed_mps, 0.05, 20, "m/s"));
  f.push_back(integer("reference.figure8_loops", &r.figure8_loops, 1, 100, "loops"));
  f.push_back(number("reference.figure8_ramp_s", &r.figure8_ramp_s, 0.1, 60, "s"));
  f.push_back(
      number("reference.waypoint_max_speed_mps", &r.waypoint_max_speed_mps, 0.05, 20, "m/s"));
  f.push_back(
      number("reference.waypoint_max_accel_mps2", &r.waypoint_max_accel_mps2, 0.05, 50, "m/s²"));

  VideoConfig& v = c.video;
  f.push_back(integer("video.width", &v.width, 64, 3840, "px, even"));
  f.push_back(integer("video.height", &v.height, 64, 2160, "px, even"));
  f.push_back(number("video.fps", &v.fps, 1, 240, "frames per second of simulated time"));
  f.push_back(integer("video.crf", &v.crf, 0, 51, "H.264 quality (lower is better)"));
  f.push_back(boolean("video.top_view", &v.top_view, "top-view inset"));
  f.push_back(number("video.top_view_hz", &v.top_view_hz, 0, 1e3,
                     "Hz, the top-view inset's redraw rate (0: every frame)"));
  f.push_back(boolean("video.draw_map", &v.draw_map, "draw occupied voxels (perception on)"));
  f.push_back(number("video.draw_map_radius_m", &v.draw_map_radius_m, 0.5, 50,
                     "m, voxels drawn within this distance"));
  f.push_back(number("video.draw_map_min_z_m", &v.draw_map_min_z_m, -10, 10,
                     "m, voxels below are not drawn (ground)"));
  f.push_back(number("video.guide_fade_s", &v.guide_fade_s, 0, 1e6,
                     "s, a guide path fades out over this long after its replan"));
  f.push_back(boolean("video.hud", &v.hud, "time, speed, state and planner outcome in a corner"));
  f.push_back(boolean("video.see_through", &v.see_through,
                      "obstacles between the chase camera and the vehicle drawn translucent"));
  f.push_back(boolean("video.ground_texture", &v.ground_texture,
                      "the ground's checker texture (false: plain with grid lines, faster)"));
  f.push_back(number("video.ground_grid_m", &v.ground_grid_m, 0, 1e3,
                     "m, grid line spacing on the plain ground (0: none)"));

  PerceptionConfig& pc = c.perception;
  f.push_back(
      boolean("perception.enabled", &pc.enabled, "depth camera and voxel map during flights"));
  DepthCameraConfig& cam = pc.camera;
  f.push_back(integer("perception.camera.width", &cam.width, 16, 1920, "px"));
  f.push_back(integer("perception.camera.height", &cam.height, 16, 1080, "px"));
  f.push_back(
      number("perception.camera.fovy_deg", &cam.fovy_deg, 10, 150, "deg, vertical field of view"));
  f.push_back(number("perception.camera.rate_hz", &cam.rate_hz, 0.5, 120,
                     "Hz, frames per simulated second"));
  f.push_back(number("perception.camera.min_range_m", &cam.min_range_m, 0, 10,
                     "m, nearer depths discarded"));
  f.push_back(number("perception.camera.max_range_m", &cam.max_range_m, 0.5, 50,
                     "m, farther is no return"));
  f.push_back(number("perception.camera.mount_x_m", &cam.mount_x_m, -1, 1, "m, body frame"));
  f.push_back(number("perception.camera.mount_y_m", &cam.mount_y_m, -1, 1, "m, body frame"));
  f.push_back(number("perception.camera.mount_z_m", &cam.mount_z_m, -1, 1, "m, body frame"));
  f.push_back(number("perception.camera.mount_pitch_deg", &cam.mount_pitch_deg, -90, 90,
                     "deg, down positive"));
  f.push_back(integer("perception.camera.tessellation_slices", &cam.tessellation_slices, 3, 64,
                      "slices of rendered round shapes"));
  f.push_back(boolean("perception.camera.noise", &cam.noise, "stereo noise model"));
  f.push_back(
      number("perception.camera.noise_subpixel", &cam.noise_subpixel, 0, 2, "px, disparity error"));
  f.push_back(number("perception.camera.noise_baseline_m", &cam.noise_baseline_m, 0.001, 1,
                     "m, stereo baseline"));
  f.push_back(number("perception.camera.dropout", &cam.dropout, 0, 0.99,
                     "probability of a pixel without a measurement (the map skips it)"));
  f.push_back(number("perception.camera.frame_loss", &cam.frame_loss, 0, 1,
                     "probability that a whole depth frame is lost (fault model)"));
  f.push_back(number("perception.camera.quantization_m", &cam.quantization_m, 0, 0.5,
                     "m, depth step (0: none)"));
  planner::map::VoxelMapParams& m = pc.map;
  f.push_back(number("perception.map.resolution_m", &m.resolution, 0.01, 1, "m, voxel side"));
  f.push_back(number("perception.map.window_x_m", &m.window_size.x(), 1, 200,
                     "m, local window (rounded up to 2^n voxels)"));
  f.push_back(number("perception.map.window_y_m", &m.window_size.y(), 1, 200, "m"));
  f.push_back(number("perception.map.window_z_m", &m.window_size.z(), 1, 50, "m"));
  f.push_back(
      number("perception.map.p_hit", &m.p_hit, 0.501, 0.999, "probability update at a ray's end"));
  f.push_back(
      number("perception.map.p_miss", &m.p_miss, 0.001, 0.499, "probability update along a ray"));
  f.push_back(number("perception.map.p_min", &m.p_min, 0.001, 0.499, "lower clamp"));
  f.push_back(number("perception.map.p_max", &m.p_max, 0.501, 0.999, "upper clamp"));
  f.push_back(number("perception.map.p_occupied", &m.p_occupied, 0.5, 0.999,
                     "occupied above this probability"));
  f.push_back(
      integer("perception.map.pixel_stride", &m.pixel_stride, 1, 16, "integrate every n-th pixel"));
  f.push_back(integer("perception.map.threads", &m.threads, 1, 16,
                      "threads (bands of image rows) one frame is integrated on"));
  f.push_back(boolean("perception.map.early_termination", &m.early_termination,
                      "stop rays at voxels already cleared this frame"));
  f.push_back(boolean("perception.map.core_clearing", &m.core_clearing,
                      "clear occupied voxels only by rays through their core"));
  f.push_back(number("perception.map.inflation_radius_m", &m.inflation_radius, 0, 2,
                     "m, vehicle radius + margin"));
  f.push_back(number("perception.map.recenter_distance_m", &m.recenter_distance, 0, 20,
                     "m, window moves beyond this"));

  planner::manager::ManagerParams& mp = c.planner;
  std::vector<std::string> planner_names;
  for (const auto& info : planner::manager::registeredPlanners())
    planner_names.push_back(info.name);
  f.push_back(choice("planner.name", &mp.planner, planner_names,
                     "local planner of the autonomous mission (see `quadsim fly --planner`)"));
  f.push_back(number("planner.horizon_s", &mp.horizon_s, 0.5, 30,
                     "s of trajectory ahead checked against the map"));
  f.push_back(number("planner.check_step_s", &mp.check_step_s, 0.001, 1,
                     "s between the samples of a trajectory checked against the map"));
  f.push_back(
      number("planner.lead_s", &mp.lead_s, 0, 2, "s: a replaced part starts this far ahead"));
  f.push_back(number("planner.margin_before_s", &mp.margin_before_s, 0, 5,
                     "s of free trajectory kept before a collision"));
  f.push_back(number("planner.margin_after_s", &mp.margin_after_s, 0, 5,
                     "s of free trajectory required after it"));
  f.push_back(number("planner.emergency_time_s", &mp.emergency_time_s, 0, 10,
                     "s: brake when no plan exists and the collision is this close"));
  f.push_back(number("planner.box_margin_m", &mp.box_margin_m, 0.5, 20,
                     "m, local search grid beyond the colliding part (x, y)"));
  f.push_back(number("planner.vertical_margin_m", &mp.vertical_margin_m, 0.1, 20,
                     "m, local search grid above and below the colliding part"));
  f.push_back(number("planner.z_min_m", &mp.z_min, -1000, 1000, "m, lowest planned altitude"));
  f.push_back(number("planner.z_max_m", &mp.z_max, -1000, 1000, "m, highest planned altitude"));
  f.push_back(number("planner.unknown_near_m", &mp.unknown_near_m, 0, 20,
                     "m: unknown space nearer than this counts as blocked"));
  f.push_back(number("planner.unknown_clear_m", &mp.unknown_clear_m, 0, 20,
                     "m: ... but not nearer than this (outside the camera's view)"));
  f.push_back(number("planner.unknown_radius_m", &mp.unknown_radius_m, 0, 2,
                     "m: ... and so does space with unknown space this near (0: the point only)"));
  f.push_back(number("planner.start_clear_m", &mp.start_clear_m, 0, 2,
                     "m a vehicle inside the inflated map may move to leave it"));
  planner::manager::LocalPlannerParams& lp = mp.local;
  f.push_back(number("planner.knot_span_s", &lp.knot_span, 0.02, 2, "s, B-spline knot span t_s"));
  f.push_back(number("planner.reference_speed", &lp.reference_speed, 0.05, 1,
                     "fraction of the speed limit for initial guesses"));
  f.push_back(integer("planner.max_attempts", &lp.max_attempts, 1, 20,
                      "back-end attempts per plan (λ raised after each failure)"));
  f.push_back(integer("planner.max_reallocations", &lp.max_reallocations, 0, 20,
                      "time reallocations per attempt"));
  f.push_back(number("planner.reallocation_tolerance_m", &lp.reallocation_tolerance, 0, 1,
                     "m a reallocation may move the trajectory without a re-optimization"));
  f.push_back(number("planner.frontend.lambda", &lp.frontend.lambda, 0, 100,
                     "initial density weight λ of eq. 10"));
  f.push_back(number("planner.frontend.lambda_heur", &lp.frontend.lambda_heur, 0.1, 100,
                     "λ_Heur of eq. 10"));
  f.push_back(number("planner.frontend.lambda_heur_feedback", &lp.frontend.lambda_heur_feedback,
                     0.1, 100, "λ_Heur after back-end feedback (at least lambda_heur)"));
  f.push_back(number("planner.frontend.lambda_max", &lp.frontend.lambda_max, 0, 100,
                     "feedback never raises λ above this"));
  f.push_back(number("planner.frontend.lambda_step", &lp.frontend.lambda_step, 0.01, 100,
                     "feedback raises λ by this"));
  f.push_back(integer("planner.frontend.density_half_size", &lp.frontend.density_half_size, 1, 10,
                      "voxels: region R of eq. 9 is a (2h+1)^3 cube"));
  f.push_back(integer("planner.frontend.lattice", &lp.frontend.lattice, 2, 64,
                      "jump-point lattice period bounding JPS runs (a power of two)"));
  f.push_back(number("planner.frontend.max_time_ms", &lp.search.max_time_ms, 0, 1e5,
                     "ms, search time budget (0: none)"));
  long* max_expansions = &lp.search.max_expansions;
  f.push_back(Field{"planner.frontend.max_expansions", "nodes a search expands at most",
                    [max_expansions](const YAML::Node& n, const YamlContext& ctx) {
                      *max_expansions = worlds::readInt(n, ctx, 1, 2'000'000'000);
                    },
                    [max_expansions] { return std::to_string(*max_expansions); }});
  planner::optimize::OptimizerParams& op = lp.optimizer;
  f.push_back(number("planner.optimizer.lambda_smoothness", &op.lambda_smoothness, 0, 1e9,
                     "λ1 of eq. 13 (jerk)"));
  f.push_back(number("planner.optimizer.lambda_collision", &op.lambda_collision, 1e-6, 1e12,
                     "λ2 of eq. 13 (collision)"));
  f.push_back(number("planner.optimizer.lambda_feasibility", &op.lambda_feasibility, 0, 1e12,
                     "λ3 of eq. 13 (velocity, acceleration)"));
  f.push_back(number("planner.optimizer.d_safe_m", &op.d_safe, 0, 2,
                     "m kept beyond the inflated obstacles, eq. 16"));
  f.push_back(number("planner.optimizer.velocity_weight", &op.velocity_weight, 0, 1e6,
                     "ϖ_v of eq. 18: the velocity share of the feasibility term"));
  f.push_back(number("planner.optimizer.acceleration_weight", &op.acceleration_weight, 0, 1e6,
                     "ϖ_a of eq. 18: the acceleration share of the feasibility term"));
  f.push_back(number("planner.optimizer.elastic", &op.elastic, 0.01, 0.99,
                     "λ of eq. 20: the feasibility penalty starts at this share of the limit"));
  f.push_back(number("planner.optimizer.guide_step_m", &op.guide_step, 1e-4, 1,
                     "m, step of the walk from a control point to its guide point"));
  f.push_back(Field{"planner.optimizer.solver", "lbfgs or gradient_descent",
                    [&op](const YAML::Node& n, const YamlContext& ctx) {
                      const std::string v = worlds::readString(n, ctx);
                      if (v == "lbfgs")
                        op.solver = planner::optimize::Solver::kLbfgs;
                      else if (v == "gradient_descent")
                        op.solver = planner::optimize::Solver::kGradientDescent;
                      else
                        ctx.fail(n, "must be one of: lbfgs, gradient_descent (got '" + v + "')");
                    },
                    [&op] {
                      return std::string(op.solver == planner::optimize::Solver::kLbfgs
                                             ? "lbfgs"
                                             : "gradient_descent");
                    }});
  f.push_back(integer("planner.optimizer.max_iterations", &op.max_iterations, 1, 100000,
                      "iterations per round"));
  f.push_back(number("planner.optimizer.gradient_tolerance", &op.gradient_tolerance, 1e-12, 1e6,
                     "a round stops when |grad J| (max norm) is below this"));
  f.push_back(number("planner.optimizer.objective_tolerance", &op.objective_tolerance, 0, 0.5,
                     "a round stops when J fell by less than this fraction over 3 iterations "
                     "(0: off)"));
  f.push_back(integer("planner.optimizer.lbfgs_memory", &op.lbfgs_memory, 1, 100,
                      "L-BFGS corrections kept (m)"));
  f.push_back(integer("planner.optimizer.max_rounds", &op.max_rounds, 1, 100,
                      "rounds (new collisions get guide pairs)"));
  f.push_back(number("planner.optimizer.collision_escalation", &op.collision_escalation, 1, 1e6,
                     "factor on λ2 when a round ends in a collision no new pair addresses"));
  f.push_back(integer("planner.optimizer.max_escalations", &op.max_escalations, 0, 10,
                      "times λ2 may be raised per optimization"));
  // the baselines (planner.name: ego, eni, ei)
  planner::optimize::EgoParams& ego = lp.ego;
  f.push_back(number("planner.ego.lambda_smoothness", &ego.lambda_smoothness, 0, 1e9,
                     "ego: weight of the raw-jerk smoothness"));
  f.push_back(number("planner.ego.lambda_collision", &ego.lambda_collision, 1e-9, 1e9,
                     "ego: weight of the clearance penalty (doubled per restart)"));
  f.push_back(number("planner.ego.lambda_feasibility", &ego.lambda_feasibility, 0, 1e9,
                     "ego: weight of the feasibility penalty"));
  f.push_back(number("planner.ego.dist0_m", &ego.dist0, 1e-3, 2,
                     "ego: m of clearance beyond the inflated map"));
  f.push_back(integer("planner.ego.max_restarts", &ego.max_restarts, 0, 20,
                      "ego: restarts with the collision weight doubled"));
  f.push_back(integer("planner.ego.max_rebounds", &ego.max_rebounds, 0, 200,
                      "ego: solves again after new collisions"));
  f.push_back(integer("planner.ego.max_iterations", &ego.max_iterations, 1, 100000,
                      "ego: L-BFGS iterations per solve"));
  planner::optimize::EsdfOptimizerParams& esdf = lp.esdf;
  f.push_back(number("planner.esdf.half_extent_m", &mp.esdf_half_extent_m, 1, 50,
                     "m, eni/ei: the distance field rebuilt after each map update spans the "
                     "vehicle's position ± this horizontally"));
  f.push_back(number("planner.esdf.lambda_smoothness", &esdf.lambda_smoothness, 0, 1e9,
                     "eni/ei: weight of the raw-jerk smoothness"));
  f.push_back(number("planner.esdf.lambda_distance", &esdf.lambda_distance, 1e-9, 1e9,
                     "eni/ei: weight of the ESDF distance penalty (doubled per restart)"));
  f.push_back(number("planner.esdf.lambda_feasibility", &esdf.lambda_feasibility, 0, 1e9,
                     "eni/ei: weight of the feasibility penalty"));
  f.push_back(number("planner.esdf.dist0_m", &esdf.dist0, 1e-3, 2,
                     "eni/ei: m of clearance beyond the inflated map"));
  f.push_back(integer("planner.esdf.max_restarts", &esdf.max_restarts, 0, 20,
                      "eni/ei: restarts with the distance weight doubled"));
  f.push_back(integer("planner.esdf.max_iterations", &esdf.max_iterations, 1, 100000,
                      "eni/ei: L-BFGS iterations per solve"));
  worlds::VehicleEnvelope& ve = c.vehicle.envelope;
  f.push_back(number("vehicle.envelope_radius_m", &ve.radius, 0.01, 5,
                     "m, the clearance envelope's radius (rotor tips)"));
  f.push_back(number("vehicle.envelope_half_height_m", &ve.half_height, 0.005, 5,
                     "m, half the envelope's height (leg tips to propeller tops)"));
  f.push_back(number("vehicle.envelope_z_offset_m", &ve.z_offset, -5, 5,
                     "m, the envelope's centre along body z from the body origin"));

  FaultConfig& fc = c.faults;
  EstimateFaults& est = fc.estimate;
  f.push_back(number("faults.estimate.position_noise_m", &est.position_noise_m, 0, 10,
                     "m, std per axis of the position estimate's error (fault model)"));
  f.push_back(number("faults.estimate.velocity_noise_mps", &est.velocity_noise_mps, 0, 10,
                     "m/s, std per axis of the velocity estimate's error"));
  f.push_back(number("faults.estimate.attitude_noise_deg", &est.attitude_noise_deg, 0, 30,
                     "deg, std per axis of the attitude estimate's error"));
  f.push_back(number("faults.estimate.gyro_noise_dps", &est.gyro_noise_dps, 0, 100,
                     "deg/s, std per axis of the body rates' error"));
  f.push_back(number("faults.estimate.noise_time_constant_s", &est.noise_time_constant_s, 0, 100,
                     "s, correlation time of those errors (0: white)"));
  f.push_back(number("faults.estimate.position_bias_m", &est.position_bias_m, 0, 10,
                     "m, std of a constant position bias per axis, drawn per flight"));
  f.push_back(number("faults.estimate.velocity_bias_mps", &est.velocity_bias_mps, 0, 10,
                     "m/s, std of a constant velocity bias per axis"));
  f.push_back(number("faults.estimate.attitude_bias_deg", &est.attitude_bias_deg, 0, 30,
                     "deg, std of a constant attitude bias per axis"));
  f.push_back(number("faults.estimate.gyro_bias_dps", &est.gyro_bias_dps, 0, 100,
                     "deg/s, std of a constant gyro bias per axis"));
  f.push_back(number("faults.odometry.drift_per_m", &est.drift_per_m, 0, 1,
                     "position drift per metre flown (0.01: 1 %), slowly wandering direction"));
  f.push_back(number("faults.odometry.jump_rate_hz", &est.jump_rate_hz, 0, 10,
                     "1/s, rate of odometry jumps (Poisson)"));
  f.push_back(number("faults.odometry.jump_m", &est.jump_m, 0, 10, "m, size of each jump"));
  f.push_back(number("faults.camera.latency_s", &fc.camera_latency_s, 0, 1,
                     "s from a depth frame's capture to its integration into the map"));
  f.push_back(number("faults.planner.latency_s", &fc.planner_latency_s, 0, 2,
                     "s from a planner update to its plan taking effect (planner busy meanwhile)"));
  f.push_back(boolean("faults.planner.measured_latency", &fc.planner_measured_latency,
                      "add each update's measured wall time (not repeatable)"));
  f.push_back(integer("faults.motor.index", &fc.motor_index, 0, 3, "rotor that degrades, 0-based"));
  f.push_back(number("faults.motor.thrust_factor", &fc.motor_thrust_factor, 0, 1,
                     "its share of the commanded thrust once degraded (1: off)"));
  f.push_back(
      number("faults.motor.at_s", &fc.motor_at_s, 0, 1e5, "s of sim time at which it degrades"));
  f.push_back(number("faults.wind.speed_mps", &fc.wind_speed_mps, 0, 20, "m/s, steady wind"));
  f.push_back(number("faults.wind.direction_deg", &fc.wind_direction_deg, -360, 360,
                     "deg, where the wind blows to, from +x towards +y"));
  f.push_back(number("faults.wind.drag_n_per_mps", &fc.wind_drag_n_per_mps, 0, 10,
                     "N per m/s, linear drag: the wind's force is this times its speed"));
  return f;
}

// walks a YAML map, calling `leaf` with the dotted key of every scalar
void flatten(const YAML::Node& node, const YamlContext& ctx,
             const std::function<void(const YAML::Node&, const YamlContext&)>& leaf) {
  if (node.IsMap()) {
    for (const auto& kv : node) flatten(kv.second, ctx.child(kv.first.as<std::string>()), leaf);
  } else {
    leaf(node, ctx);
  }
}

}  // namespace

planner::map::VoxelMapParams mapParams(const PerceptionConfig& perception) {
  planner::map::VoxelMapParams p = perception.map;
  p.min_range = perception.camera.min_range_m;
  p.max_range = perception.camera.max_range_m;
  return p;
}

void applyConfigText(Config& config, const std::string& text, const std::string& file) {
  const YAML::Node root = worlds::parseYaml(text, file);
  if (!root.IsDefined() || root.IsNull()) return;  // an empty config changes nothing
  const YamlContext top{file, ""};
  if (!root.IsMap()) top.fail(root, "expected a map of settings");
  std::vector<Field> all = fields(config);
  flatten(root, top, [&](const YAML::Node& n, const YamlContext& c) {
    for (Field& f : all)
      if (f.key == c.key) return f.read(n, c);
    c.fail(n, "unknown key (see `quadsim config` for the list)");
  });
  validate(config);
}

void applyConfigFile(Config& config, const std::string& path) {
  applyConfigText(config, worlds::readFile(path), path);
}

void applySet(Config& config, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + assignment + ": expected key.path=value");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  const YamlContext ctx{"--set", key};
  YAML::Node node;
  try {
    node = YAML::Load(value);
  } catch (const YAML::Exception&) {
    throw InputError("--set " + key + ": cannot parse value '" + value + "'");
  }
  if (!node.IsScalar())
    throw InputError("--set " + key + ": expected a single value, got '" + value + "'");
  for (Field& f : fields(config)) {
    if (f.key == key) {
      f.read(node, ctx);
      validate(config);
      return;
    }
  }
  throw InputError("--set " + key + ": unknown key (see `quadsim config` for the list)");
}

void validate(const Config& c) {
  const double ratio = c.loop.physics_rate_hz / c.loop.control_rate_hz;
  if (ratio < 1 || std::abs(ratio - std::round(ratio)) > 1e-9)
    throw InputError("loop.control_rate_hz: must divide loop.physics_rate_hz (got " +
                     std::to_string(c.loop.control_rate_hz) + " and " +
                     std::to_string(c.loop.physics_rate_hz) + ")");
  if (!(c.perception.map.p_min < c.perception.map.p_occupied &&
        c.perception.map.p_occupied < c.perception.map.p_max))
    throw InputError("perception.map: need p_min < p_occupied < p_max");
  if (c.perception.camera.min_range_m >= c.perception.camera.max_range_m)
    throw InputError("perception.camera: need min_range_m < max_range_m");
  if (c.video.width % 2 || c.video.height % 2)
    throw InputError("video.width/video.height: must be even for yuv420p");
  try {
    controllers::validate(c.controller);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (!(c.planner.z_max > c.planner.z_min)) throw InputError("planner: need z_min_m < z_max_m");
  if (!(c.planner.local.frontend.lambda <= c.planner.local.frontend.lambda_max))
    throw InputError("planner.frontend: need lambda <= lambda_max");
  try {
    planner::map::validate(mapParams(c.perception));
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("perception.map: ") + e.what());
  }
  try {
    planner::manager::TrajectoryManager check(c.planner);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("planner: ") + e.what());
  }
}

Config loadConfig(const std::string& file, const std::vector<std::string>& sets) {
  Config config;
  if (!file.empty()) applyConfigFile(config, file);
  for (const std::string& s : sets) applySet(config, s);
  return config;
}

std::string configYaml(Config& config) {
  // the dotted keys as nested maps, each value as listFields() prints it (numbers exactly)
  struct Node {
    std::string value;
    std::map<std::string, Node> children;
  };
  Node root;
  for (const Field& f : fields(config)) {
    Node* n = &root;
    std::stringstream path(f.key);
    for (std::string part; std::getline(path, part, '.');) n = &n->children[part];
    n->value = f.print();
  }
  std::ostringstream out;
  out << "# quadsim configuration: every key (quadsim config --yaml); load with --config\n";
  const std::function<void(const Node&, int)> emit = [&](const Node& n, int depth) {
    for (const auto& [name, child] : n.children) {
      out << std::string(2 * depth, ' ') << name << ":";
      if (child.children.empty()) {
        out << " " << child.value << "\n";
      } else {
        out << "\n";
        emit(child, depth + 1);
      }
    }
  };
  emit(root, 0);
  return out.str();
}

std::vector<ConfigField> listFields(Config& config) {
  std::vector<ConfigField> out;
  for (const Field& f : fields(config)) out.push_back({f.key, f.print(), f.description});
  return out;
}

}  // namespace quadsim::sim
