#include "worlds/forest.hpp"

#include <gtest/gtest.h>

#include "worlds/clearance.hpp"
#include "worlds/loader.hpp"

namespace quadsim::worlds {
namespace {

TEST(Forest, SameSeedSameWorld) {
  ForestParams p;
  p.seed = 42;
  EXPECT_EQ(toYaml(randomForest(p)), toYaml(randomForest(p)));
  ForestParams q = p;
  q.seed = 43;
  EXPECT_NE(toYaml(randomForest(p)), toYaml(randomForest(q)));
}

TEST(Forest, DensityAndSizes) {
  ForestParams p;
  p.density = 0.28;
  const World w = randomForest(p);
  EXPECT_EQ(static_cast<int>(w.cylinders.size()),
            static_cast<int>(std::lround(0.28 * p.length * p.width)));
  EXPECT_FALSE(w.rings.empty());
  for (const Cylinder& c : w.cylinders) {
    EXPECT_GE(2 * c.radius, p.min_diameter);
    EXPECT_LE(2 * c.radius, p.max_diameter);
  }
}

class ForestSeeds : public ::testing::TestWithParam<int> {};

TEST_P(ForestSeeds, StartAndGoalZonesAreFree) {
  ForestParams p;
  p.seed = GetParam();
  p.density = 0.6;  // dense, to stress the rejection of pillars near start and goal
  const World w = randomForest(p);
  EXPECT_EQ(startGoalProblem(w), "");
  const ClearanceQuery q(w);
  // nothing within free_radius of the start column or the goal point
  for (double z : {0.2, 1.2, 2.5})
    EXPECT_GE(q.sphere(Eigen::Vector3d(0, 0, z), 0.0).distance, p.free_radius - 1e-6) << "z " << z;
  EXPECT_GE(q.sphere(*w.goal, 0.0).distance, p.free_radius - 1e-6);
  EXPECT_NO_THROW(parseWorld(toYaml(w), "forest.yaml"));
}

INSTANTIATE_TEST_SUITE_P(Seeds, ForestSeeds, ::testing::Range(1, 21));

TEST(Forest, RejectsBadParameters) {
  ForestParams p;
  p.density = -1;
  EXPECT_THROW(randomForest(p), std::invalid_argument);
  p = ForestParams{};
  p.min_diameter = 2;
  p.max_diameter = 1;
  EXPECT_THROW(randomForest(p), std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::worlds
