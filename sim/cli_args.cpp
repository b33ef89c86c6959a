#include "sim/cli_args.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "planner/manager/planner.hpp"
#include "worlds/forest.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::sim {

std::vector<std::string> parsePlannerList(const std::string& text, const std::string& flag) {
  const std::string choices = " (registered planners: " + planner::manager::plannerNameList() + ")";
  std::vector<std::string> names;
  std::stringstream in(text);
  for (std::string name; std::getline(in, name, ',');) {
    if (!planner::manager::isRegisteredPlanner(name))
      throw InputError(flag + ": unknown planner '" + name + "'" + choices);
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw InputError(flag + ": '" + name + "' named twice");
    names.push_back(name);
  }
  if (names.empty() || text.back() == ',')
    throw InputError(flag + ": expected one or more comma-separated names" + choices);
  return names;
}

namespace {
// a whole non-negative decimal number below 2^53, the whole of `text`
bool wholeNumber(const std::string& text, long& value) {
  if (text.empty() || text.size() > 16 ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  value = std::stol(text);
  return value < (1L << 53);
}
}  // namespace

std::vector<long> parseSeedList(const std::string& text, const std::string& flag) {
  const std::string expected = flag +
                               ": expected seeds and ranges A-B separated by commas, "
                               "e.g. 1-100,205 (got '" +
                               text + "')";
  std::vector<long> seeds;
  std::set<long> seen;
  std::stringstream in(text);
  if (text.empty() || text.back() == ',') throw InputError(expected);
  for (std::string item; std::getline(in, item, ',');) {
    const size_t dash = item.find('-');
    long a = 0, b = 0;
    if (!wholeNumber(item.substr(0, dash), a) ||
        (dash != std::string::npos ? !wholeNumber(item.substr(dash + 1), b) : (b = a, false)) ||
        b < a)
      throw InputError(expected);
    if (b - a + static_cast<long>(seeds.size()) > 100000)
      throw InputError(flag + ": more than 100,001 seeds");
    for (long seed = a; seed <= b; ++seed) {
      if (!seen.insert(seed).second)
        throw InputError(flag + ": seed " + std::to_string(seed) + " named twice");
      seeds.push_back(seed);
    }
  }
  return seeds;
}

std::pair<long, long> parseSeedRange(const std::string& text, const std::string& flag) {
  const size_t dash = text.find('-');
  long first = 0, last = 0;
  if (dash == std::string::npos || !wholeNumber(text.substr(0, dash), first) ||
      !wholeNumber(text.substr(dash + 1), last) || last < first || last - first > 100000)
    throw InputError(flag + ": expected A-B with 0 <= A <= B < 2^53 and at most 100,001 " +
                             "seeds (got '" + text + "')");
  return {first, last};
}

std::pair<int, int> parseShard(const std::string& text, const std::string& flag) {
  const size_t slash = text.find('/');
  long k = 0, n = 0;
  if (slash == std::string::npos || !wholeNumber(text.substr(0, slash), k) ||
      !wholeNumber(text.substr(slash + 1), n) || k < 1 || n > 10000 || k > n)
    throw InputError(flag + ": expected K/N with 1 <= K <= N <= 10000 (got '" + text +
                             "')");
  return {static_cast<int>(k), static_cast<int>(n)};
}

void checkForestDensity(double density, const std::string& flag) {
  worlds::ForestParams forest;
  forest.density = density;
  try {
    worlds::validate(forest);
  } catch (const std::invalid_argument& e) {
    throw InputError(flag + ": " + e.what());
  }
}

std::vector<double> parseDensityList(const std::string& text, const std::string& flag) {
  std::vector<double> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    size_t used = 0;
    double d = 0;
    try {
      d = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    const bool plain =
        !item.empty() && (std::isdigit(static_cast<unsigned char>(item[0])) || item[0] == '.');
    if (!plain || used != item.size() || !std::isfinite(d))
      throw InputError(flag + ": expected densities like 0.1,0.2,0.3 (got '" + text + "')");
    checkForestDensity(d, flag);
    if (std::find(out.begin(), out.end(), d) != out.end())
      throw InputError(flag + ": " + item + " is given twice");
    out.push_back(d);
    if (out.size() > 100) throw InputError(flag + ": at most 100 densities");
    start = comma + 1;
  }
  return out;
}

std::pair<double, double> wilsonInterval(int k, int n) {
  if (n == 0) return {0, 1};
  const double z = 1.96, p = double(k) / n, d = 1 + z * z / n;
  const double c = (p + z * z / (2 * n)) / d;
  const double h = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / d;
  return {std::max(0.0, c - h), std::min(1.0, c + h)};
}

}  // namespace quadsim::sim
