// quadsim bench optimizer: cold-start plans from (0, 0, 1) to (7.5, 0, 1) through random
// cylinder patches, front end (M-JPS) + back end (B-spline optimizer + time reallocation).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bench/bench.hpp"
#include "planner/optimize/bspline_optimizer.hpp"
#include "planner/optimize/time_reallocation.hpp"
#include "planner/search/mjps.hpp"
#include "planner/search/path_postprocess.hpp"
#include "sim/outputs.hpp"

namespace quadsim::bench {
namespace {

using planner::search::Grid3;
using planner::search::Index;

constexpr double kRes = 0.1;
const Eigen::Vector3d kOrigin(-1.0, -4.0, 0.0);  // grid corner: x -1..8.5, y -4..4, z 0..2.5

Index toIndex(const Eigen::Vector3d& p) {
  return Index(static_cast<int>(std::floor((p.x() - kOrigin.x()) / kRes)),
               static_cast<int>(std::floor((p.y() - kOrigin.y()) / kRes)),
               static_cast<int>(std::floor((p.z() - kOrigin.z()) / kRes)));
}
Eigen::Vector3d centre(const Index& i) {
  return kOrigin + (i.cast<double>() + Eigen::Vector3d::Constant(0.5)) * kRes;
}

// cylinders as the planner sees them: true radius 0.15-0.45 m + 0.1 m inflation, full height,
// centres uniform in x 1..7, y -3..3, none within r + 0.6 m of start or goal; ceiling 2.5 m
Grid3 patch(int cylinders, std::mt19937_64& rng) {
  Grid3 g(Index(95, 80, 25));
  std::uniform_real_distribution<double> ux(1, 7), uy(-3, 3), ur(0.15, 0.45);
  for (int placed = 0; placed < cylinders;) {
    const Eigen::Vector2d c(ux(rng), uy(rng));
    const double r = ur(rng) + 0.1;
    if ((c - Eigen::Vector2d(0, 0)).norm() < r + 0.6 ||
        (c - Eigen::Vector2d(7.5, 0)).norm() < r + 0.6)
      continue;
    ++placed;
    for (int x = 0; x < 95; ++x)
      for (int y = 0; y < 80; ++y)
        if ((centre(Index(x, y, 0)).head<2>() - c).norm() <= r)
          for (int z = 0; z < 25; ++z) g.setBlocked(Index(x, y, z), true);
  }
  return g;
}

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

double p90(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(0.9 * (v.size() - 1))];
}

}  // namespace

int runOptimizerBenchmark(const std::string& json_path, int trials) {
  const Eigen::Vector3d start(0, 0, 1), goal(7.5, 0, 1);
  const double vmax = 2.0, amax = 3.0, ts = 0.2;
  nlohmann::json densities = nlohmann::json::array();
  for (int cylinders : {10, 20, 30}) {
    std::mt19937_64 rng(1000 + cylinders);
    std::vector<double> frontend_ms, optimizer_ms, plan_ms;
    int successes = 0;
    for (int trial = 0; trial < trials; ++trial) {
      const Grid3 grid = patch(cylinders, rng);
      auto occupied = [&](const Eigen::Vector3d& p) { return grid.blocked(toIndex(p)); };
      const auto t_plan = std::chrono::steady_clock::now();

      // front end: M-JPS on the inflated grid, shortcuts
      planner::search::MJps mjps;
      const auto r = mjps.search(grid, toIndex(start), toIndex(goal));
      std::vector<Eigen::Vector3d> guide;
      if (r.status == planner::search::SearchStatus::kFound)
        for (const Index& i : planner::search::shortcutPath(grid, r.path))
          guide.push_back(centre(i));
      frontend_ms.push_back(msSince(t_plan));

      // back end: a straight-line initial spline at 1.5 m/s, from rest to rest, optimized with
      // the front-end path as guide, then time reallocation (and one more optimization if the
      // reallocation was needed)
      const auto t_opt = std::chrono::steady_clock::now();
      std::vector<Eigen::Vector3d> line;
      const int n = static_cast<int>(std::ceil((goal - start).norm() / (1.5 * ts)));
      for (int k = 0; k <= n; ++k) line.push_back(start + (goal - start) * double(k) / n);
      const planner::trajectory::BoundaryState rest0{start, Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero()};
      const planner::trajectory::BoundaryState rest1{goal, Eigen::Vector3d::Zero(),
                                                     Eigen::Vector3d::Zero()};
      planner::trajectory::UniformBspline spline =
          planner::trajectory::fitBspline(line, ts, rest0, rest1);
      planner::optimize::OptimizerParams params;
      params.max_velocity = vmax;
      params.max_acceleration = amax;
      bool ok = !guide.empty();
      if (ok) {
        auto o = planner::optimize::optimizeBspline(spline, guide, occupied, params);
        spline = o.spline;
        planner::optimize::FeasibilityCheck check;
        spline = planner::optimize::makeFeasible(spline, vmax, amax, rest0, rest1, 5, &check);
        if (check.stretch > 1.0 || !check.feasible) {
          o = planner::optimize::optimizeBspline(spline, guide, occupied, params);
          spline = o.spline;
        }
      }
      optimizer_ms.push_back(msSince(t_opt));
      plan_ms.push_back(msSince(t_plan));

      // success: sampled every 0.01 s, collision-free on the inflated map and within 1.05x limits
      for (double t = 0; ok && t <= spline.duration(); t += 0.01) {
        ok = !occupied(spline.position(t)) &&
             spline.velocity(t).cwiseAbs().maxCoeff() <= 1.05 * vmax &&
             spline.acceleration(t).cwiseAbs().maxCoeff() <= 1.05 * amax;
      }
      successes += ok;
    }
    std::fprintf(stderr, "[bench optimizer] %d cylinders: %d/%d\n", cylinders, successes, trials);
    densities.push_back({{"density", cylinders / 36.0},
                         {"cylinders", cylinders},
                         {"trials", trials},
                         {"success_rate", double(successes) / trials},
                         {"frontend_ms_median", sim::median(frontend_ms)},
                         {"frontend_ms_p90", p90(frontend_ms)},
                         {"optimizer_ms_median", sim::median(optimizer_ms)},
                         {"optimizer_ms_p90", p90(optimizer_ms)},
                         {"plan_ms_median", sim::median(plan_ms)},
                         {"plan_ms_p90", p90(plan_ms)}});
  }
  nlohmann::json j = preamble("optimizer");
  j["densities"] = densities;
  j["setup"] =
      "0.1 m grid, cylinders r 0.25-0.55 m as seen (0.15-0.45 + 0.1 inflation) in x 1..7, y -3..3, "
      "ceiling 2.5 m; "
      "start (0,0,1), goal (7.5,0,1); vmax 2 m/s, amax 3 m/s2; M-JPS + shortcuts, straight-line "
      "initial spline "
      "(0.2 s knots), L-BFGS, time reallocation";
  return writeReport(json_path, j);
}

}  // namespace quadsim::bench
