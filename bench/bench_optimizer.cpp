// quadsim bench optimizer: cold-start plans from (0, 0, 1) to (7.5, 0, 1) through random
// cylinder patches, by each of the chosen local planners (front end + back end) on the same
// worlds.

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "bench/bench.hpp"
#include "planner/manager/planner.hpp"
#include "planner/search/astar.hpp"
#include "planner/search/mjps.hpp"
#include "sim/outputs.hpp"

namespace quadsim::bench {
namespace {

using planner::search::Grid3;
using planner::search::Index;

constexpr double kRes = 0.1;
const Eigen::Vector3d kOrigin(-1.0, -4.0, 0.0);  // grid corner: x -1..8.5, y -4..4, z 0..2.5

const planner::manager::GridFrame kFrame{kOrigin, kRes};
Eigen::Vector3d centre(const Index& i) { return kFrame.centre(i); }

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

double p90(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(0.9 * (v.size() - 1))];
}

}  // namespace

namespace {

// one solver over the trials of one density: the JSON entry of the density
nlohmann::json runDensity(int cylinders, int trials, const std::string& planner_name,
                          planner::optimize::Solver solver, double lambda_heur) {
  const Eigen::Vector3d start(0, 0, 1), goal(7.5, 0, 1);
  const double vmax = 2.0, amax = 3.0, ts = 0.2;
  std::mt19937_64 rng(1000 + cylinders);  // the same worlds for both solvers
  std::vector<double> frontend_ms, optimizer_ms, esdf_ms, plan_ms, iterations;
  std::map<std::string, int> failures;
  int successes = 0, first_attempt = 0, fed_back = 0, reallocated = 0, reoptimized = 0;
  // one planner for all trials, as in flight (the trajectory manager keeps one): its memory
  // is reused, but every trial's map is a new grid, so its tables start empty (cold start)
  planner::manager::LocalPlannerParams params;
  params.optimizer.max_velocity = vmax;
  params.optimizer.max_acceleration = amax;
  params.optimizer.solver = solver;
  params.knot_span = ts;
  params.frontend.lambda_heur = lambda_heur;
  const std::unique_ptr<planner::manager::Planner> planner =
      planner::manager::makePlanner(planner_name, params);
  for (int trial = 0; trial < trials; ++trial) {
    const Grid3 grid = patch(cylinders, rng);
    // a straight-line initial spline at 1.5 m/s from rest to rest (mjps: M-JPS, optimization
    // along its path, time reallocation, failures fed back; ego: rebound around the colliding
    // segments; eni: A* path then ESDF; ei: the straight line itself on the ESDF)
    std::vector<Eigen::Vector3d> line;
    const int n = static_cast<int>(std::ceil((goal - start).norm() / (1.5 * ts)));
    for (int k = 0; k <= n; ++k) line.push_back(start + (goal - start) * double(k) / n);
    const planner::trajectory::BoundaryState rest0{start, Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero()};
    const planner::trajectory::BoundaryState rest1{goal, Eigen::Vector3d::Zero(),
                                                   Eigen::Vector3d::Zero()};
    const auto r = planner->plan(grid, kFrame, rest0, rest1,
                                 planner::trajectory::fitBspline(line, ts, rest0, rest1));
    frontend_ms.push_back(r.frontend_ms);
    optimizer_ms.push_back(r.optimizer_ms);
    esdf_ms.push_back(r.esdf_ms);
    plan_ms.push_back(r.total_ms);
    iterations.push_back(r.iterations);
    if (r.attempts > 1) ++fed_back;            // mjps: the back end failed at least once, λ raised
    if (r.reallocations > 0) ++reallocated;    // time reallocated at least once
    if (r.reoptimizations > 0) ++reoptimized;  // ... and optimized again after one
    std::string failure = r.status == planner::manager::LocalPlanStatus::kSuccess
                              ? ""
                              : planner::manager::toString(r.status);
    // success: sampled every 0.01 s, collision-free on the inflated map and within 1.05x limits
    for (double t = 0; failure.empty() && t <= r.spline->duration(); t += 0.01) {
      if (grid.blocked(kFrame.toIndex(r.spline->position(t))))
        failure = "sampled_collision";
      else if (r.spline->velocity(t).cwiseAbs().maxCoeff() > 1.05 * vmax ||
               r.spline->acceleration(t).cwiseAbs().maxCoeff() > 1.05 * amax)
        failure = "sampled_limits";
    }
    if (failure.empty()) {
      ++successes;
      if (r.attempts == 1) ++first_attempt;  // ego: one optimization, as one EGO-Planner call
    } else {
      ++failures[failure];
    }
  }
  return {{"planner", planner_name},
          {"density", cylinders / 36.0},
          {"cylinders", cylinders},
          {"trials", trials},
          {"success_rate", double(successes) / trials},
          {"first_attempt_success_rate", double(first_attempt) / trials},
          {"failures", failures},
          {"iterations_median", sim::median(iterations)},
          {"feedback_rate", double(fed_back) / trials},
          {"reallocation_rate", double(reallocated) / trials},
          {"reoptimization_rate", double(reoptimized) / trials},
          {"frontend_ms_median", sim::median(frontend_ms)},
          {"frontend_ms_p90", p90(frontend_ms)},
          {"optimizer_ms_median", sim::median(optimizer_ms)},
          {"optimizer_ms_p90", p90(optimizer_ms)},
          {"esdf_ms_median", sim::median(esdf_ms)},
          {"plan_ms_median", sim::median(plan_ms)},
          {"plan_ms_p90", p90(plan_ms)}};
}

// the whole problem, start to goal, searched by A* and by M-JPS (its obstacle table built on each
// new grid, as in the local planner) on the worlds of runDensity(): the front ends compared on one
// and the same problem (the `ego` planner searches only round the colliding segments instead)
nlohmann::json runStartToEndSearch(int cylinders, int trials) {
  std::mt19937_64 rng(1000 + cylinders);  // the worlds of runDensity()
  planner::search::AStar astar;
  planner::search::MJps mjps{planner::search::MJpsParams{}};
  const Index s = kFrame.toIndex(Eigen::Vector3d(0, 0, 1)),
              g = kFrame.toIndex(Eigen::Vector3d(7.5, 0, 1));
  std::vector<double> astar_ms, mjps_ms, astar_exp, mjps_exp;
  for (int trial = 0; trial < trials; ++trial) {
    const Grid3 grid = patch(cylinders, rng);
    const auto a = astar.search(grid, s, g);
    const auto m = mjps.search(grid, s, g, planner::search::SearchParams{});
    astar_ms.push_back(a.time_ms);
    mjps_ms.push_back(m.time_ms);
    astar_exp.push_back(static_cast<double>(a.expansions));
    mjps_exp.push_back(static_cast<double>(m.expansions));
  }
  return {{"cylinders", cylinders},
          {"astar_ms_median", sim::median(astar_ms)},
          {"astar_ms_p90", p90(astar_ms)},
          {"astar_expansions_median", sim::median(astar_exp)},
          {"mjps_ms_median", sim::median(mjps_ms)},
          {"mjps_ms_p90", p90(mjps_ms)},
          {"mjps_expansions_median", sim::median(mjps_exp)}};
}

// the medians of `a` over those of `b`, per density (null where b's is 0: ei has no front end)
nlohmann::json ratios(const nlohmann::json& a, const nlohmann::json& b) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) {
    nlohmann::json r{{"cylinders", a[k]["cylinders"]}};
    for (const char* key : {"frontend_ms_median", "optimizer_ms_median", "plan_ms_median"}) {
      const double den = b[k][key].get<double>();
      r[key] = den > 0 ? nlohmann::json(a[k][key].get<double>() / den) : nlohmann::json();
    }
    r["success_rate_difference"] =
        a[k]["success_rate"].get<double>() - b[k]["success_rate"].get<double>();
    out.push_back(r);
  }
  return out;
}

}  // namespace

int runOptimizerBenchmark(const std::string& json_path, int trials,
                          const std::vector<std::string>& planners) {
  using planner::optimize::Solver;
  const double lambda_heur = planner::search::MJpsParams{}.lambda_heur;
  nlohmann::json by_planner = nlohmann::json::object(), gd = nlohmann::json::array(),
                 admissible = nlohmann::json::array();
  for (const std::string& name : planners) {
    nlohmann::json densities = nlohmann::json::array();
    for (int cylinders : {10, 20, 30}) {
      densities.push_back(runDensity(cylinders, trials, name, Solver::kLbfgs, lambda_heur));
      std::fprintf(stderr,
                   "[bench optimizer] %s, %d cylinders: success %.2f, plan median %.2f ms\n",
                   name.c_str(), cylinders, densities.back()["success_rate"].get<double>(),
                   densities.back()["plan_ms_median"].get<double>());
      if (name == "mjps") {
        // M-JPS with gradient descent, and with the front end at λ_Heur 2 (admissible at
        // λ = 0), on the same worlds
        gd.push_back(runDensity(cylinders, trials, name, Solver::kGradientDescent, lambda_heur));
        admissible.push_back(runDensity(cylinders, trials, name, Solver::kLbfgs, 2.0));
      }
    }
    by_planner[name] = densities;
  }
  nlohmann::json start_to_end = nlohmann::json::array();
  for (int cylinders : {10, 20, 30}) start_to_end.push_back(runStartToEndSearch(cylinders, trials));
  nlohmann::json j = preamble("optimizer");
  j["solver"] = planner::optimize::toString(Solver::kLbfgs);
  j["start_to_end_search"] = start_to_end;
  j["planners"] = by_planner;
  if (by_planner.contains("mjps")) {
    j["densities"] = by_planner["mjps"];
    j["gradient_descent"] = gd;
    j["lambda_heur_2"] = admissible;
    for (const std::string& name : planners)
      if (name != "mjps") j["mjps_over_" + name] = ratios(by_planner["mjps"], by_planner[name]);
  }
  j["setup"] =
      "0.1 m grid, cylinders r 0.25-0.55 m as seen (0.15-0.45 + 0.1 inflation) in x 1..7, y -3..3, "
      "ceiling 2.5 m; start (0,0,1), goal (7.5,0,1), from rest to rest; vmax 2 m/s, amax 3 m/s2; "
      "cold start: one planner per planner and density for all trials as in flight (memory "
      "reused), each trial's map a new grid, so the M-JPS tables start empty; the same worlds "
      "for every planner; straight-line initial spline at 1.5 m/s, 0.2 s knots; `planners`: "
      "each planner with its defaults (mjps: M-JPS + shortcuts, L-BFGS, time reallocation, up to "
      "4 attempts with λ fed back; ego: A* rebound pairs, EGO's terms and weights, restarts, time "
      "stretching; eni / ei: ESDF over the grid, Fast-Planner's terms, A* path / the straight "
      "line as initialization); `densities`: mjps; `gradient_descent`: mjps with Barzilai-"
      "Borwein gradient descent; `lambda_heur_2`: mjps with lambda_heur 2 from the first search; "
      "`mjps_over_X`: mjps medians / X's, success difference; `start_to_end_search`: A* and "
      "M-JPS (obstacle table included) from start to goal on the same worlds; "
      "first_attempt_success_rate: "
      "successes with one back-end attempt (ego: one optimization from the straight line, as one "
      "EGO-Planner call; its later attempts are its replanning's other initializations); "
      "success = sampled every 0.01 s "
      "collision-free on the inflated grid and within 1.05x the limits";
  return writeReport(json_path, j);
}

}  // namespace quadsim::bench
