#include "worlds/world.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace quadsim::worlds {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Eigen::Quaterniond yawRotation(double yaw_deg) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * kDegToRad, Eigen::Vector3d::UnitZ()));
}

// rotation taking local z onto `axis`
Eigen::Quaterniond alignZ(const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized());
}

Primitive boxPrimitive(const Eigen::Vector3d& center, const Eigen::Vector3d& half,
                       const Eigen::Quaterniond& q, std::string source) {
  Primitive p;
  p.type = Primitive::Type::kBox;
  p.position = center;
  p.rotation = q;
  p.size = half;
  p.source = std::move(source);
  return p;
}

}  // namespace

std::vector<Primitive> primitives(const World& w) {
  std::vector<Primitive> out;
  for (size_t i = 0; i < w.boxes.size(); ++i) {
    const Box& b = w.boxes[i];
    out.push_back(boxPrimitive(b.center, b.size / 2, yawRotation(b.yaw_deg),
                               "boxes[" + std::to_string(i) + "]"));
  }
  for (size_t i = 0; i < w.cylinders.size(); ++i) {
    const Cylinder& c = w.cylinders[i];
    Primitive p;
    p.type = Primitive::Type::kCylinder;
    p.position = Eigen::Vector3d(c.center.x(), c.center.y(), (c.z_min + c.z_max) / 2);
    p.size = Eigen::Vector3d(c.radius, (c.z_max - c.z_min) / 2, 0);
    p.source = "cylinders[" + std::to_string(i) + "]";
    out.push_back(p);
  }
  for (size_t i = 0; i < w.spheres.size(); ++i) {
    Primitive p;
    p.type = Primitive::Type::kSphere;
    p.position = w.spheres[i].center;
    p.size = Eigen::Vector3d(w.spheres[i].radius, 0, 0);
    p.source = "spheres[" + std::to_string(i) + "]";
    out.push_back(p);
  }
  for (size_t i = 0; i < w.rings.size(); ++i) {
    // capsules between consecutive points of the centre-line circle, which lies in the plane
    // spanned by the ring's lateral axis and world z
    const Ring& r = w.rings[i];
    const double yaw = r.yaw_deg * kDegToRad;
    const Eigen::Vector3d lateral(-std::sin(yaw), std::cos(yaw), 0);
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    for (int k = 0; k < r.segments; ++k) {
      const double a0 = 2 * std::numbers::pi * k / r.segments;
      const double a1 = 2 * std::numbers::pi * (k + 1) / r.segments;
      const Eigen::Vector3d p0 = r.center + r.radius * (std::cos(a0) * lateral + std::sin(a0) * up);
      const Eigen::Vector3d p1 = r.center + r.radius * (std::cos(a1) * lateral + std::sin(a1) * up);
      Primitive p;
      p.type = Primitive::Type::kCapsule;
      p.position = (p0 + p1) / 2;
      p.rotation = alignZ(p1 - p0);
      p.size = Eigen::Vector3d(r.thickness, (p1 - p0).norm() / 2, 0);
      p.source = "rings[" + std::to_string(i) + "]";
      out.push_back(p);
    }
  }
  for (size_t i = 0; i < w.gates.size(); ++i) {
    // four bars around the opening, in the gate's lateral-vertical plane
    const Gate& g = w.gates[i];
    const Eigen::Quaterniond q = yawRotation(g.yaw_deg);
    const Eigen::Vector3d lateral = q * Eigen::Vector3d::UnitY();
    const std::string src = "gates[" + std::to_string(i) + "]";
    const double half_w = g.width / 2 + g.bar / 2, half_h = g.height / 2 + g.bar / 2;
    const double t = g.bar / 2;
    out.push_back(boxPrimitive(g.center + half_h * Eigen::Vector3d::UnitZ(),
                               Eigen::Vector3d(t, half_w + t, t), q, src));
    out.push_back(boxPrimitive(g.center - half_h * Eigen::Vector3d::UnitZ(),
                               Eigen::Vector3d(t, half_w + t, t), q, src));
    out.push_back(
        boxPrimitive(g.center + half_w * lateral, Eigen::Vector3d(t, t, half_h - t), q, src));
    out.push_back(
        boxPrimitive(g.center - half_w * lateral, Eigen::Vector3d(t, t, half_h - t), q, src));
  }
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const Wall& wl = w.walls[i];
    const Eigen::Vector2d d = wl.to - wl.from;
    const double yaw = std::atan2(d.y(), d.x());
    const Eigen::Vector2d mid = (wl.from + wl.to) / 2;
    out.push_back(boxPrimitive(Eigen::Vector3d(mid.x(), mid.y(), wl.z_min + wl.height / 2),
                               Eigen::Vector3d(d.norm() / 2, wl.thickness / 2, wl.height / 2),
                               Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())),
                               "walls[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<Eigen::Vector3d> missionPoints(const World& world) {
  std::vector<Eigen::Vector3d> points = world.waypoints;
  if (world.goal) points.push_back(*world.goal);
  return points;
}

}  // namespace quadsim::worlds
