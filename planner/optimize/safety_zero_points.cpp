#include "planner/optimize/safety_zero_points.hpp"

#include <algorithm>
#include <limits>

namespace quadsim::planner::optimize {

void updateGuidePairs(const ControlPoints& q, const std::vector<Eigen::Vector3d>& guide_path,
                      const OccupiedFn& occupied, double step,
                      std::vector<std::vector<GuidePair>>& pairs) {
  pairs.resize(q.size());
  if (guide_path.empty() || !(step > 0)) return;
  for (size_t i = 0; i < q.size(); ++i) {
    if (!occupied(q[i])) continue;
    // already guided out of this obstacle by a pair that sees it inside: nothing new
    bool guided = false;
    for (const GuidePair& p : pairs[i]) guided = guided || (q[i] - p.point).dot(p.direction) < 0;
    if (guided) continue;
    // the guide point: nearest point of the front-end path (over its segments)
    Eigen::Vector3d g = guide_path.front();
    double best = (g - q[i]).squaredNorm();
    for (size_t k = 0; k + 1 < guide_path.size(); ++k) {
      const Eigen::Vector3d a = guide_path[k], ab = guide_path[k + 1] - a;
      const double t =
          ab.squaredNorm() > 0 ? std::clamp((q[i] - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      const Eigen::Vector3d c = a + t * ab;
      if ((c - q[i]).squaredNorm() < best) {
        best = (c - q[i]).squaredNorm();
        g = c;
      }
    }
    const Eigen::Vector3d to_guide = g - q[i];
    const double length = to_guide.norm();
    if (length < 1e-9) continue;
    const Eigen::Vector3d v = to_guide / length;
    // walk out of the obstacle towards the guide point: the first free point is P
    for (double s = step; s <= length + 1e-9; s += step) {
      const Eigen::Vector3d p = q[i] + std::min(s, length) * v;
      if (!occupied(p)) {
        pairs[i].push_back(GuidePair{p, v});
        break;
      }
    }
  }
}

double collisionCost(const ControlPoints& q, const std::vector<std::vector<GuidePair>>& pairs,
                     double d_safe, ControlPoints* gradient) {
  double cost = 0;
  for (size_t i = 0; i < q.size() && i < pairs.size(); ++i)
    for (const GuidePair& p : pairs[i]) {
      double dj = 0;
      cost += collisionPenalty((q[i] - p.point).dot(p.direction), d_safe, &dj);
      if (gradient) (*gradient)[i] += dj * p.direction;
    }
  return cost;
}

}  // namespace quadsim::planner::optimize
