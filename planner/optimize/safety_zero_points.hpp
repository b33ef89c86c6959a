#pragma once
// Adjacent safety zero points (eq. 12, Fig. 6-7) and the collision cost Jc (eq. 15-16) built
// on them.

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <vector>

#include "planner/optimize/cost_terms.hpp"

namespace quadsim::planner::optimize {

/// Occupancy as the back end sees it: true where the (inflated) map is occupied, at a point in
/// metres.
using OccupiedFn = std::function<bool(const Eigen::Vector3d&)>;

/// One guide pair (eq. 12): P on the obstacle's surface, V the unit direction out of the
/// obstacle. d = (X - P) · V is negative while the guided point X is inside, zero on the surface
/// ("zero bound"), positive outside. X is the control point the pair belongs to (the paper's
/// Q_i) or, for a collision of the curve between free control points, the curve point of
/// `segment` at `u` (an extension of the paper: that point is a fixed blend of four control
/// points, so the penalty and its gradient reach all four by their basis weights).
struct GuidePair {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       ///< P_i, m
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< V_i, unit
  int segment = -1;  ///< -1: guides the control point; else the curve segment (0..N-4)
  double u = 0;      ///< position in `segment`, [0, 1]
};

/// A point inside an obstacle that a control point answers for.
struct CollisionWitness {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< m, inside an obstacle
  int segment = -1;  ///< -1: the control point itself; else the curve segment of the point
  double u = 0;      ///< position in `segment`
};

/// The witness of control point i, if any: Q_i itself when it is occupied, else the occupied
/// curve sample nearest to knot i-1 in the stretch where Q_i has the largest basis weight (half
/// a knot span either side of that knot), sampled every `step` metres of the control polygon or
/// finer. Collisions of the curve between free control points are caught this way, not only
/// control points inside obstacles.
std::vector<std::optional<CollisionWitness>> collisionWitnesses(const ControlPoints& q,
                                                                const OccupiedFn& occupied,
                                                                double step);

/// Whether any of `witnesses` is set.
bool anyWitness(const std::vector<std::optional<CollisionWitness>>& witnesses);
/// Whether any control point of `q` has a collision witness (collisionWitnesses()).
bool collides(const ControlPoints& q, const OccupiedFn& occupied, double step);

/// Whether the curve of `q` passes through an occupied point, sampled so densely that
/// consecutive samples lie at most `step` m apart (each segment at a parameter step of `step`
/// over its longest control-polygon leg, which bounds the curve's speed in the parameter). The
/// baselines' success test, with collides(); stricter than collides() alone, which samples
/// each control point's stretch by its adjacent legs.
bool curveBlocked(const ControlPoints& q, const OccupiedFn& occupied, double step);
/// The baselines sample curveBlocked() at this fraction of the guide step (0.02 m: 5 mm), so
/// that a curve grazing a voxel's face between samples is rare.
inline constexpr double kCurveStep = 0.25;

/// Finds guide pairs (eq. 12) for the control points in [first, last) that have a collision
/// witness W. The guide point G is where the plane through W normal to the local tangent
/// (Q_{i+1} - Q_{i-1}) cuts the collision-free front-end path `guide_path` nearest to W, or the
/// path's nearest point when the plane misses it (as in EGO-Planner: this spreads the points of
/// one colliding stretch along the path instead of bunching them at its nearest vertex).
/// Walking from W towards G in steps of `step` (m), the first free point is P ("the intersection
/// of the obstacle and the straight line formed by Q_i and the guidance point") and
/// V = (G - W) / |G - W|; the pair guides W's point (the control point or the curve point). A
/// point already holding a pair that sees its witness inside gains none (new collisions during
/// optimization get their own pairs). `pairs` is sized like `q`; pairs of curve points are kept
/// under their dominant control point i. Returns the number of pairs added.
int updateGuidePairs(const ControlPoints& q, const std::vector<Eigen::Vector3d>& guide_path,
                     const OccupiedFn& occupied, double step,
                     std::vector<std::vector<GuidePair>>& pairs, int first = 0, int last = -1);
/// The same with the witnesses of `q` already found (collisionWitnesses(q, occupied, step)).
int updateGuidePairs(const ControlPoints& q,
                     const std::vector<std::optional<CollisionWitness>>& witnesses,
                     const std::vector<Eigen::Vector3d>& guide_path, const OccupiedFn& occupied,
                     double step, std::vector<std::vector<GuidePair>>& pairs, int first = 0,
                     int last = -1);

/// Collision cost, eq. (15)-(16): Jc = Σ_i Σ_pairs j(d), d = (X - P) · V with X the pair's
/// guided point, with the penalty of collisionPenalty(). Adds dJc/dQ (j'(d) V, times the basis
/// weights for curve points) to `gradient` when not null.
double collisionCost(const ControlPoints& q, const std::vector<std::vector<GuidePair>>& pairs,
                     double d_safe, ControlPoints* gradient);

}  // namespace quadsim::planner::optimize
