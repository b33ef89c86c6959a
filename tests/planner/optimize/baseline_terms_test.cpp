// The baselines' cost terms (EGO-Planner's and Fast-Planner's forms): analytic gradients equal
// to finite differences, and the terms vanish where they should.

#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "planner/optimize/cost_terms.hpp"
#include "planner/optimize/ego_optimizer.hpp"
#include "planner/optimize/esdf_optimizer.hpp"

namespace quadsim::planner::optimize {
namespace {

using Term = std::function<double(const ControlPoints&, ControlPoints*)>;

// control points of a fast wiggly curve: beyond 2 m/s and 3 m/s² in places
ControlPoints wiggly(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  ControlPoints q;
  for (int i = 0; i < 14; ++i) q.emplace_back(0.5 * i + u(rng), u(rng), 1 + u(rng));
  return q;
}

void expectGradientMatches(const Term& term, unsigned seed) {
  const ControlPoints q = wiggly(seed);
  ControlPoints g(q.size(), Eigen::Vector3d::Zero());
  const double value = term(q, &g);
  EXPECT_GT(value, 0) << "seed " << seed << ": the test curve should be penalized";
  for (size_t i = 0; i < q.size(); ++i)
    for (int a = 0; a < 3; ++a) {
      ControlPoints plus = q, minus = q;
      plus[i][a] += 1e-6;
      minus[i][a] -= 1e-6;
      const double fd = (term(plus, nullptr) - term(minus, nullptr)) / 2e-6;
      EXPECT_NEAR(g[i][a], fd, 1e-4 * std::max(1.0, std::abs(fd))) << "seed " << seed << " i " << i;
    }
}

TEST(BaselineTerms, GradientsEqualFiniteDifferences) {
  // a distance field of one vertical pillar at (3, 0) of radius 0.3 (smooth: the term's own
  // derivative is what is tested here)
  const DistanceFn pillar = [](const Eigen::Vector3d& p, Eigen::Vector3d* g) {
    const Eigen::Vector2d r = p.head<2>() - Eigen::Vector2d(3, 0);
    if (g) *g = Eigen::Vector3d(r.x(), r.y(), 0) / r.norm();
    return r.norm() - 0.3;
  };
  for (unsigned seed = 1; seed <= 5; ++seed) {
    expectGradientMatches(
        [](const ControlPoints& q, ControlPoints* g) { return controlJerkCost(q, g); }, seed);
    expectGradientMatches([](const ControlPoints& q,
                             ControlPoints* g) { return egoFeasibilityCost(q, 0.2, 2, 3, g); },
                          seed);
    expectGradientMatches([](const ControlPoints& q,
                             ControlPoints* g) { return esdfFeasibilityCost(q, 0.2, 2, 3, g); },
                          seed);
    expectGradientMatches([&](const ControlPoints& q,
                              ControlPoints* g) { return esdfDistanceCost(q, pillar, 0.8, g); },
                          seed);
  }
}

TEST(BaselineTerms, VanishWithinLimitsAndClearance) {
  ControlPoints slow;
  for (int i = 0; i < 10; ++i) slow.emplace_back(0.2 * i, 5.0, 1.0);  // 1 m/s, far from (3, 0)
  EXPECT_EQ(egoFeasibilityCost(slow, 0.2, 2, 3, nullptr), 0);
  EXPECT_EQ(esdfFeasibilityCost(slow, 0.2, 2, 3, nullptr), 0);
  EXPECT_NEAR(controlJerkCost(slow, nullptr), 0, 1e-20);
  const DistanceFn far = [](const Eigen::Vector3d&, Eigen::Vector3d* g) {
    if (g) g->setZero();
    return 5.0;
  };
  EXPECT_EQ(esdfDistanceCost(slow, far, 0.2, nullptr), 0);
}

TEST(BaselineTerms, RejectBadParameters) {
  EgoParams e;
  e.lambda_collision = 0;
  EXPECT_THROW(validate(e), std::invalid_argument);
  EsdfOptimizerParams f;
  f.max_iterations = 0;
  EXPECT_THROW(validate(f), std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::planner::optimize
