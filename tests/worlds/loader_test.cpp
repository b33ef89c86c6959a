#include "worlds/loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace quadsim::worlds {
namespace {

// the message of the InputError that parsing `text` throws ("" if none)
std::string errorOf(const std::string& text) {
  try {
    parseWorld(text, "test.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(WorldLoader, ParsesEveryObstacleType) {
  const World w = parseWorld(R"(
name: all
bounds: {min: [-1, -1, 0], max: [10, 10, 4]}
start: {position: [0, 0, 0], yaw_deg: 90}
goal: [9, 9, 1]
waypoints: [[3, 3, 1]]
boxes: [{center: [5, 5, 1], size: [1, 2, 2], yaw_deg: 30}]
cylinders: [{center: [2, 7], radius: 0.3, z_max: 3}]
spheres: [{center: [7, 2, 1.5], radius: 0.4}]
rings: [{center: [4, 8, 1.2], radius: 0.8}]
gates: [{center: [8, 5, 1.2]}]
walls: [{from: [0, 9.5], to: [9, 9.5], height: 2}]
)",
                             "all.yaml");
  EXPECT_EQ(w.name, "all");
  EXPECT_DOUBLE_EQ(w.start_yaw_deg, 90);
  ASSERT_TRUE(w.goal.has_value());
  EXPECT_EQ(w.waypoints.size(), 1u);
  EXPECT_EQ(w.boxes.size() + w.cylinders.size() + w.spheres.size() + w.rings.size() +
                w.gates.size() + w.walls.size(),
            6u);
  // ring: 16 capsules, gate: 4 bars, the rest one primitive each
  EXPECT_EQ(primitives(w).size(), 4u + 16u + 4u);
  EXPECT_EQ(missionPoints(w).size(), 2u);
}

TEST(WorldLoader, RoundTripThroughYaml) {
  const World a = loadWorld(std::string(QUADSIM_SOURCE_DIR) + "/worlds/default.yaml");
  const World b = parseWorld(toYaml(a), "roundtrip.yaml");
  ASSERT_EQ(primitives(a).size(), primitives(b).size());
  const auto pa = primitives(a), pb = primitives(b);
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_NEAR((pa[i].position - pb[i].position).norm(), 0, 1e-12);
    EXPECT_NEAR((pa[i].size - pb[i].size).norm(), 0, 1e-12);
  }
  EXPECT_EQ(a.waypoints.size(), b.waypoints.size());
}

TEST(WorldLoader, ShippedWorldsLoad) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(QUADSIM_SOURCE_DIR) + "/worlds")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(loadWorld(entry.path().string())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 4);
}

// one test per class of error; each message names the file, the line and the key

TEST(WorldLoaderErrors, MissingFile) {
  try {
    loadWorld("/nonexistent/world.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.yaml: cannot open"),
              std::string::npos);
  }
}

TEST(WorldLoaderErrors, YamlSyntax) {
  const std::string e = errorOf("name: x\ncylinders: [{center: [1, 2], radius: 0.3\n");
  EXPECT_NE(e.find("test.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax error"), std::string::npos) << e;
}

TEST(WorldLoaderErrors, UnknownKey) {
  const std::string e =
      errorOf("name: x\ncylinders:\n  - {center: [1, 2], radius: 0.3, colour: red}\n");
  EXPECT_NE(e.find("test.yaml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("cylinders[0].colour: unknown key"), std::string::npos) << e;
}

TEST(WorldLoaderErrors, UnknownTopLevelKey) {
  const std::string e = errorOf("name: x\nobstacles: []\n");
  EXPECT_NE(e.find("test.yaml:2:1: obstacles: unknown key"), std::string::npos) << e;
}

TEST(WorldLoaderErrors, WrongType) {
  const std::string e = errorOf("spheres:\n  - {center: [1, 2, 3], radius: big}\n");
  EXPECT_NE(e.find("test.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("spheres[0].radius: expected a number, got 'big'"), std::string::npos) << e;
  const std::string v = errorOf("goal: [1, 2]\n");
  EXPECT_NE(v.find("goal: expected a list of 3 numbers"), std::string::npos) << v;
}

TEST(WorldLoaderErrors, NegativeSize) {
  const std::string e = errorOf("boxes:\n  - {center: [1, 2, 3], size: [1, -2, 1]}\n");
  EXPECT_NE(e.find("test.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("boxes[0].size: every extent must be > 0"), std::string::npos) << e;
  const std::string r = errorOf("cylinders:\n  - {center: [1, 2], radius: -0.3}\n");
  EXPECT_NE(r.find("cylinders[0].radius: must be in"), std::string::npos) << r;
}

TEST(WorldLoaderErrors, NotANumber) {
  const std::string e = errorOf("cylinders:\n  - {center: [.nan, 2], radius: 0.3}\n");
  EXPECT_NE(e.find("test.yaml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("cylinders[0].center[0]: must be finite"), std::string::npos) << e;
}

TEST(WorldLoaderErrors, StartOrGoalOutsideBounds) {
  const std::string e = errorOf("bounds: {min: [0, 0, 0], max: [5, 5, 3]}\ngoal: [9, 1, 1]\n");
  EXPECT_NE(e.find("test.yaml:2:7: goal: goal lies outside the world bounds"), std::string::npos)
      << e;
}

TEST(WorldLoaderErrors, CoordinatesAndSizesBeyondTheDocumentedRange) {
  // FCL aborts or never returns for sizes and positions near the limits of double
  const std::string r = errorOf("cylinders:\n  - {center: [0, 0], radius: 1e12}\n");
  EXPECT_NE(r.find("test.yaml:2:30: cylinders[0].radius: must be in [1e-09, 10000]"),
            std::string::npos)
      << r;
  const std::string p = errorOf("spheres:\n  - {center: [1e308, 0, 1], radius: 1}\n");
  EXPECT_NE(p.find("spheres[0].center[0]: must be in [-10000, 10000], got 1e308"),
            std::string::npos)
      << p;
  const std::string y =
      errorOf("boxes:\n  - {center: [1, 0, 1], size: [1, 1, 1], yaw_deg: 1e300}\n");
  EXPECT_NE(y.find("boxes[0].yaw_deg: must be in"), std::string::npos) << y;
}

TEST(WorldLoaderErrors, TooManyObstaclesOrWaypoints) {
  std::string text = "cylinders:\n";
  for (size_t i = 0; i <= kMaxPrimitives; ++i) text += "  - {center: [1, 2], radius: 0.1}\n";
  const std::string c = errorOf(text);
  EXPECT_NE(c.find("too many obstacles"), std::string::npos) << c.substr(0, 200);
  std::string rings = "rings:\n";
  for (size_t i = 0; i < kMaxPrimitives / 128 + 1; ++i)
    rings += "  - {center: [1, 2, 1], segments: 128}\n";
  EXPECT_NE(errorOf(rings).find("too many obstacles"), std::string::npos);
  std::string points = "waypoints:\n";
  for (size_t i = 0; i <= kMaxWaypoints; ++i) points += "  - [1, 2, 1]\n";
  EXPECT_NE(errorOf(points).find("waypoints: at most 1000 waypoints"), std::string::npos);
}

TEST(WorldLoaderErrors, StartBelowTheGround) {
  const std::string e =
      errorOf("bounds: {min: [-5, -5, -5], max: [5, 5, 3]}\nstart: {position: [0, 0, -3]}\n");
  EXPECT_NE(e.find("test.yaml:2:19: start.position: start lies below the ground"),
            std::string::npos)
      << e;
  EXPECT_EQ(errorOf("ground: false\nbounds: {min: [-5, -5, -5], max: [5, 5, 3]}\n"
                    "start: {position: [0, 0, -3]}\n"),
            "");
}

TEST(WorldLoaderErrors, YamlThatTheReadersWouldMisread) {
  // a key given twice (yaml-cpp keeps the first), a second document (ignored), complex keys,
  // application tags (ignored)
  const std::string d = errorOf("goal: [4, 0, 1]\ngoal: [3, 0, 1]\n");
  EXPECT_NE(d.find("test.yaml:2:1: goal: duplicate key (first at line 1)"), std::string::npos) << d;
  const std::string n = errorOf("cylinders:\n  - {center: [1, 2], radius: 0.3, radius: 0.4}\n");
  EXPECT_NE(n.find("cylinders[0].radius: duplicate key"), std::string::npos) << n;
  const std::string m = errorOf("goal: [4, 0, 1]\n---\ngoal: [3, 0, 1]\n");
  EXPECT_NE(m.find("test.yaml:2:1: (top level): a second YAML document"), std::string::npos) << m;
  const std::string k = errorOf("? [1, 2]\n: 3\n");
  EXPECT_NE(k.find("a list or map as a key"), std::string::npos) << k;
  const std::string t = errorOf("goal: !max [4, 0, 1]\n");
  EXPECT_NE(t.find("test.yaml:1:7: goal: YAML tag '!max' is not supported"), std::string::npos)
      << t;
  const std::string a = errorOf("a: &x 1\n*x : 2\n");
  EXPECT_NE(a.find("an alias (*name) as a key"), std::string::npos) << a;
  // the standard tags and aliases as values stay allowed
  EXPECT_EQ(errorOf("name: !!str 12\ngoal: &g [4, 0, 1]\nwaypoints: [*g]\n"), "");
}

TEST(WorldLoaderErrors, OnlyRegularFilesAreRead) {
  const std::string dir = ::testing::TempDir();
  try {
    loadWorld(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory, not a file"), std::string::npos);
  }
  try {
    loadWorld("/dev/zero");  // would never end
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: not a regular file"), std::string::npos);
  }
}

TEST(WorldLoaderErrors, EmptyFile) {
  EXPECT_NE(errorOf("").find("the file is empty"), std::string::npos);
}

}  // namespace
}  // namespace quadsim::worlds
