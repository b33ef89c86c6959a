#include "planner/optimize/time_reallocation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace quadsim::planner::optimize {

FeasibilityCheck checkFeasibility(const trajectory::UniformBspline& s, double vmax, double amax) {
  FeasibilityCheck c;
  for (const auto& v : s.velocityControlPoints())
    c.max_velocity = std::max(c.max_velocity, v.cwiseAbs().maxCoeff());
  for (const auto& a : s.accelerationControlPoints())
    c.max_acceleration = std::max(c.max_acceleration, a.cwiseAbs().maxCoeff());
  c.stretch = std::max({1.0, c.max_velocity / vmax, std::sqrt(c.max_acceleration / amax)});
  c.feasible = c.max_velocity <= vmax && c.max_acceleration <= amax;
  return c;
}

trajectory::UniformBspline reallocateTime(const trajectory::UniformBspline& s, double stretch,
                                          const trajectory::BoundaryState& start,
                                          const trajectory::BoundaryState& end) {
  if (!(stretch > 0)) throw std::invalid_argument("time reallocation: stretch must be positive");
  // the spline's positions at its knots, passed again with the longer knot span
  std::vector<Eigen::Vector3d> knots;
  const int segments = static_cast<int>(s.controlPoints().size()) - 3;
  for (int k = 0; k <= segments; ++k) knots.push_back(s.position(k * s.knotSpan()));
  return trajectory::fitBspline(knots, s.knotSpan() * stretch, start, end);
}

trajectory::UniformBspline rescaleTime(const trajectory::UniformBspline& s, double stretch,
                                       const trajectory::BoundaryState& start,
                                       const trajectory::BoundaryState& end) {
  if (!(stretch > 0)) throw std::invalid_argument("time reallocation: stretch must be positive");
  std::vector<Eigen::Vector3d> q = s.controlPoints();
  if (q.size() < 6) return reallocateTime(s, stretch, start, end);
  const double ts = s.knotSpan() * stretch;
  trajectory::setBoundaryControlPoints(q, start, end, ts);
  return trajectory::UniformBspline(std::move(q), ts);
}

double shapeChange(const trajectory::UniformBspline& a, const trajectory::UniformBspline& b,
                   int samples_per_span) {
  const int spans = static_cast<int>(a.controlPoints().size()) - 3;
  const int samples = std::max(1, spans * std::max(1, samples_per_span));
  double largest = 0;
  for (int k = 0; k <= samples; ++k) {
    const double f = static_cast<double>(k) / samples;
    largest =
        std::max(largest, (a.position(f * a.duration()) - b.position(f * b.duration())).norm());
  }
  return largest;
}

trajectory::UniformBspline makeFeasible(const trajectory::UniformBspline& spline, double vmax,
                                        double amax, const trajectory::BoundaryState& start,
                                        const trajectory::BoundaryState& end, int max_rounds,
                                        FeasibilityCheck* check) {
  trajectory::UniformBspline s = spline;
  FeasibilityCheck c = checkFeasibility(s, vmax, amax);
  for (int round = 0; round < max_rounds && !c.feasible; ++round) {
    s = reallocateTime(s, c.stretch * 1.02, start, end);
    c = checkFeasibility(s, vmax, amax);
  }
  if (check) *check = c;
  return s;
}

}  // namespace quadsim::planner::optimize
