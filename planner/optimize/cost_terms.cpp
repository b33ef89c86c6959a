#include "planner/optimize/cost_terms.hpp"

#include <cmath>

namespace quadsim::planner::optimize {

double controlJerkCost(const ControlPoints& q, ControlPoints* gradient) {
  return smoothnessCost(q, 1.0, gradient);
}

double smoothnessCost(const ControlPoints& q, double ts, ControlPoints* gradient) {
  const double s = 1.0 / (ts * ts * ts);
  double cost = 0;
  for (size_t i = 0; i + 3 < q.size(); ++i) {
    const Eigen::Vector3d j = s * (q[i + 3] - 3 * q[i + 2] + 3 * q[i + 1] - q[i]);
    cost += j.squaredNorm();
    if (gradient) {
      const Eigen::Vector3d g = 2 * s * j;
      (*gradient)[i] -= g;
      (*gradient)[i + 1] += 3 * g;
      (*gradient)[i + 2] -= 3 * g;
      (*gradient)[i + 3] += g;
    }
  }
  return cost;
}

double axisLimitCost(const ControlPoints& q, double ts, const AxisPenalty& velocity,
                     const AxisPenalty& acceleration, ControlPoints* gradient) {
  double cost = 0;
  for (size_t i = 0; i + 1 < q.size(); ++i) {
    const Eigen::Vector3d v = (q[i + 1] - q[i]) / ts;
    for (int k = 0; k < 3; ++k) {
      double d = 0;
      cost += velocity(v[k], &d);
      if (gradient && d != 0) {
        (*gradient)[i + 1][k] += d / ts;
        (*gradient)[i][k] -= d / ts;
      }
    }
  }
  const double s = 1.0 / (ts * ts);
  for (size_t i = 0; i + 2 < q.size(); ++i) {
    const Eigen::Vector3d a = s * (q[i + 2] - 2 * q[i + 1] + q[i]);
    for (int k = 0; k < 3; ++k) {
      double d = 0;
      cost += acceleration(a[k], &d);
      if (gradient && d != 0) {
        (*gradient)[i][k] += d * s;
        (*gradient)[i + 1][k] -= 2 * d * s;
        (*gradient)[i + 2][k] += d * s;
      }
    }
  }
  return cost;
}

double FeasibilityPenalty::value(double p, double* derivative) const {
  const double a = elastic * limit, pj = transition * limit;
  const double sign = p < 0 ? -1.0 : 1.0, x = std::abs(p);
  double f = 0, df = 0;
  if (x <= a) {
    f = df = 0;
  } else if (x < pj) {
    const double e = x - a;
    f = e * e * e;
    df = 3 * e * e;
  } else {
    const double e = pj - a;
    const double k4 = 3 * e, k5 = 3 * e * e - 2 * k4 * pj, k6 = e * e * e - k4 * pj * pj - k5 * pj;
    f = k4 * x * x + k5 * x + k6;
    df = 2 * k4 * x + k5;
  }
  if (derivative) *derivative = sign * df;
  return f;
}

double feasibilityCost(const ControlPoints& q, double ts, const FeasibilityPenalty& vel,
                       const FeasibilityPenalty& acc, double wv, double wa,
                       ControlPoints* gradient) {
  double cost = 0;
  // components within the elastic band cost nothing and add nothing to the gradient (the
  // common case): skip them at once
  const double v_free = vel.elastic * vel.limit, a_free = acc.elastic * acc.limit;
  // velocity control points V_i = (Q_{i+1} - Q_i) / t_s
  for (size_t i = 0; i + 1 < q.size(); ++i) {
    const Eigen::Vector3d v = (q[i + 1] - q[i]) / ts;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(v[k]) <= v_free) continue;
      double d = 0;
      cost += wv * vel.value(v[k], &d);
      if (gradient) {
        (*gradient)[i + 1][k] += wv * d / ts;
        (*gradient)[i][k] -= wv * d / ts;
      }
    }
  }
  // acceleration control points A_i = (Q_{i+2} - 2 Q_{i+1} + Q_i) / t_s²
  const double s = 1.0 / (ts * ts);
  for (size_t i = 0; i + 2 < q.size(); ++i) {
    const Eigen::Vector3d a = s * (q[i + 2] - 2 * q[i + 1] + q[i]);
    for (int k = 0; k < 3; ++k) {
      if (std::abs(a[k]) <= a_free) continue;
      double d = 0;
      cost += wa * acc.value(a[k], &d);
      if (gradient) {
        (*gradient)[i + 2][k] += wa * d * s;
        (*gradient)[i + 1][k] -= 2 * wa * d * s;
        (*gradient)[i][k] += wa * d * s;
      }
    }
  }
  return cost;
}

double collisionPenalty(double d, double d_safe, double* derivative) {
  double f = 0, df = 0;
  if (d >= d_safe) {
    f = df = 0;
  } else if (d >= 0) {
    const double e = d_safe - d;
    f = e * e * e;
    df = -3 * e * e;
  } else {
    const double e = d_safe - d;
    f = 3 * d_safe * e * e - 3 * d_safe * d_safe * e + d_safe * d_safe * d_safe;
    df = -(6 * d_safe * e - 3 * d_safe * d_safe);
  }
  if (derivative) *derivative = df;
  return f;
}

}  // namespace quadsim::planner::optimize
