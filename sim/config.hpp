#pragma once
// Run configuration: one struct per component with documented defaults, filled from YAML
// (--config FILE) and --set key.path=value overrides, strictly (unknown keys, wrong types and
// out-of-range values are errors naming file, line and key). The keys, ranges and meanings are
// each component's describeFields() (common/fields.hpp): a key is the struct path to the member,
// with a unit suffix where the member's name has none (planner.local.knot_span_s is
// Config::planner.local.knot_span).

#include <cstdint>
#include <string>
#include <vector>

#include "common/fields.hpp"
#include "controllers/cascade.hpp"
#include "controllers/flight_state_machine.hpp"
#include "planner/manager/trajectory_manager.hpp"
#include "planner/map/voxel_map.hpp"
#include "sim/depth_camera.hpp"
#include "sim/faults.hpp"
#include "worlds/clearance.hpp"

namespace quadsim::sim {

/// Simulation loop and mission phases.
struct LoopConfig {
  double physics_rate_hz = 1000.0;  ///< Hz, physics step rate [100, 10000]
  double control_rate_hz = 500.0;   ///< Hz, cascade rate; must divide the physics rate
  double timeline_rate_hz = 50.0;   ///< Hz, rows of timeline.csv
  /// s between the autonomous mission's planner updates (each also follows every map update)
  double replan_period_s = 0.1;
  double clearance_rate_hz = 100.0;  ///< Hz, FCL clearance samples
  double takeoff_altitude_m = 1.2;   ///< m above the start position
  double takeoff_speed_mps = 0.8;    ///< m/s, peak climb speed
  double land_speed_mps = 0.5;       ///< m/s, peak descent speed
  double hover_time_s = 1.5;         ///< s, hover before and after the mission
  double landed_speed_mps = 0.1;     ///< m/s: on the ground and slower than this = landed
  double extra_time_s = 30.0;        ///< s beyond the planned flight before a timeout
  /// s: an autonomous mission held this long in one stop, with no plan found to go on, ends
  /// there as no_plan (0: it holds until the time limit)
  double max_hold_s = 20.0;
  /// m: the autonomous mission's planner keeps the vehicle's centre this far inside the world's
  /// bounds (the vehicle's radius), and a flight whose centre leaves the bounds fails
  double bounds_margin_m = 0.19;
  controllers::SafetyLimits safety;          ///< emergency triggers
  std::string emergency_action = "descend";  ///< "descend" (controlled descent) or "hover"
  double disturbance_force_std_n = 0.0;  ///< N, std of a seeded Ornstein-Uhlenbeck force (0: off)
  double disturbance_time_constant_s = 1.0;  ///< s, correlation time of that force
};

/// Reference trajectories for `quadsim fly --reference`.
struct ReferenceConfig {
  double hover_duration_s = 10.0;        ///< s, mission length of the hover reference
  double figure8_half_length_m = 3.0;    ///< m, half the figure-8's extent along x
  double figure8_half_width_m = 2.0;     ///< m, parameter B of x=A sin s, y=B sin s cos s
  double figure8_max_speed_mps = 2.0;    ///< m/s, speed at the crossing point
  int figure8_loops = 2;                 ///< loops flown
  double figure8_ramp_s = 3.0;           ///< s, smooth speed-up and slow-down at the ends
  double waypoint_max_speed_mps = 2.0;   ///< m/s, speed limit of the waypoint reference
  double waypoint_max_accel_mps2 = 3.0;  ///< m/s², acceleration limit of the waypoint reference
};

/// Video and rendering.
struct VideoConfig {
  int width = 1280;      ///< px, even, [64, 3840]
  int height = 720;      ///< px, even, [64, 2160]
  double fps = 30.0;     ///< frames per second of simulated time
  int crf = 23;          ///< H.264 constant rate factor [0, 51]: lower is better quality
  bool top_view = true;  ///< draw a top-view inset in the corner of the chase view
  /// Hz of simulated time, the top-view inset's redraws (pasted in between; 0: every frame)
  double top_view_hz = 15.0;
  bool draw_map = true;  ///< draw occupied voxels near the vehicle (when perception is on)
  double draw_map_radius_m = 8.0;  ///< m, voxels within this distance of the vehicle are drawn
  double draw_map_min_z_m = 0.15;  ///< m, voxels lower than this (the ground) are not drawn
  double guide_fade_s = 3.0;       ///< s, a guide path fades out over this long after its replan
  /// the time, speed, flight state and planner outcome in a corner (refreshed at 10 Hz)
  bool hud = true;
  /// obstacles between the chase camera and the vehicle drawn translucent
  bool see_through = true;
  /// the ground's checker texture (false: a plain ground with grid lines, far cheaper for
  /// llvmpipe to draw)
  bool ground_texture = false;
  /// m, spacing of the plain ground's grid lines in the chase view (0: none)
  double ground_grid_m = 1.0;
};

/// Perception: depth camera and voxel map. The map's ray ranges come from the camera.
struct PerceptionConfig {
  bool enabled = false;  ///< render depth and integrate the voxel map during flights
  DepthCameraConfig camera;
  planner::map::VoxelMapParams map;
};

/// The voxel map's parameters with the ray ranges taken from the camera.
planner::map::VoxelMapParams mapParams(const PerceptionConfig& perception);

/// The vehicle as the clearance measurement sees it (summary.json's clearances, collisions and
/// envelope touches, the start and goal checks): a cylinder round the body origin. Its
/// defaults fit models/quadrotor.xml; set them for another --model.
struct VehicleConfig {
  worlds::VehicleEnvelope envelope;
};

/// Everything a run is configured by.
struct Config {
  LoopConfig loop;
  VehicleConfig vehicle;
  controllers::CascadeParams controller;
  ReferenceConfig reference;
  VideoConfig video;
  PerceptionConfig perception;
  /// the autonomous mission's planner (velocity and acceleration limits: reference.waypoint_*)
  planner::manager::ManagerParams planner;
  FaultConfig faults;  ///< fault models, all off by default
};

/// Declare the configuration's fields (common/fields.hpp).
void describeFields(LoopConfig& l, FieldList& f);
void describeFields(ReferenceConfig& r, FieldList& f);
void describeFields(VideoConfig& v, FieldList& f);
void describeFields(PerceptionConfig& p, FieldList& f);
void describeFields(VehicleConfig& v, FieldList& f);
void describeFields(Config& c, FieldList& f);

/// One configurable field, for listing and documentation.
struct ConfigField {
  std::string key;          ///< dotted path, e.g. "controller.position_kp_xy"
  std::string value;        ///< current value as text
  std::string range;        ///< "[lo, hi]" for numbers, "a | b" for choices, "" for flags
  std::string description;  ///< unit and meaning
};

/// Applies a YAML config file onto `config`. Throws InputError.
void applyConfigFile(Config& config, const std::string& path);

/// Applies YAML text (used by applyConfigFile and tests); `file` names it in messages.
void applyConfigText(Config& config, const std::string& text, const std::string& file);

/// A default configuration with the YAML file `file` (none when empty) and then the `sets`
/// ("key.path=value") applied. Throws InputError.
Config loadConfig(const std::string& file, const std::vector<std::string>& sets);

/// Applies one "key.path=value" override. Throws InputError naming the key.
void applySet(Config& config, const std::string& assignment);

/// Every field against its declared range, then the rules across fields (rates that divide,
/// even video size, p_min < p_occupied < p_max, z_min < z_max, ...). Throws InputError.
void validate(const Config& config);

/// All fields with their current values.
std::vector<ConfigField> listFields(Config& config);

/// Every field as YAML that applyConfigText() reads back to the same configuration (numbers in
/// their shortest exact form): `quadsim config --yaml`, and the record of a sweep's config.
std::string configYaml(Config& config);

}  // namespace quadsim::sim
