#pragma once
// Command-line values shared by the `quadsim` subcommands: planner lists and seed ranges. Each
// parser throws worlds::InputError with a one-line reason naming the flag.

#include <string>
#include <utility>
#include <vector>

namespace quadsim::sim {

/// "mjps,ego": registered planner names (planner::manager::registeredPlanners()), each once, in
/// the order given. `flag` names the option in the error ("--planner").
std::vector<std::string> parsePlannerList(const std::string& text,
                                          const std::string& flag = "--planner");

/// "A-B" with 0 <= A <= B and at most 100,001 seeds: the first and last seed.
std::pair<long, long> parseSeedRange(const std::string& text, const std::string& flag = "--seeds");

/// Wilson score interval of k successes in n trials at 95 % ({0, 1} for n = 0).
std::pair<double, double> wilsonInterval(int k, int n);

}  // namespace quadsim::sim
