#include "worlds/mjcf.hpp"

#include <gtest/gtest.h>

namespace quadsim::worlds {
namespace {

TEST(Mjcf, GeomsForEveryPrimitive) {
  World w;
  w.cylinders.push_back(Cylinder{});
  w.rings.push_back(Ring{});
  const std::string xml = worldGeomsXml(w);
  EXPECT_NE(xml.find("name=\"ground\""), std::string::npos);
  EXPECT_NE(xml.find("name=\"obstacle_0\" type=\"cylinder\""), std::string::npos);
  EXPECT_NE(xml.find("name=\"obstacle_16\" type=\"capsule\""), std::string::npos);
  EXPECT_EQ(xml.find("obstacle_17"), std::string::npos);
}

TEST(Mjcf, ComposeNeedsAssetAndWorldbody) {
  EXPECT_THROW(composeModelXml("<mujoco/>", World{}), std::invalid_argument);
  const std::string xml =
      composeModelXml("<mujoco><asset></asset><worldbody></worldbody></mujoco>", World{});
  EXPECT_LT(xml.find("ground_grid"), xml.find("</asset>"));
  EXPECT_LT(xml.find("name=\"ground\""), xml.find("</worldbody>"));
}

}  // namespace
}  // namespace quadsim::worlds
