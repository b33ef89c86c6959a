#include "common/fields.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "tests/common/member_count.hpp"

namespace quadsim {
namespace {

enum class Mode { kFast, kSafe };

struct Inner {
  double gain = 2;
  long budget = 10;
};
void describeFields(Inner& p, FieldList& f) {
  f.number("gain", p.gain, 0, 5, "a gain");
  f.integer("budget", p.budget, 1, 100, "a budget");
}

struct Outer {
  double width = 0.5;
  int count = 3;
  bool on = true;
  std::string name = "a";
  Mode mode = Mode::kSafe;
  std::array<double, 3> size = {1, 2, 3};
  double limit = 4;
  Inner inner;
};
void describeFields(Outer& p, FieldList& f) {
  f.number("width_m", p.width, 0.1, 1, "m, a width");
  f.integer("count", p.count, 0, 10, "a count");
  f.flag("on", p.on, "a switch");
  f.choice("name", p.name, {"a", "b"}, "a name");
  f.choice("mode", p.mode, {{"fast", Mode::kFast}, {"safe", Mode::kSafe}}, "a mode");
  f.vector3("size_m", p.size.data(), 0, 10, "m, a size");
  f.derived("limit", "set by the user from elsewhere");
  f.group("inner", p.inner);
}

TEST(FieldList, KeysFollowTheStructPathAndEveryMemberIsDeclaredOnce) {
  Outer o;
  FieldList list("top.");
  describeFields(o, list);
  std::vector<std::string> keys;
  for (const Field& f : list.fields()) keys.push_back(f.key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"top.width_m", "top.count", "top.on", "top.name", "top.mode",
                                      "top.size_m", "top.inner.gain", "top.inner.budget"}));
  // one declaration per member (the derived one included, the group counted once)
  EXPECT_EQ(list.declarations(), 8);
  EXPECT_EQ(testing::memberCount<Outer>(), 8u);
  EXPECT_EQ(testing::memberCount<Inner>(), 2u);
}

TEST(FieldList, ValuesReadAsTextAndWriteThroughTheMember) {
  Outer o;
  const std::vector<Field> fields = fieldsOf(o);
  EXPECT_EQ(fields[0].text(), "0.5");
  EXPECT_EQ(fields[1].text(), "3");
  EXPECT_EQ(fields[2].text(), "true");
  EXPECT_EQ(fields[4].text(), "safe");
  EXPECT_EQ(fields[5].text(), "[1, 2, 3]");
  EXPECT_EQ(fields[0].rangeText(), "[0.1, 1]");
  fields[4].set_choice("fast");
  EXPECT_EQ(o.mode, Mode::kFast);
  fields[7].setInteger(42);
  EXPECT_EQ(o.inner.budget, 42);
  // the shortest text that reads back as the same number
  o.width = 0.1 + 0.2;
  EXPECT_EQ(std::stod(fields[0].text()), o.width);
}

TEST(FieldList, CheckFieldsNamesTheFirstFieldOutOfItsRange) {
  Outer o;
  EXPECT_NO_THROW(checkFields(o, "outer"));
  o.inner.gain = 6;
  try {
    checkFields(o, "outer");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "outer: inner.gain = 6 is outside [0, 5] (a gain)");
  }
  o.inner.gain = std::nan("");
  EXPECT_THROW(checkFields(o, "outer"), InputError);  // NaN is never in range
  o.inner.gain = 1;
  o.size[2] = -1;
  EXPECT_THROW(checkFields(o, "outer"), InputError);
  o.size[2] = 1;
  o.name = "c";
  EXPECT_THROW(checkFields(o, "outer"), std::invalid_argument);  // InputError is one
}

}  // namespace
}  // namespace quadsim
