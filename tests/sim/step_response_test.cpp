// Step response of the cascade on the MuJoCo vehicle: a 1 m step of the position setpoint with
// no feedforward, from a settled hover.

#include <gtest/gtest.h>

#include "controllers/cascade.hpp"
#include "sim/mujoco_world.hpp"

namespace quadsim::sim {
namespace {

struct StepResult {
  double overshoot = 0;     // fraction of the step
  double settle_time = -1;  // s until within 5 % for good
};

StepResult step(const Eigen::Vector3d& direction) {
  worlds::World w;
  MujocoWorld mw(w, defaultModelPath(), 1000);
  controllers::CascadeController c(mw.vehicleParams(), controllers::CascadeParams{},
                                   controllers::Mixer(mw.rotors()));
  const Eigen::Vector3d hover(0, 0, 1.5);
  controllers::Setpoint sp;
  sp.position = hover;
  // settle into hover: 6 s of climbing to and holding the hover point
  auto run = [&](double seconds, auto&& observe) {
    for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) {
      if (i % 2 == 0) mw.setThrusts(c.update(mw.state(), sp, 0.002).rotor_thrusts);
      mj_step(mw.model(), mw.data());
      observe(i * 0.001);
    }
  };
  run(6.0, [](double) {});
  // the step
  sp.position = hover + direction;
  StepResult r;
  run(6.0, [&](double t) {
    const double progress = (mw.state().position - hover).dot(direction);
    r.overshoot = std::max(r.overshoot, progress - 1.0);
    if (std::abs(progress - 1.0) > 0.05)
      r.settle_time = -1;
    else if (r.settle_time < 0)
      r.settle_time = t;
  });
  return r;
}

TEST(StepResponse, HorizontalOneMetreStepOvershootsAtMost20Percent) {
  const StepResult r = step(Eigen::Vector3d::UnitX());
  EXPECT_LE(r.overshoot, 0.20);
  EXPECT_GE(r.settle_time, 0.0);  // settles within the 6 s window
  EXPECT_LE(r.settle_time, 4.0);
}

TEST(StepResponse, VerticalOneMetreStepOvershootsAtMost20Percent) {
  const StepResult r = step(Eigen::Vector3d::UnitZ());
  EXPECT_LE(r.overshoot, 0.20);
  EXPECT_GE(r.settle_time, 0.0);
  EXPECT_LE(r.settle_time, 4.0);
}

}  // namespace
}  // namespace quadsim::sim
