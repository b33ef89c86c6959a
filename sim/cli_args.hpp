#pragma once
// Command-line values shared by the `quadsim` subcommands: planner lists, seed ranges and lists,
// shards. Each
// parser throws InputError with a one-line reason naming the flag.

#include <string>
#include <utility>
#include <vector>

namespace quadsim::sim {

/// "mjps,ego": registered planner names (planner::manager::registeredPlanners()), each once, in
/// the order given. `flag` names the option in the error ("--planner").
std::vector<std::string> parsePlannerList(const std::string& text,
                                          const std::string& flag = "--planner");

/// "A-B" with 0 <= A <= B < 2^53 and at most 100,001 seeds, nothing else: the first and last
/// seed.
std::pair<long, long> parseSeedRange(const std::string& text, const std::string& flag = "--seeds");

/// "1-100,205,300-310": seeds and ranges A-B (0 <= A <= B < 2^53), each seed once, at most
/// 100,001 in all, in the order given. Anything else (signs, blanks, trailing text) is an error.
std::vector<long> parseSeedList(const std::string& text, const std::string& flag = "--seeds");

/// "K/N" with 1 <= K <= N <= 10,000: this process takes every N-th seed of the list, from the
/// K-th on.
std::pair<int, int> parseShard(const std::string& text, const std::string& flag = "--shard");

/// Checks a random forest's density (pillars per m², worlds::validate(ForestParams)); the error
/// names `flag`.
void checkForestDensity(double density, const std::string& flag = "--density");

/// "0.1,0.2,0.3": forest densities (each checked as checkForestDensity), each once, at most 100,
/// in the order given; anything but comma-separated numbers is an error naming `flag`.
std::vector<double> parseDensityList(const std::string& text,
                                     const std::string& flag = "--densities");

/// Wilson score interval of k successes in n trials at 95 % ({0, 1} for n = 0).
std::pair<double, double> wilsonInterval(int k, int n);

}  // namespace quadsim::sim
