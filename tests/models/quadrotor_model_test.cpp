// Physical properties of models/quadrotor.xml.

#include <gtest/gtest.h>

#include "sim/mujoco_world.hpp"

namespace quadsim::sim {
namespace {

class QuadrotorModel : public ::testing::Test {
 protected:
  void SetUp() override {
    char error[1000] = "";
    model_ = mj_loadXML(defaultModelPath().c_str(), nullptr, error, sizeof(error));
    ASSERT_NE(model_, nullptr) << error;
  }
  void TearDown() override { mj_deleteModel(model_); }
  mjModel* model_ = nullptr;
};

TEST_F(QuadrotorModel, LoadsStandaloneWithMassAndInertiaOfA250Frame) {
  const int body = mj_name2id(model_, mjOBJ_BODY, "quadrotor");
  ASSERT_GE(body, 0);
  EXPECT_NEAR(model_->body_mass[body], 1.3, 0.01);
  // flat airframe: the largest principal moment is about z and roughly the sum of the others
  const mjtNum* I = model_->body_inertia + 3 * body;
  const double largest = std::max({I[0], I[1], I[2]});
  EXPECT_NEAR(largest, I[0] + I[1] + I[2] - largest, 0.3 * largest);
  EXPECT_GT(largest, 0.003);
  EXPECT_LT(largest, 0.02);
}

TEST_F(QuadrotorModel, RotorsGiveThrustToWeightNearThreeAndPairedYawTorques) {
  ASSERT_EQ(model_->nu, 4);
  double max_thrust = 0;
  for (int a = 0; a < 4; ++a) {
    max_thrust += model_->actuator_ctrlrange[2 * a + 1] * model_->actuator_gear[6 * a + 2];
    EXPECT_EQ(model_->actuator_dyntype[a], mjDYN_FILTER);  // first-order motor lag
    EXPECT_GT(model_->actuator_dynprm[mjNDYN * a], 0.005);
  }
  EXPECT_NEAR(max_thrust / (1.302 * 9.81), 3.0, 0.1);
  // fl & br share a sign, fr & bl the other (order: fl, fr, br, bl)
  const double yaw[4] = {model_->actuator_gear[5], model_->actuator_gear[11],
                         model_->actuator_gear[17], model_->actuator_gear[23]};
  EXPECT_EQ(yaw[0], yaw[2]);
  EXPECT_EQ(yaw[1], yaw[3]);
  EXPECT_EQ(yaw[0], -yaw[1]);
}

TEST_F(QuadrotorModel, CamerasSitesAndClippingPlanes) {
  const int depth = mj_name2id(model_, mjOBJ_CAMERA, "depth");
  ASSERT_GE(depth, 0);
  EXPECT_NEAR(model_->cam_fovy[depth], 58.0, 1e-9);
  EXPECT_GE(mj_name2id(model_, mjOBJ_CAMERA, "chase"), 0);
  EXPECT_GE(mj_name2id(model_, mjOBJ_SITE, "imu"), 0);
  // explicit extent, so that near/far planes in metres don't depend on the world composed in
  EXPECT_NEAR(model_->stat.extent, 10.0, 1e-9);
  EXPECT_NEAR(model_->vis.map.znear * model_->stat.extent, 0.05, 1e-6);
  EXPECT_NEAR(model_->vis.map.zfar * model_->stat.extent, 100.0, 1e-4);
  // the depth camera looks forward (+x of the body): camera -z axis in the body frame
  mjData* d = mj_makeData(model_);
  mj_forward(model_, d);
  const mjtNum* R = d->cam_xmat + 9 * depth;
  EXPECT_NEAR(-R[2], 1.0, 1e-9);  // world x component of the camera's -z axis
  mj_deleteData(d);
}

TEST(ComposedModel, RotorGeometryReadFromTheModel) {
  const MujocoWorld mw(worlds::World{}, defaultModelPath(), 1000);
  const auto rotors = mw.rotors();
  ASSERT_EQ(rotors.size(), 4u);
  for (const auto& r : rotors) {
    EXPECT_NEAR(r.position.head<2>().norm(), 0.125, 0.01);
    EXPECT_NEAR(std::abs(r.yaw_coefficient), 0.016, 1e-12);
    EXPECT_NEAR(r.max_thrust, 9.6, 1e-9);
  }
  // resting on its legs at the start position
  EXPECT_NEAR(mw.state().position.z(), mw.restHeight(), 1e-3);
  EXPECT_NEAR(mw.restHeight(), 0.075, 1e-3);
}

}  // namespace
}  // namespace quadsim::sim
