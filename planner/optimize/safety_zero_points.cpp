#include "planner/optimize/safety_zero_points.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace quadsim::planner::optimize {

namespace {

// basis weights of q[s..s+3] at u in [0, 1] of segment s, eq. (3)-(5)
std::array<double, 4> basis(double u) {
  const double u2 = u * u, u3 = u2 * u;
  return {(1 - u) * (1 - u) * (1 - u) / 6.0, (3 * u3 - 6 * u2 + 4) / 6.0,
          (-3 * u3 + 3 * u2 + 3 * u + 1) / 6.0, u3 / 6.0};
}

Eigen::Vector3d curvePoint(const ControlPoints& q, size_t s, double u) {
  const auto b = basis(u);
  return b[0] * q[s] + b[1] * q[s + 1] + b[2] * q[s + 2] + b[3] * q[s + 3];
}

// the guide point of witness w: where the plane through w normal to `tangent` cuts the path
// nearest to w, else the path's nearest point
Eigen::Vector3d guidePoint(const std::vector<Eigen::Vector3d>& path, const Eigen::Vector3d& w,
                           const Eigen::Vector3d& tangent) {
  Eigen::Vector3d best_cut = Eigen::Vector3d::Zero(), nearest = path.front();
  double best_cut_d2 = std::numeric_limits<double>::infinity();
  double nearest_d2 = (path.front() - w).squaredNorm();
  const bool has_tangent = tangent.squaredNorm() > 1e-12;
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    const Eigen::Vector3d a = path[k], ab = path[k + 1] - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0 ? std::clamp((w - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d c = a + t * ab;
    if ((c - w).squaredNorm() < nearest_d2) {
      nearest_d2 = (c - w).squaredNorm();
      nearest = c;
    }
    if (!has_tangent) continue;
    const double fa = (a - w).dot(tangent), fb = (path[k + 1] - w).dot(tangent);
    if ((fa > 0) == (fb > 0) && fa != 0 && fb != 0) continue;
    const double s = fa == fb ? 0.0 : fa / (fa - fb);
    const Eigen::Vector3d cut = a + s * ab;
    if ((cut - w).squaredNorm() < best_cut_d2) {
      best_cut_d2 = (cut - w).squaredNorm();
      best_cut = cut;
    }
  }
  return std::isfinite(best_cut_d2) ? best_cut : nearest;
}

}  // namespace

std::vector<std::optional<CollisionWitness>> collisionWitnesses(const ControlPoints& q,
                                                                const OccupiedFn& occupied,
                                                                double step) {
  std::vector<std::optional<CollisionWitness>> w(q.size());
  if (q.size() < 4 || !(step > 0)) return w;
  for (size_t i = 0; i < q.size(); ++i) {
    if (occupied(q[i])) {
      w[i] = CollisionWitness{q[i], -1, 0.0};
      continue;
    }
    // knot i-1 is at u = 0 of segment i-1 (= u = 1 of segment i-2); Q_i dominates from
    // u = 0.5 of segment i-2 to u = 0.5 of segment i-1
    const double leg = std::max((i > 0 ? (q[i] - q[i - 1]).norm() : 0.0),
                                (i + 1 < q.size() ? (q[i + 1] - q[i]).norm() : 0.0));
    const int n = std::max(2, static_cast<int>(std::ceil(leg / step)));
    // samples outward from the knot, alternating sides, so the first hit is the nearest
    for (int k = 0; k <= n && !w[i]; ++k) {
      const double du = 0.5 * k / n;
      if (i >= 1 && i + 2 < q.size()) {
        const Eigen::Vector3d p = curvePoint(q, i - 1, du);
        if (occupied(p)) w[i] = CollisionWitness{p, static_cast<int>(i) - 1, du};
      }
      if (!w[i] && k > 0 && i >= 2 && i + 1 < q.size()) {
        const Eigen::Vector3d p = curvePoint(q, i - 2, 1.0 - du);
        if (occupied(p)) w[i] = CollisionWitness{p, static_cast<int>(i) - 2, 1.0 - du};
      }
    }
  }
  return w;
}

bool anyWitness(const std::vector<std::optional<CollisionWitness>>& witnesses) {
  for (const auto& w : witnesses)
    if (w) return true;
  return false;
}

bool collides(const ControlPoints& q, const OccupiedFn& occupied, double step) {
  return anyWitness(collisionWitnesses(q, occupied, step));
}

bool curveBlocked(const ControlPoints& q, const OccupiedFn& occupied, double step) {
  if (q.size() < 4 || !(step > 0)) return false;
  for (size_t s = 0; s + 3 < q.size(); ++s) {
    double leg = 0;
    for (size_t k = s; k < s + 3; ++k) leg = std::max(leg, (q[k + 1] - q[k]).norm());
    const int n = std::max(1, static_cast<int>(std::ceil(leg / step)));
    for (int k = 0; k <= n; ++k)
      if (occupied(curvePoint(q, s, double(k) / n))) return true;
  }
  return false;
}

int updateGuidePairs(const ControlPoints& q, const std::vector<Eigen::Vector3d>& guide_path,
                     const OccupiedFn& occupied, double step,
                     std::vector<std::vector<GuidePair>>& pairs, int first, int last) {
  if (guide_path.empty() || !(step > 0)) {
    pairs.resize(q.size());
    return 0;
  }
  return updateGuidePairs(q, collisionWitnesses(q, occupied, step), guide_path, occupied, step,
                          pairs, first, last);
}

int updateGuidePairs(const ControlPoints& q,
                     const std::vector<std::optional<CollisionWitness>>& witnesses,
                     const std::vector<Eigen::Vector3d>& guide_path, const OccupiedFn& occupied,
                     double step, std::vector<std::vector<GuidePair>>& pairs, int first, int last) {
  pairs.resize(q.size());
  if (guide_path.empty() || !(step > 0) || witnesses.size() != q.size()) return 0;
  if (last < 0 || last > static_cast<int>(q.size())) last = static_cast<int>(q.size());
  int added = 0;
  for (int i = std::max(first, 0); i < last; ++i) {
    if (!witnesses[i]) continue;
    const CollisionWitness& w = *witnesses[i];
    // already guided out of this obstacle by a pair that sees the witness inside: nothing new
    bool guided = false;
    for (const GuidePair& p : pairs[i]) guided = guided || (w.point - p.point).dot(p.direction) < 0;
    if (guided) continue;
    const Eigen::Vector3d tangent =
        q[std::min<size_t>(i + 1, q.size() - 1)] - q[std::max(i - 1, 0)];
    const Eigen::Vector3d to_guide = guidePoint(guide_path, w.point, tangent) - w.point;
    const double length = to_guide.norm();
    if (length < 1e-9) continue;
    const Eigen::Vector3d v = to_guide / length;
    // walk out of the obstacle towards the guide point: the first free point is P
    for (double s = step; s <= length + step; s += step) {
      const Eigen::Vector3d p = w.point + std::min(s, length) * v;
      if (!occupied(p)) {
        pairs[i].push_back(GuidePair{p, v, w.segment, w.u});
        ++added;
        break;
      }
    }
  }
  return added;
}

double collisionCost(const ControlPoints& q, const std::vector<std::vector<GuidePair>>& pairs,
                     double d_safe, ControlPoints* gradient) {
  double cost = 0;
  for (size_t i = 0; i < q.size() && i < pairs.size(); ++i)
    for (const GuidePair& p : pairs[i]) {
      double dj = 0;
      if (p.segment < 0) {
        cost += collisionPenalty((q[i] - p.point).dot(p.direction), d_safe, &dj);
        if (gradient) (*gradient)[i] += dj * p.direction;
        continue;
      }
      const size_t s = static_cast<size_t>(p.segment);
      if (s + 3 >= q.size()) continue;
      const auto b = basis(p.u);
      cost += collisionPenalty((curvePoint(q, s, p.u) - p.point).dot(p.direction), d_safe, &dj);
      if (gradient)
        for (int k = 0; k < 4; ++k) (*gradient)[s + k] += b[k] * dj * p.direction;
    }
  return cost;
}

}  // namespace quadsim::planner::optimize
