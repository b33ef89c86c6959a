#include "sim/cli_args.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "planner/manager/planner.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::sim {

std::vector<std::string> parsePlannerList(const std::string& text, const std::string& flag) {
  const std::string choices = " (registered planners: " + planner::manager::plannerNameList() + ")";
  std::vector<std::string> names;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    if (!planner::manager::isRegisteredPlanner(name))
      throw worlds::InputError(flag + ": unknown planner '" + name + "'" + choices);
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw worlds::InputError(flag + ": '" + name + "' named twice");
    names.push_back(name);
  }
  if (names.empty() || text.back() == ',')
    throw worlds::InputError(flag + ": expected one or more comma-separated names" + choices);
  return names;
}

std::pair<long, long> parseSeedRange(const std::string& text, const std::string& flag) {
  long first = 0, last = 0;
  char dash = 0;
  std::istringstream in(text);
  if (!(in >> first >> dash >> last) || dash != '-' || first < 0 || last < first ||
      last - first > 100000)
    throw worlds::InputError(flag + ": expected A-B with 0 <= A <= B (got '" + text + "')");
  return {first, last};
}

std::pair<double, double> wilsonInterval(int k, int n) {
  if (n == 0) return {0, 1};
  const double z = 1.96, p = double(k) / n, d = 1 + z * z / n;
  const double c = (p + z * z / (2 * n)) / d;
  const double h = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / d;
  return {std::max(0.0, c - h), std::min(1.0, c + h)};
}

}  // namespace quadsim::sim
