#include "planner/trajectory/uniform_bspline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadsim::planner::trajectory {

UniformBspline::UniformBspline(std::vector<Eigen::Vector3d> control_points, double knot_span)
    : q_(std::move(control_points)), ts_(knot_span) {
  if (q_.size() < 4) throw std::invalid_argument("B-spline: needs at least 4 control points");
  if (!(knot_span > 0) || !std::isfinite(knot_span))
    throw std::invalid_argument("B-spline: knot span must be positive");
}

Eigen::Vector3d UniformBspline::evaluate(double t, int order) const {
  // segment and local parameter
  t = std::clamp(t, 0.0, duration());
  const int segments = static_cast<int>(q_.size()) - 3;
  int i = std::min(static_cast<int>(std::floor(t / ts_)), segments - 1);
  const double u = t / ts_ - i;
  // basis functions (and their u-derivatives) of eq. (3)-(5)
  double b[4];
  switch (order) {
    case 0:
      b[0] = (1 - u) * (1 - u) * (1 - u);
      b[1] = 3 * u * u * u - 6 * u * u + 4;
      b[2] = -3 * u * u * u + 3 * u * u + 3 * u + 1;
      b[3] = u * u * u;
      break;
    case 1:
      b[0] = -3 * (1 - u) * (1 - u);
      b[1] = 9 * u * u - 12 * u;
      b[2] = -9 * u * u + 6 * u + 3;
      b[3] = 3 * u * u;
      break;
    case 2:
      b[0] = 6 * (1 - u);
      b[1] = 18 * u - 12;
      b[2] = -18 * u + 6;
      b[3] = 6 * u;
      break;
    case 3:
      b[0] = -6;
      b[1] = 18;
      b[2] = -18;
      b[3] = 6;
      break;
    default:
      throw std::invalid_argument("B-spline: derivative order must be 0..3");
  }
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) p += b[k] * q_[i + k];
  return p / (6.0 * std::pow(ts_, order));
}

namespace {
std::vector<Eigen::Vector3d> differences(const std::vector<Eigen::Vector3d>& p, double ts) {
  std::vector<Eigen::Vector3d> d;
  for (size_t i = 0; i + 1 < p.size(); ++i) d.push_back((p[i + 1] - p[i]) / ts);
  return d;
}
}  // namespace

std::vector<Eigen::Vector3d> UniformBspline::velocityControlPoints() const {
  return differences(q_, ts_);
}
std::vector<Eigen::Vector3d> UniformBspline::accelerationControlPoints() const {
  return differences(velocityControlPoints(), ts_);
}
std::vector<Eigen::Vector3d> UniformBspline::jerkControlPoints() const {
  return differences(accelerationControlPoints(), ts_);
}

std::array<Eigen::Vector3d, 3> startControlPoints(const BoundaryState& s, double ts) {
  const Eigen::Vector3d q1 = s.position - s.acceleration * ts * ts / 6.0;
  return {q1 - s.velocity * ts + s.acceleration * ts * ts / 2.0, q1,
          q1 + s.velocity * ts + s.acceleration * ts * ts / 2.0};
}

void setBoundaryControlPoints(std::vector<Eigen::Vector3d>& q, const BoundaryState& start,
                              const BoundaryState& end, double ts) {
  const size_t n = q.size();
  const auto head = startControlPoints(start, ts);
  const BoundaryState reversed{end.position, -end.velocity, end.acceleration};
  const auto tail = startControlPoints(reversed, ts);
  for (size_t k = 0; k < 3; ++k) {
    q[k] = head[k];
    q[n - 1 - k] = tail[k];
  }
}

UniformBspline fitBspline(const std::vector<Eigen::Vector3d>& points, double ts,
                          const BoundaryState& start, const BoundaryState& end) {
  if (points.size() < 4) throw std::invalid_argument("B-spline fit: needs at least 4 points");
  if (!(ts > 0)) throw std::invalid_argument("B-spline fit: knot span must be positive");
  // K + 1 knots at the points -> K + 3 control points; the first and last three are fixed by
  // the boundary states (the end's: the start formula run backwards in time)
  const int K = static_cast<int>(points.size()) - 1;
  const int n = K + 3;
  std::vector<Eigen::Vector3d> q(n, Eigen::Vector3d::Zero());
  setBoundaryControlPoints(q, start, end, ts);
  const int free_count = n - 6;
  if (free_count > 0) {
    // least squares on the interior knots: (Q_k + 4 Q_{k+1} + Q_{k+2}) / 6 = P_k, k = 1..K-1
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(K - 1, free_count);
    Eigen::MatrixXd b(K - 1, 3);
    for (int k = 1; k <= K - 1; ++k) {
      Eigen::Vector3d rhs = 6.0 * points[k];
      for (int j = 0; j < 3; ++j) {
        const int c = k + j;  // control point index
        const double w = j == 1 ? 4.0 : 1.0;
        if (c >= 3 && c < n - 3)
          A(k - 1, c - 3) += w;
        else
          rhs -= w * q[c];
      }
      b.row(k - 1) = rhs.transpose();
    }
    const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);
    for (int i = 0; i < free_count; ++i) q[3 + i] = x.row(i).transpose();
  }
  return UniformBspline(std::move(q), ts);
}

}  // namespace quadsim::planner::trajectory
