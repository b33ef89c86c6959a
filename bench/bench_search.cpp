// quadsim bench search: A* and JPS side by side on the Moving AI 3D benchmark and on forest
// local maps.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

#include "bench/bench.hpp"
#include "planner/search/astar.hpp"
#include "planner/search/jps.hpp"
#include "planner/search/mjps.hpp"
#include "planner/search/movingai.hpp"
#include "sim/outputs.hpp"
#include "worlds/yaml_util.hpp"

namespace quadsim::bench {
namespace {

using planner::search::Grid3;
using planner::search::Index;

// a 10 x 10 x 3 m local map at 0.1 m with vertical pillars at EGO-Planner's density (0.28 per
// m²), diameters 0.25-1.0 m, inflated by 0.29 m as the planner sees them; start and goal on
// opposite sides
Grid3 forestGrid(std::mt19937_64& rng) {
  Grid3 g(Index(100, 100, 30));
  std::uniform_real_distribution<double> u(0, 10), ud(0.25, 1.0);
  const int pillars = static_cast<int>(std::lround(0.28 * 100));
  for (int k = 0; k < pillars; ++k) {
    const double cx = u(rng), cy = u(rng), r = ud(rng) / 2 + 0.29;
    if (std::hypot(cx - 0.5, cy - 5) < r + 0.3 || std::hypot(cx - 9.5, cy - 5) < r + 0.3) continue;
    for (int x = 0; x < 100; ++x)
      for (int y = 0; y < 100; ++y)
        if (std::hypot((x + 0.5) * 0.1 - cx, (y + 0.5) * 0.1 - cy) <= r)
          for (int z = 0; z < 30; ++z) g.setBlocked(Index(x, y, z), true);
  }
  return g;
}

}  // namespace

int runSearchBenchmark(const std::string& scen_path, const std::string& json_path, int limit) {
  nlohmann::json j = preamble("search");

  // Moving AI: every problem (or the first `limit`), A* and JPS on the same problems
  if (!scen_path.empty()) {
    std::string map_path = scen_path;
    if (map_path.size() > 7 && map_path.substr(map_path.size() - 7) == ".3dscen")
      map_path.resize(map_path.size() - 7);
    std::vector<planner::search::MovingAiProblem> problems;
    Grid3 grid;
    try {
      problems = planner::search::loadMovingAiScenarios(scen_path);
      grid = planner::search::loadMovingAiMap(map_path);
    } catch (const planner::search::MovingAiError& e) {
      throw InputError(e.what());
    }
    for (size_t k = 0; k < problems.size(); ++k)
      if (!grid.inside(problems[k].start) || !grid.inside(problems[k].goal))
        throw InputError(scen_path + ": problem " + std::to_string(k + 1) +
                                 ": start or goal outside the map " + map_path);
    planner::search::AStar astar;
    planner::search::Jps jps;
    std::vector<double> astar_ms, jps_ms;
    long mismatches = 0, not_found = 0;
    const size_t n = limit > 0 ? std::min<size_t>(limit, problems.size()) : problems.size();
    for (size_t k = 0; k < n; ++k) {
      const auto& p = problems[k];
      const auto a = astar.search(grid, p.start, p.goal);
      const auto b = jps.search(grid, p.start, p.goal);
      astar_ms.push_back(a.time_ms);
      jps_ms.push_back(b.time_ms);
      if (a.status != planner::search::SearchStatus::kFound ||
          b.status != planner::search::SearchStatus::kFound)
        ++not_found;
      if (std::abs(a.cost - p.optimal_length) > 1e-6 || std::abs(b.cost - p.optimal_length) > 1e-6)
        ++mismatches;
      if ((k + 1) % 500 == 0 || k + 1 == n)
        std::fprintf(stderr, "\r[bench search] %s: %zu/%zu problems", scen_path.c_str(), k + 1, n);
    }
    std::fprintf(stderr, "\n");
    j["movingai"] = {
        {"scenarios", scen_path},
        {"problems", n},
        {"cost_mismatches", mismatches},
        {"not_found", not_found},
        {"astar_ms_median", sim::median(astar_ms)},
        {"jps_ms_median", sim::median(jps_ms)},
        {"jps_over_astar", sim::median(jps_ms) / std::max(sim::median(astar_ms), 1e-9)}};
  }

  // forest local maps: 50 seeded maps, one crossing each
  std::mt19937_64 rng(7), change_rng(8);  // maps and map changes drawn apart
  planner::search::AStar astar;
  planner::search::Jps jps;
  // one M-JPS for all maps, as the trajectory manager keeps one planner in flight: its memory
  // is reused, but each map is a new grid, so the first search on it starts from empty tables
  planner::search::MJps mjps;
  std::vector<double> astar_ms, jps_ms, mjps_first_ms, mjps_replan_ms, mjps_update_ms;
  std::vector<double> jps_expansions, mjps_first_expansions, mjps_replan_expansions;
  long mismatches = 0;
  for (int k = 0; k < 50; ++k) {
    Grid3 g = forestGrid(rng);
    const Index s(5, 50, 12), e(94, 50, 12);
    const auto a = astar.search(g, s, e);
    const auto b = jps.search(g, s, e);
    astar_ms.push_back(a.time_ms);
    jps_ms.push_back(b.time_ms);
    jps_expansions.push_back(static_cast<double>(b.expansions));
    if (a.status != b.status || std::abs(a.cost - b.cost) > 1e-9) ++mismatches;
    // M-JPS: a first search, then replans after small changes (a 3x3x3 box toggled away from
    // start and goal), each reported to the planner so its tables are kept elsewhere
    const auto first = mjps.search(g, s, e);
    mjps_first_ms.push_back(first.time_ms);
    mjps_first_expansions.push_back(static_cast<double>(first.expansions));
    for (int r = 0; r < 5; ++r) {
      const Index lo(20 + change_rng() % 60, change_rng() % 97, change_rng() % 27),
          hi = lo + Index(2, 2, 2);
      for (int z = lo.z(); z <= hi.z(); ++z)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int x = lo.x(); x <= hi.x(); ++x)
            g.setBlocked(Index(x, y, z), !g.blocked(Index(x, y, z)));
      // a replan's cost: bringing the tables up to date, then the search
      const auto t0 = std::chrono::steady_clock::now();
      mjps.mapChanged(g, lo, hi);
      const double update_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      mjps_update_ms.push_back(update_ms);
      const auto replan = mjps.search(g, s, e);
      mjps_replan_ms.push_back(update_ms + replan.time_ms);
      mjps_replan_expansions.push_back(static_cast<double>(replan.expansions));
    }
  }
  j["forest"] = {{"maps", 50},
                 {"grid", "100 x 100 x 30 voxels of 0.1 m, 28 pillars inflated by 0.29 m"},
                 {"cost_mismatches", mismatches},
                 {"astar_ms_median", sim::median(astar_ms)},
                 {"jps_ms_median", sim::median(jps_ms)},
                 {"jps_expansions_median", sim::median(jps_expansions)},
                 {"jps_over_astar", sim::median(jps_ms) / std::max(sim::median(astar_ms), 1e-9)},
                 {"mjps_first_ms_median", sim::median(mjps_first_ms)},
                 {"mjps_replan_ms_median", sim::median(mjps_replan_ms)},
                 {"mjps_update_ms_median", sim::median(mjps_update_ms)},
                 {"mjps_first_expansions_median", sim::median(mjps_first_expansions)},
                 {"mjps_replan_expansions_median", sim::median(mjps_replan_expansions)},
                 {"mjps_replan_speedup",
                  sim::median(mjps_first_ms) / std::max(sim::median(mjps_replan_ms), 1e-9)}};
  j["notes"] =
      "each problem searched once by A* and once by JPS in the same process; JPS keeps its run "
      "table across problems on the same map (the map does not change). Forest maps: A*, JPS "
      "and M-JPS objects live across maps (memory reused, as in flight), and each map is a new "
      "grid, so every first search starts from empty tables; M-JPS replans follow small "
      "changes reported with mapChanged(), and a replan's time includes that update "
      "(mjps_update_ms_median) and the search";

  return writeReport(json_path, j);
}

}  // namespace quadsim::bench
