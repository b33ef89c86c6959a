#include "controllers/mixer.hpp"

#include <gtest/gtest.h>

#include <random>

namespace quadsim::controllers {
namespace {

// the X geometry of models/quadrotor.xml (fl, fr, br, bl), slightly off-centre like its CoM
std::vector<Rotor> xGeometry() {
  const double a = 0.0884, c = 0.016, f = 9.6;
  const Eigen::Vector3d com(0.004, 0, 0.0007);
  return {Rotor{Eigen::Vector3d(a, a, 0.022) - com, -c, f},
          Rotor{Eigen::Vector3d(a, -a, 0.022) - com, c, f},
          Rotor{Eigen::Vector3d(-a, -a, 0.022) - com, -c, f},
          Rotor{Eigen::Vector3d(-a, a, 0.022) - com, c, f}};
}

TEST(Mixer, RecoversTheCommandedWrenchWithinLimits) {
  const Mixer mixer(xGeometry());
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> torque(-0.3, 0.3), yaw(-0.05, 0.05), thrust(8.0, 25.0);
  for (int i = 0; i < 200; ++i) {
    const Wrench w{thrust(rng), Eigen::Vector3d(torque(rng), torque(rng), yaw(rng))};
    const MixerOutput out = mixer.allocate(w);
    ASSERT_FALSE(out.saturated) << "case " << i;
    EXPECT_NEAR(out.achieved.thrust, w.thrust, 1e-9);
    EXPECT_NEAR((out.achieved.torque - w.torque).norm(), 0.0, 1e-9);
  }
}

TEST(Mixer, YawGivesWayFirstUnderSaturation) {
  const Mixer mixer(xGeometry());
  // near-full thrust with a large yaw request: yaw cannot fit, thrust and roll/pitch must
  const Wrench w{34.0, Eigen::Vector3d(0.1, -0.1, 0.5)};
  const MixerOutput out = mixer.allocate(w);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.achieved.thrust, w.thrust, 1e-9);
  EXPECT_NEAR(out.achieved.torque.x(), w.torque.x(), 1e-9);
  EXPECT_NEAR(out.achieved.torque.y(), w.torque.y(), 1e-9);
  EXPECT_LT(std::abs(out.achieved.torque.z()), std::abs(w.torque.z()));
  EXPECT_GT(out.achieved.torque.z(), 0.0);  // the same sign, reduced
  for (double f : out.thrusts) {
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 9.6);
  }
}

TEST(Mixer, RollPitchKeptOverThrustWhenBothCannotFit) {
  const Mixer mixer(xGeometry());
  // full thrust and a strong roll: the collective is lowered so that the roll torque is met
  const Wrench w{38.0, Eigen::Vector3d(0.6, 0.0, 0.0)};
  const MixerOutput out = mixer.allocate(w);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.achieved.torque.x(), 0.6, 1e-9);
  EXPECT_LT(out.achieved.thrust, 38.0);
}

TEST(Mixer, RejectsBadGeometry) {
  std::vector<Rotor> collinear = xGeometry();
  for (Rotor& r : collinear) r.position.y() = 0;  // no roll authority
  EXPECT_THROW(Mixer{collinear}, std::invalid_argument);
  EXPECT_THROW(Mixer{std::vector<Rotor>(3)}, std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::controllers
