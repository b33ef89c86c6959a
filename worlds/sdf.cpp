#include "worlds/sdf.hpp"

#include <algorithm>
#include <cmath>

namespace quadsim::worlds {

double signedDistance(const Primitive& prim, const Eigen::Vector3d& p) {
  // work in the primitive's frame
  const Eigen::Vector3d q = prim.rotation.conjugate() * (p - prim.position);
  const Eigen::Vector3d& s = prim.size;
  switch (prim.type) {
    case Primitive::Type::kBox: {
      const Eigen::Vector3d d = q.cwiseAbs() - s;
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    case Primitive::Type::kCylinder: {
      const Eigen::Vector2d d(q.head<2>().norm() - s.x(), std::abs(q.z()) - s.y());
      return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
    }
    case Primitive::Type::kSphere:
      return q.norm() - s.x();
    case Primitive::Type::kCapsule: {
      const double z = std::clamp(q.z(), -s.y(), s.y());
      return (q - Eigen::Vector3d(0, 0, z)).norm() - s.x();
    }
  }
  return 0;
}

void boundingBox(const Primitive& prim, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  // the local half extents rotated into the world: |R| * half extents
  Eigen::Vector3d half = prim.size;
  switch (prim.type) {
    case Primitive::Type::kBox:
      half = prim.size;
      break;
    case Primitive::Type::kCylinder:
      half = Eigen::Vector3d(prim.size.x(), prim.size.x(), prim.size.y());
      break;
    case Primitive::Type::kSphere:
      half = Eigen::Vector3d::Constant(prim.size.x());
      break;
    case Primitive::Type::kCapsule:
      half = Eigen::Vector3d(prim.size.x(), prim.size.x(), prim.size.y() + prim.size.x());
      break;
  }
  const Eigen::Vector3d extent = prim.rotation.toRotationMatrix().cwiseAbs() * half;
  lo = prim.position - extent;
  hi = prim.position + extent;
}

}  // namespace quadsim::worlds
