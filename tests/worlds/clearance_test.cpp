#include "worlds/clearance.hpp"

#include <gtest/gtest.h>

#include "worlds/loader.hpp"

namespace quadsim::worlds {
namespace {

World oneCylinder() {
  World w;
  w.cylinders.push_back(Cylinder{Eigen::Vector2d(2, 0), 0.5, 0, 3});
  return w;
}

TEST(Clearance, PointToCylinder) {
  const ClearanceQuery q(oneCylinder());
  const ClearanceResult r = q.sphere(Eigen::Vector3d(0, 0, 1), 0.0);
  EXPECT_NEAR(r.distance, 1.5, 1e-4);
  EXPECT_EQ(r.nearest, "cylinders[0]");
  EXPECT_NEAR(q.sphere(Eigen::Vector3d(0, 0, 1), 0.3).distance, 1.2, 1e-4);
  EXPECT_LE(q.sphere(Eigen::Vector3d(2, 0.1, 1), 0.0).distance, 0.0);
}

TEST(Clearance, VehicleEnvelopeAndAttitude) {
  const ClearanceQuery q(oneCylinder());
  const VehicleEnvelope e;
  // level vehicle beside the cylinder: gap = centre distance - cylinder radius - rotor radius
  const ClearanceResult level = q.vehicle(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  EXPECT_NEAR(level.distance, 1.5 - e.radius, 1e-3);
  // rolled 90 degrees, the envelope's thin side faces the cylinder: larger gap
  const Eigen::Quaterniond rolled(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  EXPECT_GT(q.vehicle(Eigen::Vector3d(0, 0, 1), rolled).distance, level.distance + 0.05);
}

TEST(Clearance, EmptyWorldIsInfinitelyFar) {
  const ClearanceQuery q(World{});
  EXPECT_TRUE(std::isinf(q.sphere(Eigen::Vector3d::Zero(), 0.1).distance));
}

TEST(Clearance, StartOrGoalInsideAnObstacleIsReported) {
  World w = oneCylinder();
  w.bounds_min = Eigen::Vector3d(-5, -5, 0);
  w.goal = Eigen::Vector3d(2, 0.2, 1);
  EXPECT_NE(startGoalProblem(w).find("goal (2.00, 0.20, 1.00) lies inside obstacle cylinders[0]"),
            std::string::npos);
  w.goal = Eigen::Vector3d(4, 0, 1);
  EXPECT_EQ(startGoalProblem(w), "");
  w.start_position = Eigen::Vector3d(2.6, 0, 0);  // rotors overlap the trunk
  EXPECT_NE(startGoalProblem(w).find("start pose overlaps obstacle cylinders[0]"),
            std::string::npos);
}

TEST(Clearance, AGoalAtASpheresCentreIsInsideIt) {
  // FCL's signed distance of a point-sized probe at a sphere's centre does not return
  World w;
  w.goal = Eigen::Vector3d(4, 0, 1);
  w.waypoints = {Eigen::Vector3d(2, 1, 1)};
  w.spheres.push_back(Sphere{Eigen::Vector3d(2, 1, 1), 0.5});
  EXPECT_NE(
      startGoalProblem(w).find("waypoint 0 (2.00, 1.00, 1.00) lies inside obstacle spheres[0]"),
      std::string::npos);
  w.spheres.front().center = *w.goal;
  EXPECT_NE(startGoalProblem(w).find("the goal (4.00, 0.00, 1.00) lies inside obstacle spheres[0]"),
            std::string::npos);
}

// a world loaded from a file: the message names the lines of the point and the obstacle
TEST(Clearance, ProblemsOfALoadedWorldNameTheirLines) {
  const std::string text =
      "name: lines\n"
      "bounds: {min: [-5, -5, 0], max: [5, 5, 4]}\n"
      "start: {position: [0, -3, 0.1]}\n"
      "waypoints:\n"
      "  - [3, 3, 1]\n"
      "  - [0.1, 0.2, 1.2]\n"
      "cylinders:\n"
      "  - {center: [3, -3], radius: 0.3, z_max: 3}\n"
      "  - {center: [0.1, 0], radius: 0.5, z_max: 3}\n";
  const World w = parseWorld(text, "lines.yaml");
  EXPECT_EQ(w.source_lines.at("waypoints[1]"), 6);
  EXPECT_EQ(w.source_lines.at("cylinders[1]"), 9);
  EXPECT_NE(startGoalProblem(w).find("waypoint 1 (0.10, 0.20, 1.20) lies inside obstacle "
                                     "cylinders[1] (waypoints[1]: line 6, obstacle: line 9)"),
            std::string::npos)
      << startGoalProblem(w);
}

}  // namespace
}  // namespace quadsim::worlds
