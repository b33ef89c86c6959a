#include "worlds/yaml_util.hpp"

#include <sys/stat.h>
#include <yaml-cpp/eventhandler.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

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

namespace {

// "FILE:LINE:COL: KEY: problem" at a parser mark (KEY "(top level)" when empty)
[[noreturn]] void failAt(const std::string& file, const YAML::Mark& mark, const std::string& key,
                         const std::string& problem) {
  std::ostringstream msg;
  msg << file;
  if (mark.line >= 0) msg << ":" << mark.line + 1 << ":" << mark.column + 1;
  msg << ": " << (key.empty() ? "(top level)" : key) << ": " << problem;
  throw InputError(msg.str());
}

// One pass over the parser's events (linear: aliases are not expanded): one document per file, keys
// that are plain scalars and each once per map, and no application tags (`!name`), which the
// readers would otherwise ignore.
class StructureCheck final : public YAML::EventHandler {
 public:
  explicit StructureCheck(std::string file) : file_(std::move(file)) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1) failAt(file_, mark, "", "a second YAML document: one document per file");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override {
    if (atKey()) failAt(file_, mark, path(), "an empty key");
    valueDone();
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    if (atKey()) failAt(file_, mark, path(), "an alias (*name) as a key is not supported");
    valueDone();
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                const std::string& value) override {
    checkTag(mark, tag);
    if (atKey()) {
      Frame& f = stack_.back();
      const auto [it, fresh] = f.keys.emplace(value, mark.line);
      if (!fresh)
        failAt(file_, mark, childPath(value),
               "duplicate key (first at line " + std::to_string(it->second + 1) + ")");
      f.key = value;
      f.expect_key = false;
      return;
    }
    valueDone();
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    open(mark, tag, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    open(mark, tag, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool is_map = false;
    bool expect_key = true;           // maps: the next node is a key
    std::string path;                 // dotted key path of the container
    std::string key;                  // maps: the key whose value comes next
    size_t index = 0;                 // sequences: the next item's index
    std::map<std::string, int> keys;  // maps: keys seen, with their (0-based) lines
  };

  bool atKey() const { return !stack_.empty() && stack_.back().is_map && stack_.back().expect_key; }
  std::string childPath(const std::string& key) const {
    const std::string& base = stack_.empty() ? std::string() : stack_.back().path;
    return base.empty() ? key : base + "." + key;
  }
  // the dotted path of the node about to be read
  std::string path() const {
    if (stack_.empty()) return "";
    const Frame& f = stack_.back();
    if (!f.is_map) return f.path + "[" + std::to_string(f.index) + "]";
    return f.expect_key ? f.path : childPath(f.key);
  }
  void checkTag(const YAML::Mark& mark, const std::string& tag) const {
    // "?" and "!" are the untagged plain and quoted nodes; "!!type" the standard YAML types
    if (tag.empty() || tag == "?" || tag == "!" || tag.rfind("tag:yaml.org,2002:", 0) == 0) return;
    failAt(file_, mark, path(), "YAML tag '" + tag + "' is not supported");
  }
  void open(const YAML::Mark& mark, const std::string& tag, bool is_map) {
    checkTag(mark, tag);
    if (atKey())
      failAt(file_, mark, path(),
             "a list or map as a key (? [...] : ...) is not supported: keys are plain names");
    Frame f;
    f.is_map = is_map;
    f.path = path();
    stack_.push_back(std::move(f));
  }
  void close() {
    stack_.pop_back();
    valueDone();
  }
  // a value has been read: the parent map expects a key, the parent list its next item
  void valueDone() {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (f.is_map)
      f.expect_key = true;
    else
      ++f.index;
  }

  std::string file_;
  int documents_ = 0;
  std::vector<Frame> stack_;
};

}  // namespace

YAML::Node parseYaml(const std::string& text, const std::string& file) {
  try {
    // syntax errors first, then the structure of the parsed events
    YAML::Node root = YAML::Load(text);
    std::istringstream in(text);
    YAML::Parser parser(in);
    StructureCheck check(file);
    while (parser.HandleNextDocument(check)) {
    }
    return root;
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                     std::to_string(e.mark.column + 1) + ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw InputError(file + ": YAML error: " + e.msg);
  }
}

std::string readFile(const std::string& path) {
  // only regular files: a directory would read as empty, a device or FIFO block or never end
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError(path + ": cannot open file");
  if (S_ISDIR(st.st_mode)) throw InputError(path + ": is a directory, not a file");
  if (!S_ISREG(st.st_mode))
    throw InputError(path + ": not a regular file (a device, FIFO or socket)");
  if (st.st_size > kMaxInputFileBytes)
    throw InputError(path + ": file too large (" + std::to_string(st.st_size) + " bytes; at most " +
                     std::to_string(kMaxInputFileBytes) + ")");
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
    if (!kv.first.IsScalar()) ctx.fail(kv.first, "keys must be plain names");
    const std::string k = kv.first.Scalar();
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
