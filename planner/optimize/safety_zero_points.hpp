#pragma once
// Adjacent safety zero points (eq. 12, Fig. 6-7) and the collision cost Jc (eq. 15-16) built
// on them.

#include <Eigen/Dense>
#include <functional>
#include <vector>

#include "planner/optimize/cost_terms.hpp"

namespace quadsim::planner::optimize {

/// Occupancy as the back end sees it: true where the (inflated) map is occupied, at a point in
/// metres.
using OccupiedFn = std::function<bool(const Eigen::Vector3d&)>;

/// One guide pair of a control point (eq. 12): P on the obstacle's surface, V the unit
/// direction out of the obstacle. d = (Q - P) · V is negative while Q is inside, zero on the
/// surface ("zero bound"), positive outside.
struct GuidePair {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       ///< P_i, m
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< V_i, unit
};

/// Finds the guide pairs of control points inside obstacles. For a control point Q_i that is
/// occupied, the guide point G is the point of the collision-free front-end path `guide_path`
/// nearest to Q_i; walking from Q_i towards G in steps of `step` (m), the first free point is
/// P_i (the surface on the segment, as in the paper: "the intersection of the obstacle and the
/// straight line formed by Q_i and the guidance point") and V_i = (G - Q_i) / |G - Q_i|.
/// Control points already holding pairs keep them and gain one only if they are inside again
/// with none of their pairs reporting it (new collisions during optimization get their own
/// pairs). `pairs` is sized like `q`.
void updateGuidePairs(const ControlPoints& q, const std::vector<Eigen::Vector3d>& guide_path,
                      const OccupiedFn& occupied, double step,
                      std::vector<std::vector<GuidePair>>& pairs);

/// Collision cost, eq. (15)-(16): Jc = Σ_i Σ_pairs j(d), d = (Q_i - P) · V, with the penalty of
/// collisionPenalty(). Adds dJc/dQ = j'(d) V to `gradient` when not null.
double collisionCost(const ControlPoints& q, const std::vector<std::vector<GuidePair>>& pairs,
                     double d_safe, ControlPoints* gradient);

}  // namespace quadsim::planner::optimize
