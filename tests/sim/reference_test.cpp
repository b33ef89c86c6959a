#include "sim/reference.hpp"

#include <gtest/gtest.h>

namespace quadsim::sim {
namespace {

// derivatives of a reference equal central finite differences of the next lower one
void expectConsistentDerivatives(const Reference& ref) {
  const double h = 1e-5;
  for (double t = 0.01; t < ref.duration() - 0.01; t += ref.duration() / 97) {
    const auto a = ref.sample(t - h), b = ref.sample(t + h), c = ref.sample(t);
    EXPECT_NEAR(((b.position - a.position) / (2 * h) - c.velocity).norm(), 0, 1e-5) << "t " << t;
    EXPECT_NEAR(((b.velocity - a.velocity) / (2 * h) - c.acceleration).norm(), 0, 1e-4)
        << "t " << t;
    EXPECT_NEAR(((b.acceleration - a.acceleration) / (2 * h) - c.jerk).norm(), 0, 1e-3)
        << "t " << t;
  }
}

TEST(Reference, Figure8DerivativesAndSpeed) {
  const auto ref = makeFigure8(Eigen::Vector3d(0, 0, 1.2), 3.0, 2.0, 2.0, 2, 3.0, 0.0);
  expectConsistentDerivatives(*ref);
  double vmax = 0;
  for (double t = 0; t <= ref->duration(); t += 0.01)
    vmax = std::max(vmax, ref->sample(t).velocity.norm());
  EXPECT_NEAR(vmax, 2.0, 1e-3);
  // starts and ends at rest at the centre
  EXPECT_NEAR((ref->sample(0).position - Eigen::Vector3d(0, 0, 1.2)).norm(), 0, 1e-12);
  EXPECT_NEAR((ref->sample(ref->duration()).position - Eigen::Vector3d(0, 0, 1.2)).norm(), 0, 1e-9);
  EXPECT_NEAR(ref->sample(ref->duration()).velocity.norm(), 0, 1e-9);
}

TEST(Reference, RestToRestRespectsLimits) {
  const std::vector<Eigen::Vector3d> pts{{0, 0, 1}, {5, 0, 1}, {5, 3, 2}};
  const auto ref = makeRestToRest(pts, 0.0, 2.0, 3.0);
  expectConsistentDerivatives(*ref);
  double vmax = 0, amax = 0;
  for (double t = 0; t <= ref->duration(); t += 0.005) {
    vmax = std::max(vmax, ref->sample(t).velocity.norm());
    amax = std::max(amax, ref->sample(t).acceleration.norm());
  }
  EXPECT_LE(vmax, 2.0 + 1e-6);
  EXPECT_LE(amax, 3.0 + 1e-3);
  EXPECT_NEAR((ref->sample(ref->duration() + 1).position - pts.back()).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace quadsim::sim
