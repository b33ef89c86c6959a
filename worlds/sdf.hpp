#pragma once
// Signed distance from a point to a primitive (negative inside), for rasterizing the true world.

#include <Eigen/Dense>

#include "worlds/world.hpp"

namespace quadsim::worlds {

/// Exact signed distance (m) from `p` to primitive `prim`: > 0 outside, < 0 inside.
double signedDistance(const Primitive& prim, const Eigen::Vector3d& p);

/// Axis-aligned bounding box of a primitive.
void boundingBox(const Primitive& prim, Eigen::Vector3d& lo, Eigen::Vector3d& hi);

}  // namespace quadsim::worlds
