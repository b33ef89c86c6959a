#include "planner/trajectory/min_snap.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadsim::planner::trajectory {

namespace {

constexpr double kMaxSegmentLength = 1.5;  // m: longer segments are split
constexpr int kSegmentRounds = 30;         // rounds of per-segment stretching
constexpr int kSamplesPerSegment = 50;     // limit samples per segment and round
// share of the acceleration limit the speed profiles use: the polynomial through their points
// accelerates a little more than they do
constexpr double kProfileAccel = 0.9;

// d-th derivative of τ^j: j!/(j-d)! τ^(j-d)
double powerDerivative(int j, int d, double tau) {
  if (d > j) return 0;
  double f = 1;
  for (int k = 0; k < d; ++k) f *= j - k;
  return f * std::pow(tau, j - d);
}

// the coefficients of every segment on one axis: rows of A c = b as described in the header
Eigen::VectorXd solveAxis(const std::vector<double>& w, double v0, double a0,
                          const std::vector<double>& T) {
  const int m = static_cast<int>(T.size()), n = 8 * m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  int row = 0;
  // unknowns: coefficients in normalized time s = τ / T_k in [0, 1] (well conditioned); a τ
  // derivative of order d is the s derivative over T^d, and each row is scaled by `scale`
  auto put = [&](int seg, int d, double s, double sign, double scale = 1.0) {
    for (int j = 0; j < 8; ++j)
      A(row, 8 * seg + j) += sign * scale * powerDerivative(j, d, s) / std::pow(T[seg], d);
  };
  // start: position, velocity, acceleration, jerk 0
  const double start[4] = {w[0], v0, a0, 0.0};
  for (int d = 0; d < 4; ++d, ++row) {
    put(0, d, 0.0, 1, std::pow(T[0], d));
    b(row) = start[d] * std::pow(T[0], d);
  }
  // end: position, rest
  for (int d = 0; d < 4; ++d, ++row) {
    put(m - 1, d, 1.0, 1);
    b(row) = d == 0 ? w[m] : 0.0;
  }
  // interior waypoints: position on both sides, derivatives 1..6 continuous
  for (int k = 1; k < m; ++k) {
    put(k - 1, 0, 1.0, 1);
    b(row++) = w[k];
    put(k, 0, 0.0, 1);
    b(row++) = w[k];
    for (int d = 1; d <= 6; ++d, ++row) {
      put(k - 1, d, 1.0, 1, std::pow(T[k - 1], d));
      put(k, d, 0.0, -1, std::pow(T[k - 1], d));
    }
  }
  return A.partialPivLu().solve(b);
}

PiecewisePolynomial solve(const std::vector<Eigen::Vector3d>& p, const BoundaryState& s,
                          const std::vector<double>& T) {
  std::vector<Eigen::Matrix<double, 3, 8>> c(T.size());
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> w;
    for (const auto& q : p) w.push_back(q[axis]);
    const Eigen::VectorXd x = solveAxis(w, s.velocity[axis], s.acceleration[axis], T);
    for (size_t k = 0; k < T.size(); ++k) c[k].row(axis) = x.segment<8>(8 * k).transpose();
  }
  return PiecewisePolynomial(std::move(c), T);
}

}  // namespace

PiecewisePolynomial::PiecewisePolynomial(std::vector<Eigen::Matrix<double, 3, 8>> coefficients,
                                         std::vector<double> durations)
    : c_(std::move(coefficients)), durations_(std::move(durations)) {
  if (c_.size() != durations_.size() || c_.empty())
    throw std::invalid_argument("piecewise polynomial: one duration per segment, at least one");
  for (double d : durations_) {
    if (!(d > 0)) throw std::invalid_argument("piecewise polynomial: durations must be positive");
    total_ += d;
  }
}

Eigen::Vector3d PiecewisePolynomial::evaluate(double t, int order) const {
  t = std::clamp(t, 0.0, total_);
  size_t k = 0;
  while (k + 1 < durations_.size() && t > durations_[k]) t -= durations_[k++];
  const double T = durations_[k], s = std::min(t, T) / T;
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int j = order; j < 8; ++j) r += c_[k].col(j) * powerDerivative(j, order, s);
  return r / std::pow(T, order);
}

PiecewisePolynomial minimumSnap(const std::vector<Eigen::Vector3d>& waypoints,
                                const BoundaryState& start, double vmax, double amax) {
  if (waypoints.size() < 2) throw std::invalid_argument("minimum snap: needs at least 2 waypoints");
  if (!(vmax > 0 && amax > 0)) throw std::invalid_argument("minimum snap: limits must be positive");
  if (!start.velocity.allFinite() || !start.acceleration.allFinite())
    throw std::invalid_argument("minimum snap: start state must be finite");
  // long segments are split at points of their speed profile (distance along the segment at
  // equal times), so that the polynomial cruises instead of spending the whole segment speeding
  // up and slowing down
  std::vector<Eigen::Vector3d> points{waypoints.front()};
  std::vector<double> T;
  for (size_t k = 0; k + 1 < waypoints.size(); ++k) {
    if (!waypoints[k].allFinite() || !waypoints[k + 1].allFinite())
      throw std::invalid_argument("minimum snap: waypoints must be finite");
    const Eigen::Vector3d a = waypoints[k], ab = waypoints[k + 1] - a;
    const double d = ab.norm();
    if (d < 1e-6) throw std::invalid_argument("minimum snap: consecutive waypoints coincide");
    // the profile: speed up along a smootherstep (6x^5 - 15x^4 + 10x^3 of the peak speed:
    // acceleration and jerk start and end at zero, so a degree-7 polynomial can follow it;
    // its peak acceleration is 1.875 peak / ramp), cruise, slow down the same way
    const double peak = std::min(vmax, std::sqrt(d * kProfileAccel * amax / 1.875));
    const double ramp = 1.875 * peak / (kProfileAccel * amax);
    const double total = 2 * ramp + std::max(0.0, d - peak * ramp) / peak;
    const auto rampDistance = [&](double t) {  // from rest, t in [0, ramp]
      const double x = t / ramp;
      return peak * ramp * x * x * x * x * (x * x - 3 * x + 2.5);
    };
    const auto distance = [&](double t) {  // along the profile at time t
      if (t <= ramp) return rampDistance(t);
      if (t >= total - ramp) return d - rampDistance(total - t);
      return 0.5 * peak * ramp + peak * (t - ramp);
    };
    const int pieces = std::max(1, static_cast<int>(std::ceil(d / kMaxSegmentLength)));
    for (int i = 1; i <= pieces; ++i) {
      points.push_back(i == pieces ? waypoints[k + 1]
                                   : Eigen::Vector3d(a + ab * (distance(total * i / pieces) / d)));
      T.push_back(total / pieces);
    }
  }
  PiecewisePolynomial p = solve(points, start, T);
  // stretch the segments that exceed the limits, each by its own factor, so that the cruise
  // stays at the speed limit where the polynomial through the profile's points overshoots it
  // (near the ramps); one factor for all would slow the whole trajectory
  for (int round = 0; round < kSegmentRounds; ++round) {
    bool within = true;
    std::vector<double> factors(T.size(), 1.0);
    double t0 = 0;
    for (size_t k = 0; k < T.size(); t0 += T[k], ++k) {
      double v = 0, a = 0;
      for (int i = 0; i <= kSamplesPerSegment; ++i) {
        const double t = t0 + T[k] * i / kSamplesPerSegment;
        v = std::max(v, p.evaluate(t, 1).norm());
        a = std::max(a, p.evaluate(t, 2).norm());
      }
      factors[k] = std::max(v / vmax, std::sqrt(a / amax));
      within = within && factors[k] <= 1.0;
    }
    if (within || !std::all_of(factors.begin(), factors.end(), [](double f) { return f < 100; }))
      break;
    for (size_t k = 0; k < T.size(); ++k)
      if (factors[k] > 1.0) T[k] *= std::min(factors[k], 1.5) * 1.01;
    p = solve(points, start, T);
  }
  // then scale all times until the sampled limits hold (a pure rescale divides speed by the
  // factor and acceleration by its square; a non-zero start state makes it approximate, hence
  // the loop)
  for (int round = 0; round < 8; ++round) {
    double v = 0, a = 0;
    for (double t = 0; t <= p.duration(); t += 0.01) {
      v = std::max(v, p.evaluate(t, 1).norm());
      a = std::max(a, p.evaluate(t, 2).norm());
    }
    const double factor = std::max(v / vmax, std::sqrt(a / amax));
    // (a start beyond the limits cannot be slowed by stretching: stop trying)
    if (factor <= 1.0 || !(factor < 100)) break;
    for (double& d : T) d *= factor * 1.01;
    p = solve(points, start, T);
  }
  return p;
}

}  // namespace quadsim::planner::trajectory
