#include "worlds/loader.hpp"

#include <iomanip>
#include <limits>
#include <sstream>

namespace quadsim::worlds {
namespace {

constexpr double kTiny = 1e-9;
constexpr double kSize = kMaxWorldCoordinate;  // largest size or distance

// a point of the world: every coordinate within ±kMaxWorldCoordinate
Eigen::Vector3d readPoint(const YAML::Node& n, const YamlContext& c) {
  const Eigen::Vector3d v = readVector3(n, c);
  for (int i = 0; i < 3; ++i)
    readNumber(n[i], c.index(i), -kMaxWorldCoordinate, kMaxWorldCoordinate);
  return v;
}
Eigen::Vector2d readPoint2(const YAML::Node& n, const YamlContext& c) {
  const Eigen::Vector2d v = readVector2(n, c);
  for (int i = 0; i < 2; ++i)
    readNumber(n[i], c.index(i), -kMaxWorldCoordinate, kMaxWorldCoordinate);
  return v;
}
double readCoordinate(const YAML::Node& n, const YamlContext& c) {
  return readNumber(n, c, -kMaxWorldCoordinate, kMaxWorldCoordinate);
}
double readYaw(const YAML::Node& n, const YamlContext& c) {
  return readNumber(n, c, -kMaxYawDeg, kMaxYawDeg);
}
double readSize(const YAML::Node& n, const YamlContext& c) {
  return readNumber(n, c, kTiny, kSize);
}

void forEachItem(const YAML::Node& list, const YamlContext& ctx, auto&& read) {
  if (!list.IsSequence()) ctx.fail(list, "expected a list");
  for (size_t i = 0; i < list.size(); ++i) read(list[i], ctx.index(i));
}

Box readBox(const YAML::Node& n, const YamlContext& c) {
  requireMap(n, c, {"center", "size", "yaw_deg"});
  Box b;
  if (!n["center"]) c.fail(n, "missing key 'center'");
  if (!n["size"]) c.fail(n, "missing key 'size'");
  b.center = readPoint(n["center"], c.child("center"));
  b.size = readVector3(n["size"], c.child("size"));
  if (b.size.minCoeff() <= 0) c.child("size").fail(n["size"], "every extent must be > 0");
  for (int i = 0; i < 3; ++i) readSize(n["size"][i], c.child("size").index(i));
  if (n["yaw_deg"]) b.yaw_deg = readYaw(n["yaw_deg"], c.child("yaw_deg"));
  return b;
}

Cylinder readCylinder(const YAML::Node& n, const YamlContext& c) {
  requireMap(n, c, {"center", "radius", "z_min", "z_max"});
  Cylinder y;
  if (!n["center"]) c.fail(n, "missing key 'center'");
  if (!n["radius"]) c.fail(n, "missing key 'radius'");
  y.center = readPoint2(n["center"], c.child("center"));
  y.radius = readSize(n["radius"], c.child("radius"));
  if (n["z_min"]) y.z_min = readCoordinate(n["z_min"], c.child("z_min"));
  if (n["z_max"]) y.z_max = readCoordinate(n["z_max"], c.child("z_max"));
  if (y.z_max <= y.z_min) c.child("z_max").fail(n["z_max"] ? n["z_max"] : n, "must be > z_min");
  return y;
}

Sphere readSphere(const YAML::Node& n, const YamlContext& c) {
  requireMap(n, c, {"center", "radius"});
  if (!n["center"]) c.fail(n, "missing key 'center'");
  if (!n["radius"]) c.fail(n, "missing key 'radius'");
  return Sphere{readPoint(n["center"], c.child("center")),
                readSize(n["radius"], c.child("radius"))};
}

Ring readRing(const YAML::Node& n, const YamlContext& c) {
  requireMap(n, c, {"center", "radius", "thickness", "yaw_deg", "segments"});
  Ring r;
  if (!n["center"]) c.fail(n, "missing key 'center'");
  r.center = readPoint(n["center"], c.child("center"));
  if (n["radius"]) r.radius = readSize(n["radius"], c.child("radius"));
  if (n["thickness"]) r.thickness = readSize(n["thickness"], c.child("thickness"));
  if (n["yaw_deg"]) r.yaw_deg = readYaw(n["yaw_deg"], c.child("yaw_deg"));
  if (n["segments"]) r.segments = readInt(n["segments"], c.child("segments"), 6, 128);
  if (r.thickness >= r.radius) c.child("thickness").fail(n, "must be smaller than radius");
  return r;
}

Gate readGate(const YAML::Node& n, const YamlContext& c) {
  requireMap(n, c, {"center", "width", "height", "bar", "yaw_deg"});
  Gate g;
  if (!n["center"]) c.fail(n, "missing key 'center'");
  g.center = readPoint(n["center"], c.child("center"));
  if (n["width"]) g.width = readSize(n["width"], c.child("width"));
  if (n["height"]) g.height = readSize(n["height"], c.child("height"));
  if (n["bar"]) g.bar = readSize(n["bar"], c.child("bar"));
  if (n["yaw_deg"]) g.yaw_deg = readYaw(n["yaw_deg"], c.child("yaw_deg"));
  return g;
}

Wall readWall(const YAML::Node& n, const YamlContext& c) {
  requireMap(n, c, {"from", "to", "height", "thickness", "z_min"});
  Wall w;
  if (!n["from"]) c.fail(n, "missing key 'from'");
  if (!n["to"]) c.fail(n, "missing key 'to'");
  w.from = readPoint2(n["from"], c.child("from"));
  w.to = readPoint2(n["to"], c.child("to"));
  if ((w.to - w.from).norm() < kTiny) c.child("to").fail(n["to"], "must differ from 'from'");
  if (n["height"]) w.height = readSize(n["height"], c.child("height"));
  if (n["thickness"]) w.thickness = readSize(n["thickness"], c.child("thickness"));
  if (n["z_min"]) w.z_min = readCoordinate(n["z_min"], c.child("z_min"));
  return w;
}

bool inside(const Eigen::Vector3d& p, const World& w) {
  return (p.array() >= w.bounds_min.array()).all() && (p.array() <= w.bounds_max.array()).all();
}

}  // namespace

World parseWorld(const std::string& text, const std::string& file) {
  const YAML::Node root = parseYaml(text, file);
  const YamlContext top{file, ""};
  if (!root.IsDefined() || root.IsNull()) top.fail(root, "the file is empty");
  requireMap(root, top,
             {"name", "ground", "bounds", "start", "goal", "waypoints", "time_limit_s", "boxes",
              "cylinders", "spheres", "rings", "gates", "walls"});
  World w;
  if (root["name"]) w.name = readString(root["name"], top.child("name"));
  if (root["ground"]) w.ground = readBool(root["ground"], top.child("ground"));
  if (root["time_limit_s"])
    w.time_limit_s = readNumber(root["time_limit_s"], top.child("time_limit_s"), 1.0, 3600.0);

  // bounds
  if (const YAML::Node b = root["bounds"]) {
    const YamlContext c = top.child("bounds");
    requireMap(b, c, {"min", "max"});
    if (!b["min"] || !b["max"]) c.fail(b, "needs both 'min' and 'max'");
    w.bounds_min = readPoint(b["min"], c.child("min"));
    w.bounds_max = readPoint(b["max"], c.child("max"));
    if ((w.bounds_max.array() <= w.bounds_min.array()).any())
      c.child("max").fail(b["max"], "every component must exceed 'min'");
  }

  // start pose and mission
  // the 1-based line of a part, for messages about it after loading
  const auto mark = [&w](const std::string& key, const YAML::Node& n) {
    w.source_lines[key] = n.Mark().line + 1;
  };
  const auto item = [](const char* list, size_t i) {
    return std::string(list) + "[" + std::to_string(i) + "]";
  };
  if (const YAML::Node s = root["start"]) {
    const YamlContext c = top.child("start");
    mark("start", s);
    requireMap(s, c, {"position", "yaw_deg"});
    if (!s["position"]) c.fail(s, "missing key 'position'");
    w.start_position = readPoint(s["position"], c.child("position"));
    if (s["yaw_deg"]) w.start_yaw_deg = readYaw(s["yaw_deg"], c.child("yaw_deg"));
    if (!inside(w.start_position, w))
      c.child("position").fail(s["position"], "start lies outside the world bounds");
    if (w.ground && w.start_position.z() < 0)
      c.child("position").fail(s["position"], "start lies below the ground (z < 0)");
  }
  if (const YAML::Node g = root["goal"]) {
    w.goal = readPoint(g, top.child("goal"));
    mark("goal", g);
    if (!inside(*w.goal, w)) top.child("goal").fail(g, "goal lies outside the world bounds");
  }
  if (const YAML::Node list = root["waypoints"]) {
    if (list.IsSequence() && list.size() > kMaxWaypoints)
      top.child("waypoints")
          .fail(list, "at most " + std::to_string(kMaxWaypoints) + " waypoints, got " +
                          std::to_string(list.size()));
    forEachItem(list, top.child("waypoints"), [&](const YAML::Node& n, const YamlContext& c) {
      mark(item("waypoints", w.waypoints.size()), n);
      w.waypoints.push_back(readPoint(n, c));
      if (!inside(w.waypoints.back(), w)) c.fail(n, "waypoint lies outside the world bounds");
    });
  }

  // obstacles: at most kMaxPrimitives primitives (a ring is one per segment, a gate four), counted
  // before any is read
  size_t count = 0;
  for (const char* key : {"boxes", "cylinders", "spheres", "walls"})
    if (root[key] && root[key].IsSequence()) count += root[key].size();
  if (root["gates"] && root["gates"].IsSequence()) count += 4 * root["gates"].size();
  if (root["rings"] && root["rings"].IsSequence()) count += 16 * root["rings"].size();
  if (count > kMaxPrimitives)
    top.fail(root, "too many obstacles: about " + std::to_string(count) + " primitives, at most " +
                       std::to_string(kMaxPrimitives));
  if (root["boxes"])
    forEachItem(root["boxes"], top.child("boxes"), [&](const YAML::Node& n, const YamlContext& c) {
      mark(item("boxes", w.boxes.size()), n);
      w.boxes.push_back(readBox(n, c));
    });
  if (root["cylinders"])
    forEachItem(root["cylinders"], top.child("cylinders"),
                [&](const YAML::Node& n, const YamlContext& c) {
                  mark(item("cylinders", w.cylinders.size()), n);
                  w.cylinders.push_back(readCylinder(n, c));
                });
  if (root["spheres"])
    forEachItem(root["spheres"], top.child("spheres"),
                [&](const YAML::Node& n, const YamlContext& c) {
                  mark(item("spheres", w.spheres.size()), n);
                  w.spheres.push_back(readSphere(n, c));
                });
  if (root["rings"])
    forEachItem(root["rings"], top.child("rings"), [&](const YAML::Node& n, const YamlContext& c) {
      mark(item("rings", w.rings.size()), n);
      w.rings.push_back(readRing(n, c));
    });
  if (root["gates"])
    forEachItem(root["gates"], top.child("gates"), [&](const YAML::Node& n, const YamlContext& c) {
      mark(item("gates", w.gates.size()), n);
      w.gates.push_back(readGate(n, c));
    });
  if (root["walls"])
    forEachItem(root["walls"], top.child("walls"), [&](const YAML::Node& n, const YamlContext& c) {
      mark(item("walls", w.walls.size()), n);
      w.walls.push_back(readWall(n, c));
    });
  if (const size_t n = primitives(w).size(); n > kMaxPrimitives)
    top.fail(root, "too many obstacles: " + std::to_string(n) + " primitives, at most " +
                       std::to_string(kMaxPrimitives));
  return w;
}

World loadWorld(const std::string& path) { return parseWorld(readFile(path), path); }

namespace {
std::string vec(const auto& v) {
  std::ostringstream s;
  s << std::setprecision(17) << "[";
  for (int i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}
}  // namespace

std::string toYaml(const World& w) {
  std::ostringstream s;
  s << std::setprecision(17);
  s << "name: \"" << w.name << "\"\n";
  s << "ground: " << (w.ground ? "true" : "false") << "\n";
  s << "time_limit_s: " << w.time_limit_s << "\n";
  s << "bounds: {min: " << vec(w.bounds_min) << ", max: " << vec(w.bounds_max) << "}\n";
  s << "start: {position: " << vec(w.start_position) << ", yaw_deg: " << w.start_yaw_deg << "}\n";
  if (w.goal) s << "goal: " << vec(*w.goal) << "\n";
  if (!w.waypoints.empty()) {
    s << "waypoints:\n";
    for (const auto& p : w.waypoints) s << "  - " << vec(p) << "\n";
  }
  if (!w.boxes.empty()) s << "boxes:\n";
  for (const Box& b : w.boxes)
    s << "  - {center: " << vec(b.center) << ", size: " << vec(b.size) << ", yaw_deg: " << b.yaw_deg
      << "}\n";
  if (!w.cylinders.empty()) s << "cylinders:\n";
  for (const Cylinder& c : w.cylinders)
    s << "  - {center: " << vec(c.center) << ", radius: " << c.radius << ", z_min: " << c.z_min
      << ", z_max: " << c.z_max << "}\n";
  if (!w.spheres.empty()) s << "spheres:\n";
  for (const Sphere& p : w.spheres)
    s << "  - {center: " << vec(p.center) << ", radius: " << p.radius << "}\n";
  if (!w.rings.empty()) s << "rings:\n";
  for (const Ring& r : w.rings)
    s << "  - {center: " << vec(r.center) << ", radius: " << r.radius
      << ", thickness: " << r.thickness << ", yaw_deg: " << r.yaw_deg
      << ", segments: " << r.segments << "}\n";
  if (!w.gates.empty()) s << "gates:\n";
  for (const Gate& g : w.gates)
    s << "  - {center: " << vec(g.center) << ", width: " << g.width << ", height: " << g.height
      << ", bar: " << g.bar << ", yaw_deg: " << g.yaw_deg << "}\n";
  if (!w.walls.empty()) s << "walls:\n";
  for (const Wall& l : w.walls)
    s << "  - {from: " << vec(l.from) << ", to: " << vec(l.to) << ", height: " << l.height
      << ", thickness: " << l.thickness << ", z_min: " << l.z_min << "}\n";
  return s.str();
}

}  // namespace quadsim::worlds
