#pragma once
// Parameter fields declared once. Each component's parameter struct has a function
//
//   void describeFields(Params& p, FieldList& f);
//
// (beside the struct, found by argument-dependent lookup) that declares every member once: its
// key (the member's name with a unit suffix where the name has none), its range, its unit and
// meaning. Everything that handles parameters walks that list: the range checks of the
// components' constructors (checkFields), the YAML configuration layer, `quadsim config`, and a
// test that every member is declared exactly once.

#include <charconv>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "common/input_error.hpp"

namespace quadsim {

/// One declared parameter, pointing at the member it describes.
struct Field {
  enum class Kind { kNumber, kVector3, kInteger, kFlag, kChoice };
  Kind kind = Kind::kNumber;
  std::string key;                   ///< dotted path, e.g. "planner.local.knot_span_s"
  std::string meaning;               ///< unit and meaning, one line
  double lo = 0, hi = 0;             ///< inclusive range of numbers, vector components and integers
  double* number = nullptr;          ///< kNumber: the member; kVector3: its three components
  int* int32 = nullptr;              ///< kInteger: the member, when an int
  long* int64 = nullptr;             ///< kInteger: the member, when a long
  bool* flag = nullptr;              ///< kFlag
  std::vector<std::string> options;  ///< kChoice: the values allowed
  std::function<std::string()> get_choice;             ///< kChoice: the current value
  std::function<void(const std::string&)> set_choice;  ///< kChoice: sets one of `options`

  long integer() const { return int32 ? *int32 : *int64; }
  void setInteger(long v) const {
    if (int32)
      *int32 = static_cast<int>(v);
    else
      *int64 = v;
  }

  /// The current value as text (numbers in the shortest form that reads back exactly; vectors
  /// as "[x, y, z]").
  std::string text() const {
    switch (kind) {
      case Kind::kNumber:
        return numberText(*number);
      case Kind::kVector3: {
        std::string s = "[";
        s += numberText(number[0]);
        s += ", ";
        s += numberText(number[1]);
        s += ", ";
        s += numberText(number[2]);
        return s + "]";
      }
      case Kind::kInteger:
        return std::to_string(integer());
      case Kind::kFlag:
        return *flag ? "true" : "false";
      case Kind::kChoice:
        return get_choice();
    }
    return "";
  }

  /// The declared range as text, e.g. "[0.02, 2]" (empty for flags and choices).
  std::string rangeText() const {
    if (kind == Kind::kFlag || kind == Kind::kChoice) return "";
    std::string s = "[";
    s += numberText(lo);
    s += ", ";
    s += numberText(hi);
    return s + "]";
  }

  /// Whether the current value is within the declared range (NaN never is).
  bool inRange() const {
    switch (kind) {
      case Kind::kNumber:
        return *number >= lo && *number <= hi;
      case Kind::kVector3:
        for (int i = 0; i < 3; ++i)
          if (!(number[i] >= lo && number[i] <= hi)) return false;
        return true;
      case Kind::kInteger:
        return integer() >= lo && integer() <= hi;
      case Kind::kFlag:
        return true;
      case Kind::kChoice: {
        const std::string v = get_choice();
        for (const std::string& o : options)
          if (o == v) return true;
        return false;
      }
    }
    return false;
  }

  static std::string numberText(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v);
    return std::string(buf, r.ptr);
  }
};

/// The declarations of one parameter struct (and the structs it holds), in order.
class FieldList {
 public:
  /// A number in [lo, hi] (finite).
  void number(const std::string& name, double& v, double lo, double hi, std::string meaning) {
    Field f = make(Field::Kind::kNumber, name, std::move(meaning), lo, hi);
    f.number = &v;
    add(std::move(f));
  }
  /// Three numbers, each in [lo, hi] (`v` points at x, y, z, e.g. an Eigen vector's data()).
  void vector3(const std::string& name, double* v, double lo, double hi, std::string meaning) {
    Field f = make(Field::Kind::kVector3, name, std::move(meaning), lo, hi);
    f.number = v;
    add(std::move(f));
  }
  void integer(const std::string& name, int& v, int lo, int hi, std::string meaning) {
    Field f = make(Field::Kind::kInteger, name, std::move(meaning), lo, hi);
    f.int32 = &v;
    add(std::move(f));
  }
  void integer(const std::string& name, long& v, long lo, long hi, std::string meaning) {
    Field f = make(Field::Kind::kInteger, name, std::move(meaning), double(lo), double(hi));
    f.int64 = &v;
    add(std::move(f));
  }
  void flag(const std::string& name, bool& v, std::string meaning) {
    Field f = make(Field::Kind::kFlag, name, std::move(meaning), 0, 0);
    f.flag = &v;
    add(std::move(f));
  }
  /// A string, one of `options`.
  void choice(const std::string& name, std::string& v, std::vector<std::string> options,
              std::string meaning) {
    Field f = make(Field::Kind::kChoice, name, std::move(meaning), 0, 0);
    f.options = std::move(options);
    f.get_choice = [&v] { return v; };
    f.set_choice = [&v](const std::string& s) { v = s; };
    add(std::move(f));
  }
  /// An enum, by the names in `options`.
  template <class E>
  void choice(const std::string& name, E& v, std::vector<std::pair<std::string, E>> options,
              std::string meaning) {
    Field f = make(Field::Kind::kChoice, name, std::move(meaning), 0, 0);
    for (const auto& o : options) f.options.push_back(o.first);
    f.get_choice = [&v, options] {
      for (const auto& o : options)
        if (o.second == v) return o.first;
      return std::string("?");
    };
    f.set_choice = [&v, options](const std::string& s) {
      for (const auto& o : options)
        if (o.first == s) v = o.second;
    };
    add(std::move(f));
  }
  /// A member with no key of its own: the component's user sets it from another field (named
  /// in `source`, for the reader).
  void derived(const std::string& name, const std::string& source) {
    (void)name;
    (void)source;
    if (depth_ == 0) ++declarations_;
  }
  /// A member that is a parameter struct: its fields under "name.".
  template <class S>
  void group(const std::string& name, S& s) {
    if (depth_ == 0) ++declarations_;
    const std::string outer = prefix_;
    prefix_ += name + ".";
    ++depth_;
    describeFields(s, *this);
    --depth_;
    prefix_ = outer;
  }

  /// Every leaf field declared, in order.
  const std::vector<Field>& fields() const { return fields_; }
  /// Declarations at the outermost level (leaves, groups, derived members): one per member of
  /// the struct described, which the tests compare with the struct's member count.
  int declarations() const { return declarations_; }

  /// Starts the keys with `prefix` (e.g. "planner." for ManagerParams in the configuration).
  explicit FieldList(std::string prefix = "") : prefix_(std::move(prefix)) {}

 private:
  Field make(Field::Kind kind, const std::string& name, std::string meaning, double lo,
             double hi) const {
    Field f;
    f.kind = kind;
    f.key = prefix_ + name;
    f.meaning = std::move(meaning);
    f.lo = lo;
    f.hi = hi;
    return f;
  }
  void add(Field f) {
    if (depth_ == 0) ++declarations_;
    fields_.push_back(std::move(f));
  }

  std::string prefix_;
  int depth_ = 0;
  int declarations_ = 0;
  std::vector<Field> fields_;
};

/// The fields of `params` with keys under `prefix`.
template <class S>
std::vector<Field> fieldsOf(S& params, const std::string& prefix = "") {
  FieldList list(prefix);
  describeFields(params, list);
  return list.fields();
}

/// Checks every field of `params` against its declared range. Throws InputError
/// "who: key = value is outside [lo, hi] (meaning)" for the first that is not.
template <class S>
void checkFields(const S& params, const std::string& who) {
  S copy = params;
  for (const Field& f : fieldsOf(copy)) {
    if (f.inRange()) continue;
    std::string message = who + ": " + f.key + " = " + f.text();
    message += f.kind == Field::Kind::kChoice ? " is not one of the choices" : " is outside ";
    if (f.kind != Field::Kind::kChoice) message += f.rangeText();
    throw InputError(message + " (" + f.meaning + ")");
  }
}

}  // namespace quadsim
