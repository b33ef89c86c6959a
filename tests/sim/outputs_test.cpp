// Statistics written to the sweep and tables outputs.

#include "sim/outputs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <string>

namespace quadsim::sim {
namespace {

TEST(Outputs, MedianAndPercentilesInterpolateBetweenOrderStatistics) {
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_EQ(percentile({}, 5), 0.0);
  EXPECT_EQ(percentile({7}, 5), 7.0);
  // 0..100: the p-th percentile is p
  std::vector<double> v;
  for (int i = 100; i >= 0; --i) v.push_back(i);
  EXPECT_DOUBLE_EQ(percentile(v, 5), 5.0);
  EXPECT_DOUBLE_EQ(percentile(v, 50), median(v));
  EXPECT_DOUBLE_EQ(percentile(v, 0), 0.0);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 100.0);
  // between two values, linearly: numpy.percentile([0, 10], 25) is 2.5
  EXPECT_DOUBLE_EQ(percentile({10, 0}, 25), 2.5);
  // out of [0, 100]: the ends
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3}, -5), 1.0);
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3}, 150), 3.0);
}

}  // namespace
}  // namespace quadsim::sim

namespace quadsim::sim {
namespace {

TEST(Outputs, TheCommitIsTheBuildsShortHashOrUnknown) {
  const std::string c = sourceCommit();
  if (c == "unknown") GTEST_SKIP() << "built outside a git checkout";
  const std::string hash = c.substr(0, c.find('+'));
  EXPECT_GE(hash.size(), 4u) << c;
  EXPECT_TRUE(std::all_of(hash.begin(), hash.end(), [](char ch) {
    return std::isxdigit(static_cast<unsigned char>(ch));
  })) << c;
  EXPECT_TRUE(c.size() == hash.size() || c.substr(hash.size()) == "+dirty") << c;
}

}  // namespace
}  // namespace quadsim::sim
