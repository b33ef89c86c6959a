#include "controllers/pid.hpp"

#include <gtest/gtest.h>

namespace quadsim::controllers {
namespace {

TEST(Pid, ProportionalAndIntegralTerms) {
  Pid pid(PidGains{.kp = 2.0, .ki = 1.0, .kd = 0.0, .integral_limit = 10.0});
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.1), 2.0 + 0.1);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.1), 2.0 + 0.2);
}

TEST(Pid, IntegralIsClampedByTheLimit) {
  Pid pid(PidGains{.kp = 0.0, .ki = 2.0, .kd = 0.0, .integral_limit = 1.0});
  double out = 0;
  for (int i = 0; i < 1000; ++i) out = pid.update(5.0, 0.01);
  EXPECT_NEAR(out, 1.0, 1e-12);  // ki * integral never exceeds the limit
  // and it unwinds as soon as the error reverses, instead of after a long wind-down
  out = pid.update(-5.0, 0.01);
  EXPECT_LT(out, 1.0);
}

TEST(Pid, NoIntegrationIntoSaturation) {
  Pid pid(PidGains{.kp = 0.0, .ki = 1.0, .kd = 0.0, .integral_limit = 100.0});
  for (int i = 0; i < 100; ++i) pid.update(1.0, 0.01, /*saturated_high=*/true, false);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.0);
  // integration away from the saturated side still happens
  pid.update(-1.0, 0.01, true, false);
  EXPECT_LT(pid.integral(), 0.0);
}

TEST(Pid, DerivativeTracksARamp) {
  Pid pid(
      PidGains{.kp = 0.0, .ki = 0.0, .kd = 1.0, .integral_limit = 0.0, .derivative_cutoff_hz = 50});
  double out = 0;
  for (int i = 0; i < 500; ++i) out = pid.update(0.5 * i * 0.002, 0.002);
  EXPECT_NEAR(out, 0.5, 1e-6);
}

}  // namespace
}  // namespace quadsim::controllers
