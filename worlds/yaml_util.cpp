#include "worlds/yaml_util.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace quadsim::worlds {

void YamlContext::fail(const YAML::Node& node, const std::string& problem) const {
  std::ostringstream msg;
  msg << file;
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
  if (mark.line >= 0) msg << ":" << mark.line + 1 << ":" << mark.column + 1;
  msg << ": " << (key.empty() ? "(top level)" : key) << ": " << problem;
  throw InputError(msg.str());
}

YamlContext YamlContext::child(const std::string& name) const {
  return YamlContext{file, key.empty() ? name : key + "." + name};
}

YamlContext YamlContext::index(size_t i) const {
  return YamlContext{file, key + "[" + std::to_string(i) + "]"};
}

YAML::Node parseYaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  }
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError(path + ": read error");
  return ss.str();
}

void requireMap(const YAML::Node& node, const YamlContext& ctx,
                std::initializer_list<const char*> allowed) {
  if (!node.IsMap()) ctx.fail(node, "expected a map");
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      ctx.child(k).fail(kv.first, "unknown key (allowed: " + list + ")");
    }
  }
}

double readNumber(const YAML::Node& node, const YamlContext& ctx) {
  if (!node.IsScalar()) ctx.fail(node, "expected a number");
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    ctx.fail(node, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(v)) ctx.fail(node, "must be finite, got '" + node.Scalar() + "'");
  return v;
}

double readNumber(const YAML::Node& node, const YamlContext& ctx, double lo, double hi) {
  const double v = readNumber(node, ctx);
  if (v < lo || v > hi) {
    std::ostringstream msg;
    msg << "must be in [" << lo << ", " << hi << "], got " << node.Scalar();
    ctx.fail(node, msg.str());
  }
  return v;
}

int readInt(const YAML::Node& node, const YamlContext& ctx, int lo, int hi) {
  if (!node.IsScalar()) ctx.fail(node, "expected an integer");
  long long v = 0;
  try {
    v = node.as<long long>();
  } catch (const YAML::Exception&) {
    ctx.fail(node, "expected an integer, got '" + node.Scalar() + "'");
  }
  if (v < lo || v > hi) {
    ctx.fail(node, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                       node.Scalar());
  }
  return static_cast<int>(v);
}

bool readBool(const YAML::Node& node, const YamlContext& ctx) {
  if (!node.IsScalar()) ctx.fail(node, "expected true or false");
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    ctx.fail(node, "expected true or false, got '" + node.Scalar() + "'");
  }
}

std::string readString(const YAML::Node& node, const YamlContext& ctx) {
  if (!node.IsScalar()) ctx.fail(node, "expected a string");
  return node.Scalar();
}

namespace {
template <int N>
Eigen::Matrix<double, N, 1> readVector(const YAML::Node& node, const YamlContext& ctx) {
  if (!node.IsSequence() || node.size() != N)
    ctx.fail(node, "expected a list of " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v[i] = readNumber(node[i], ctx.index(i));
  return v;
}
}  // namespace

Eigen::Vector3d readVector3(const YAML::Node& node, const YamlContext& ctx) {
  return readVector<3>(node, ctx);
}
Eigen::Vector2d readVector2(const YAML::Node& node, const YamlContext& ctx) {
  return readVector<2>(node, ctx);
}

}  // namespace quadsim::worlds
