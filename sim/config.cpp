#include "sim/config.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <sstream>

#include "planner/search/mjps.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::sim {

void describeFields(LoopConfig& l, FieldList& f) {
  f.number("physics_rate_hz", l.physics_rate_hz, 100, 10000, "Hz, physics step rate");
  f.number("control_rate_hz", l.control_rate_hz, 10, 10000,
           "Hz, controller rate (divides the physics rate)");
  f.number("timeline_rate_hz", l.timeline_rate_hz, 1, 1000, "Hz, timeline.csv rows");
  f.number("replan_period_s", l.replan_period_s, 0.01, 5,
           "s between the autonomous mission's planner updates");
  f.number("clearance_rate_hz", l.clearance_rate_hz, 1, 1000, "Hz, FCL clearance samples");
  f.number("takeoff_altitude_m", l.takeoff_altitude_m, 0.3, 20, "m above the start");
  f.number("takeoff_speed_mps", l.takeoff_speed_mps, 0.1, 5, "m/s peak climb speed");
  f.number("land_speed_mps", l.land_speed_mps, 0.1, 3, "m/s peak descent speed");
  f.number("hover_time_s", l.hover_time_s, 0, 60, "s hover before and after the mission");
  f.number("landed_speed_mps", l.landed_speed_mps, 0.01, 1,
           "m/s, landed below this speed on the ground");
  f.number("extra_time_s", l.extra_time_s, 1, 3600, "s beyond the planned flight before a timeout");
  f.number("max_hold_s", l.max_hold_s, 0, 3600,
           "s held in one stop with no plan before the mission ends as no_plan (0: off)");
  f.number("bounds_margin_m", l.bounds_margin_m, 0, 5,
           "m the planner keeps the vehicle inside the world's bounds");
  f.group("safety", l.safety);
  f.choice("emergency_action", l.emergency_action, {"descend", "hover"}, "reaction in Emergency");
  f.number("disturbance_force_std_n", l.disturbance_force_std_n, 0, 20,
           "N, std of the seeded random force (0: off)");
  f.number("disturbance_time_constant_s", l.disturbance_time_constant_s, 0.01, 100,
           "s, correlation time of the random force");
}

void describeFields(ReferenceConfig& r, FieldList& f) {
  f.number("hover_duration_s", r.hover_duration_s, 0.1, 3600, "s, mission length of the hover");
  f.number("figure8_half_length_m", r.figure8_half_length_m, 0.2, 100,
           "m, half the extent along x");
  f.number("figure8_half_width_m", r.figure8_half_width_m, 0.1, 100, "m, parameter B");
  f.number("figure8_max_speed_mps", r.figure8_max_speed_mps, 0.05, 20, "m/s at the crossing point");
  f.integer("figure8_loops", r.figure8_loops, 1, 100, "loops flown");
  f.number("figure8_ramp_s", r.figure8_ramp_s, 0.1, 60, "s of speed-up and slow-down");
  f.number("waypoint_max_speed_mps", r.waypoint_max_speed_mps, 0.05, 20,
           "m/s, speed limit of waypoint missions and of the planner");
  f.number("waypoint_max_accel_mps2", r.waypoint_max_accel_mps2, 0.05, 50,
           "m/s², acceleration limit of waypoint missions and of the planner");
}

void describeFields(VideoConfig& v, FieldList& f) {
  f.integer("width", v.width, 64, 3840, "px, even");
  f.integer("height", v.height, 64, 2160, "px, even");
  f.number("fps", v.fps, 1, 240, "frames per second of simulated time");
  f.integer("crf", v.crf, 0, 51, "H.264 quality (lower is better)");
  f.flag("top_view", v.top_view, "top-view inset");
  f.number("top_view_hz", v.top_view_hz, 0, 1e3,
           "Hz, the top-view inset's redraw rate (0: every frame)");
  f.flag("draw_map", v.draw_map, "draw occupied voxels (perception on)");
  f.number("draw_map_radius_m", v.draw_map_radius_m, 0.5, 50,
           "m, voxels drawn within this distance");
  f.number("draw_map_min_z_m", v.draw_map_min_z_m, -10, 10,
           "m, voxels below are not drawn (ground)");
  f.number("guide_fade_s", v.guide_fade_s, 0, 1e6,
           "s, a guide path fades out over this long after its replan");
  f.flag("hud", v.hud, "time, speed, state and planner outcome in a corner");
  f.flag("see_through", v.see_through,
         "obstacles between the chase camera and the vehicle drawn translucent");
  f.flag("ground_texture", v.ground_texture,
         "the ground's checker texture (false: plain with grid lines, faster)");
  f.number("ground_grid_m", v.ground_grid_m, 0, 1e3,
           "m, grid line spacing on the plain ground (0: none)");
}

void describeFields(PerceptionConfig& p, FieldList& f) {
  f.flag("enabled", p.enabled, "depth camera and voxel map during flights");
  f.group("camera", p.camera);
  f.group("map", p.map);
}

void describeFields(VehicleConfig& v, FieldList& f) { f.group("envelope", v.envelope); }

void describeFields(Config& c, FieldList& f) {
  f.group("loop", c.loop);
  f.group("vehicle", c.vehicle);
  f.group("controller", c.controller);
  f.group("reference", c.reference);
  f.group("video", c.video);
  f.group("perception", c.perception);
  f.group("planner", c.planner);
  f.group("faults", c.faults);
}

namespace {

using worlds::YamlContext;

// keys that were renamed: the new key of `key`, or "" when it is not an old one
std::string renamedKey(const std::string& key) {
  static const std::vector<std::pair<std::string, std::string>> kExact = {
      {"planner.frontend.max_time_ms", "planner.local.search.max_time_ms"},
      {"planner.frontend.max_expansions", "planner.local.search.max_expansions"},
      {"planner.esdf.half_extent_m", "planner.esdf_half_extent_m"},
      {"perception.map.window_x_m", "perception.map.window_size_m (a list [x, y, z])"},
      {"perception.map.window_y_m", "perception.map.window_size_m (a list [x, y, z])"},
      {"perception.map.window_z_m", "perception.map.window_size_m (a list [x, y, z])"},
      {"vehicle.envelope_radius_m", "vehicle.envelope.radius_m"},
      {"vehicle.envelope_half_height_m", "vehicle.envelope.half_height_m"},
      {"vehicle.envelope_z_offset_m", "vehicle.envelope.z_offset_m"},
      {"planner.knot_span_s", "planner.local.knot_span_s"},
      {"planner.reference_speed", "planner.local.reference_speed"},
      {"planner.max_attempts", "planner.local.max_attempts"},
      {"planner.max_reallocations", "planner.local.max_reallocations"},
      {"planner.reallocation_tolerance_m", "planner.local.reallocation_tolerance_m"}};
  for (const auto& [from, to] : kExact)
    if (key == from) return to;
  for (const char* group : {"frontend", "optimizer", "ego", "esdf"}) {
    const std::string from = std::string("planner.") + group + ".";
    if (key.rfind(from, 0) == 0) return std::string("planner.local.") + key.substr(8);
  }
  return "";
}

[[noreturn]] void failUnknown(const YAML::Node& n, const YamlContext& c) {
  const std::string now = renamedKey(c.key);
  if (!now.empty()) c.fail(n, "unknown key: it is now " + now);
  c.fail(n, "unknown key (see `quadsim config` for the list)");
}

// reads `node` into the field `f`, checking its type and declared range
void readField(const Field& f, const YAML::Node& n, const YamlContext& c) {
  switch (f.kind) {
    case Field::Kind::kNumber:
      *f.number = worlds::readNumber(n, c, f.lo, f.hi);
      return;
    case Field::Kind::kVector3: {
      if (!n.IsSequence() || n.size() != 3) c.fail(n, "expected a list [x, y, z]");
      double v[3];
      for (size_t i = 0; i < 3; ++i) v[i] = worlds::readNumber(n[i], c.index(i), f.lo, f.hi);
      for (int i = 0; i < 3; ++i) f.number[i] = v[i];
      return;
    }
    case Field::Kind::kInteger:
      f.setInteger(worlds::readInt(n, c, static_cast<int>(f.lo), static_cast<int>(f.hi)));
      return;
    case Field::Kind::kFlag:
      *f.flag = worlds::readBool(n, c);
      return;
    case Field::Kind::kChoice: {
      const std::string s = worlds::readString(n, c);
      for (const std::string& o : f.options)
        if (o == s) return f.set_choice(s);
      std::string list;
      for (const std::string& o : f.options) list += (list.empty() ? "" : ", ") + o;
      c.fail(n, "must be one of: " + list + " (got '" + s + "')");
    }
  }
}

const Field* findField(const std::vector<Field>& fields, const std::string& key) {
  for (const Field& f : fields)
    if (f.key == key) return &f;
  return nullptr;
}

// walks a YAML map, calling `leaf` with the dotted key of every value that is not a map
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
  const std::vector<Field> all = fieldsOf(config);
  flatten(root, top, [&](const YAML::Node& n, const YamlContext& c) {
    const Field* f = findField(all, c.key);
    if (!f) failUnknown(n, c);
    readField(*f, n, c);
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
  const std::vector<Field> all = fieldsOf(config);
  const Field* f = findField(all, key);
  if (!f) {
    const std::string now = renamedKey(key);
    if (!now.empty()) throw InputError("--set " + key + ": unknown key: it is now " + now);
    throw InputError("--set " + key + ": unknown key (see `quadsim config` for the list)");
  }
  if (!node.IsScalar() && f->kind != Field::Kind::kVector3)
    throw InputError("--set " + key + ": expected a single value, got '" + value + "'");
  readField(*f, node, ctx);
  validate(config);
}

void validate(const Config& c) {
  // every field within its declared range (the readers check each as they read it; this also
  // covers a Config built in code)
  checkFields(c, "configuration");
  // the rules across fields; a component's own rules are its validate(), their messages
  // prefixed with the component's key
  const auto part = [](const std::string& key, const auto& check) {
    try {
      check();
    } catch (const InputError& e) {
      throw InputError(key + ": " + e.what());
    }
  };
  const double ratio = c.loop.physics_rate_hz / c.loop.control_rate_hz;
  if (ratio < 1 || std::abs(ratio - std::round(ratio)) > 1e-9)
    throw InputError("loop.control_rate_hz: must divide loop.physics_rate_hz (got " +
                     std::to_string(c.loop.control_rate_hz) + " and " +
                     std::to_string(c.loop.physics_rate_hz) + ")");
  if (c.perception.camera.min_range_m >= c.perception.camera.max_range_m)
    throw InputError("perception.camera: need min_range_m < max_range_m");
  if (c.video.width % 2 || c.video.height % 2)
    throw InputError("video.width/video.height: must be even for yuv420p");
  part("perception.map", [&] { planner::map::validate(mapParams(c.perception)); });
  part("planner", [&] { planner::manager::validate(c.planner); });
  part("planner.local.frontend", [&] { planner::search::validate(c.planner.local.frontend); });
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
  for (const Field& f : fieldsOf(config)) {
    Node* n = &root;
    std::stringstream path(f.key);
    for (std::string part; std::getline(path, part, '.');) n = &n->children[part];
    n->value = f.text();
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
  for (const Field& f : fieldsOf(config)) {
    std::string range = f.rangeText();
    if (f.kind == Field::Kind::kChoice)
      for (const std::string& o : f.options) range += (range.empty() ? "" : " | ") + o;
    out.push_back({f.key, f.text(), range, f.meaning});
  }
  return out;
}

}  // namespace quadsim::sim
