#pragma once
// Strict YAML reading: every error names the file, line, column and key.

#include <yaml-cpp/yaml.h>

#include <Eigen/Dense>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "common/input_error.hpp"

namespace quadsim::worlds {

/// A YAML node with the file it came from and the dotted key path that leads to it. Errors are
/// InputError (common/input_error.hpp), whose what() reads "FILE:LINE:COL: KEY: problem".
struct YamlContext {
  std::string file;
  std::string key;  ///< dotted path, e.g. "cylinders[2].radius"

  /// Throws InputError located at `node` (or at the file when the node has no mark).
  [[noreturn]] void fail(const YAML::Node& node, const std::string& problem) const;
  YamlContext child(const std::string& name) const;
  YamlContext index(size_t i) const;
};

/// Parses YAML text; a syntax error becomes an InputError with the parser's line and column.
/// Refused as well, each naming its line: a second document, a key given twice in one map, a
/// list, map, alias or nothing as a key, and application tags (`!name`; the standard `!!type`
/// ones are allowed).
YAML::Node parseYaml(const std::string& text, const std::string& file);

/// bytes: the largest input file read (worlds, configurations, Moving AI maps)
constexpr long kMaxInputFileBytes = 64L << 20;

/// Reads a whole regular file; a missing, unreadable or non-regular file (directory, device,
/// FIFO), or one over kMaxInputFileBytes, becomes an InputError.
std::string readFile(const std::string& path);

/// Requires `node` to be a map whose keys are all in `allowed`.
void requireMap(const YAML::Node& node, const YamlContext& ctx,
                std::initializer_list<const char*> allowed);

/// Finite number (NaN and infinity are errors).
double readNumber(const YAML::Node& node, const YamlContext& ctx);
/// Number within [lo, hi]; `what` describes the range in the message.
double readNumber(const YAML::Node& node, const YamlContext& ctx, double lo, double hi);
int readInt(const YAML::Node& node, const YamlContext& ctx, int lo, int hi);
bool readBool(const YAML::Node& node, const YamlContext& ctx);
std::string readString(const YAML::Node& node, const YamlContext& ctx);
Eigen::Vector3d readVector3(const YAML::Node& node, const YamlContext& ctx);
Eigen::Vector2d readVector2(const YAML::Node& node, const YamlContext& ctx);

}  // namespace quadsim::worlds
