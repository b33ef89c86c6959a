#include "worlds/clearance.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>

#include <cmath>
#include <cstdio>

#include <limits>
#include <vector>
#include "worlds/yaml_util.hpp"

#include "worlds/sdf.hpp"

namespace quadsim::worlds {

void describeFields(VehicleEnvelope& e, FieldList& f) {
  f.number("radius_m", e.radius, 0.01, 5, "m, the clearance envelope's radius (rotor tips)");
  f.number("half_height_m", e.half_height, 0.005, 5,
           "m, half the envelope's height (leg tips to propeller tops)");
  f.number("z_offset_m", e.z_offset, -5, 5,
           "m, the envelope's centre along body z from the body origin");
}

struct ClearanceQuery::Impl {
  std::vector<Primitive> primitives;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  std::shared_ptr<fcl::Cylinderd> vehicle_shape;
  VehicleEnvelope envelope;

  ClearanceResult query(fcl::CollisionObjectd& probe) const {
    ClearanceResult out;
    out.distance = std::numeric_limits<double>::infinity();
    if (objects.empty()) return out;
    fcl::DefaultDistanceData<double> data;
    data.request.enable_signed_distance = true;
    data.request.enable_nearest_points = false;
    data.result.min_distance = std::numeric_limits<double>::max();
    manager.distance(&probe, &data, fcl::DefaultDistanceFunction<double>);
    out.distance = data.result.min_distance;
    const fcl::CollisionGeometryd* nearest =
        data.result.o1 == probe.collisionGeometry().get() ? data.result.o2 : data.result.o1;
    for (size_t i = 0; i < objects.size(); ++i) {
      if (objects[i]->collisionGeometry().get() == nearest) out.nearest = primitives[i].source;
    }
    return out;
  }
};

ClearanceQuery::ClearanceQuery(const World& world, const VehicleEnvelope& envelope)
    : impl_(std::make_unique<Impl>()) {
  impl_->envelope = envelope;
  impl_->vehicle_shape =
      std::make_shared<fcl::Cylinderd>(envelope.radius, 2 * envelope.half_height);
  impl_->primitives = primitives(world);
  // one FCL object per primitive, registered in a dynamic AABB tree
  for (const Primitive& p : impl_->primitives) {
    std::shared_ptr<fcl::CollisionGeometryd> shape;
    switch (p.type) {
      case Primitive::Type::kBox:
        shape = std::make_shared<fcl::Boxd>(2 * p.size);
        break;
      case Primitive::Type::kCylinder:
        shape = std::make_shared<fcl::Cylinderd>(p.size.x(), 2 * p.size.y());
        break;
      case Primitive::Type::kCapsule:
        shape = std::make_shared<fcl::Capsuled>(p.size.x(), 2 * p.size.y());
        break;
      case Primitive::Type::kSphere:
        shape = std::make_shared<fcl::Sphered>(p.size.x());
        break;
    }
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = p.position;
    tf.linear() = p.rotation.toRotationMatrix();
    impl_->objects.push_back(std::make_unique<fcl::CollisionObjectd>(shape, tf));
  }
  for (auto& o : impl_->objects) impl_->manager.registerObject(o.get());
  impl_->manager.setup();
}

ClearanceQuery::~ClearanceQuery() = default;

ClearanceResult ClearanceQuery::vehicle(const Eigen::Vector3d& position,
                                        const Eigen::Quaterniond& attitude) const {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  const Eigen::Matrix3d r = attitude.normalized().toRotationMatrix();
  tf.linear() = r;
  tf.translation() = position + r * Eigen::Vector3d(0, 0, impl_->envelope.z_offset);
  fcl::CollisionObjectd probe(impl_->vehicle_shape, tf);
  return impl_->query(probe);
}

ClearanceResult ClearanceQuery::sphere(const Eigen::Vector3d& point, double radius) const {
  auto shape = std::make_shared<fcl::Sphered>(std::max(radius, 1e-6));
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = point;
  fcl::CollisionObjectd probe(shape, tf);
  ClearanceResult r = impl_->query(probe);
  if (radius <= 0) r.distance += 1e-6;
  return r;
}

}  // namespace quadsim::worlds

namespace quadsim::worlds {

std::string startGoalProblem(const World& world, const VehicleEnvelope& envelope) {
  ClearanceQuery q(world, envelope);
  // the body origin rests above the start position by the leg length
  const double rest_height = -(envelope.z_offset - envelope.half_height);
  const Eigen::Vector3d body = world.start_position + Eigen::Vector3d(0, 0, rest_height);
  const double yaw = world.start_yaw_deg * M_PI / 180.0;
  const ClearanceResult s =
      q.vehicle(body, Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
  // "(start: line 3, obstacle: line 6)" for the parts of a loaded file
  const auto lines = [&world](const std::string& part, const std::string& obstacle) {
    const auto a = world.source_lines.find(part), b = world.source_lines.find(obstacle);
    if (a == world.source_lines.end() || b == world.source_lines.end()) return std::string();
    return " (" + part + ": line " + std::to_string(a->second) + ", obstacle: line " +
           std::to_string(b->second) + ")";
  };
  if (s.distance <= 0)
    return "the start pose overlaps obstacle " + s.nearest + lines("start", s.nearest);
  auto fmt = [](const Eigen::Vector3d& p) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
    return std::string(buf);
  };
  // points: exact signed distances (FCL's signed distance of a point-sized sphere does not end
  // for a point at a sphere's centre)
  const std::vector<Primitive> prims = primitives(world);
  const auto inside = [&](const Eigen::Vector3d& p) -> std::string {
    for (const Primitive& prim : prims)
      if (signedDistance(prim, p) <= 0) return prim.source;
    return "";
  };
  for (size_t i = 0; i < world.waypoints.size(); ++i)
    if (const std::string o = inside(world.waypoints[i]); !o.empty())
      return "waypoint " + std::to_string(i) + " " + fmt(world.waypoints[i]) +
             " lies inside obstacle " + o + lines("waypoints[" + std::to_string(i) + "]", o);
  if (world.goal)
    if (const std::string o = inside(*world.goal); !o.empty())
      return "the goal " + fmt(*world.goal) + " lies inside obstacle " + o + lines("goal", o);
  return "";
}

void requireClearStartAndGoal(const World& world, const std::string& path,
                              const VehicleEnvelope& envelope) {
  if (const std::string problem = startGoalProblem(world, envelope); !problem.empty())
    throw InputError(path + ": " + problem);
}

}  // namespace quadsim::worlds
