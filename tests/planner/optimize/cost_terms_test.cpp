#include "planner/optimize/cost_terms.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <random>

namespace quadsim::planner::optimize {
namespace {

// relative error between the analytic gradient and central finite differences
double gradientError(const std::function<double(const ControlPoints&, ControlPoints*)>& cost,
                     ControlPoints q) {
  ControlPoints g(q.size(), Eigen::Vector3d::Zero());
  cost(q, &g);
  double worst = 0;
  const double h = 1e-6;
  for (size_t i = 0; i < q.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      ControlPoints a = q, b = q;
      a[i][k] += h;
      b[i][k] -= h;
      const double fd = (cost(a, nullptr) - cost(b, nullptr)) / (2 * h);
      worst = std::max(worst, std::abs(fd - g[i][k]) / std::max(1.0, std::abs(fd)));
    }
  return worst;
}

ControlPoints randomPoints(std::mt19937_64& rng, int n, double scale) {
  std::normal_distribution<double> g(0.0, scale);
  ControlPoints q;
  for (int i = 0; i < n; ++i) q.emplace_back(g(rng), g(rng), g(rng));
  return q;
}

TEST(CostTerms, SmoothnessGradientEqualsFiniteDifferences) {
  std::mt19937_64 rng(1);
  for (int t = 0; t < 20; ++t) {
    const ControlPoints q = randomPoints(rng, 12, 1.0);
    EXPECT_LE(
        gradientError(
            [](const ControlPoints& p, ControlPoints* g) { return smoothnessCost(p, 0.3, g); }, q),
        1e-5);
  }
  // a straight line at constant speed has no jerk
  ControlPoints line;
  for (int i = 0; i < 8; ++i) line.emplace_back(0.5 * i, 0, 1);
  EXPECT_NEAR(smoothnessCost(line, 0.2, nullptr), 0.0, 1e-18);
}

TEST(CostTerms, FeasibilityGradientOverEveryPiece) {
  std::mt19937_64 rng(2);
  const FeasibilityPenalty v{2.0, 0.9, 1.0}, a{3.0, 0.9, 1.0};
  auto cost = [&](const ControlPoints& p, ControlPoints* g) {
    return feasibilityCost(p, 0.25, v, a, 1.0, 0.5, g);
  };
  // scales from well within the limits to far beyond them, so every piece is exercised
  for (double scale : {0.05, 0.3, 0.6, 1.5, 4.0}) {
    for (int t = 0; t < 10; ++t)
      EXPECT_LE(gradientError(cost, randomPoints(rng, 10, scale)), 1e-5) << scale;
  }
  // within 0.9 of the limits the penalty is zero
  ControlPoints slow;
  for (int i = 0; i < 8; ++i) slow.emplace_back(0.25 * 1.7 * i, 0, 0);  // 1.7 m/s, no acceleration
  EXPECT_EQ(feasibilityCost(slow, 0.25, v, a, 1.0, 1.0, nullptr), 0.0);
}

TEST(CostTerms, FeasibilityPenaltyIsTwiceContinuouslyDifferentiable) {
  const FeasibilityPenalty f{2.0, 0.9, 1.2};
  for (double x : {1.8, 2.4, -1.8, -2.4}) {  // λ p_m and p_j on both sides
    const double h = 1e-7;
    double d1 = 0, d2 = 0;
    const double v1 = f.value(x - h, &d1), v2 = f.value(x + h, &d2);
    EXPECT_NEAR(v1, v2, 1e-6) << x;
    EXPECT_NEAR(d1, d2, 1e-5) << x;
    // curvature from both sides
    double a = 0, b = 0, c = 0, e = 0;
    f.value(x - 2 * h - 1e-4, &a);
    f.value(x - 1e-4, &b);
    f.value(x + 1e-4, &c);
    f.value(x + 2 * h + 1e-4, &e);
    EXPECT_NEAR((b - a) / (2 * h), (e - c) / (2 * h), 1e-2) << x;
  }
}

TEST(CostTerms, CollisionPenaltyPiecesAndDerivative) {
  const double ds = 0.3;
  EXPECT_EQ(collisionPenalty(0.5, ds, nullptr), 0.0);
  EXPECT_NEAR(collisionPenalty(0.1, ds, nullptr), 0.2 * 0.2 * 0.2, 1e-15);
  for (double d : {-1.0, -0.2, -1e-3, 0.0, 1e-3, 0.1, 0.29, 0.31}) {
    double g = 0;
    collisionPenalty(d, ds, &g);
    const double h = 1e-7;
    const double fd =
        (collisionPenalty(d + h, ds, nullptr) - collisionPenalty(d - h, ds, nullptr)) / (2 * h);
    EXPECT_NEAR(g, fd, 1e-5 * std::max(1.0, std::abs(fd))) << d;
  }
  // continuous in value and slope at d = 0 and d = d_safe; steeper the deeper inside
  double a = 0, b = 0;
  EXPECT_NEAR(collisionPenalty(-1e-9, ds, &a), collisionPenalty(1e-9, ds, &b), 1e-8);
  EXPECT_NEAR(a, b, 1e-7);
  EXPECT_GT(collisionPenalty(-0.5, ds, nullptr), collisionPenalty(-0.1, ds, nullptr));
}

}  // namespace
}  // namespace quadsim::planner::optimize
