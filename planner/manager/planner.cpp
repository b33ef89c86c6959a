#include "planner/manager/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "planner/manager/ego_planner.hpp"
#include "planner/manager/esdf_planner.hpp"
#include "planner/manager/mjps_planner.hpp"
#include "planner/manager/planner_tools.hpp"
#include "planner/optimize/baseline_solver.hpp"
#include "planner/optimize/time_reallocation.hpp"
#include "planner/search/path_postprocess.hpp"

namespace quadsim::planner::manager {

using search::Index;

namespace {
// std::floor then the cast, without the library's handling of values beyond the int range
// (which the cast leaves undefined anyway): the same result for every finite value in range
inline int floorToInt(double x) {
  int i = static_cast<int>(x);
  if (x < i && i > std::numeric_limits<int>::min()) --i;
  return i;
}

// the registry: the built-in planners first, then those registered by the program
std::mutex registry_mutex;
std::vector<PlannerInfo>& registry() {
  static std::vector<PlannerInfo> planners{
      {"mjps",
       "M-JPS front end + safety-zero-point B-spline back end with feedback (the paper's method)",
       [](const LocalPlannerParams& p) { return std::make_unique<MJpsPlanner>(p); }},
      {"ego", "EGO-Planner: A* rebound guide pairs around colliding segments, no ESDF",
       [](const LocalPlannerParams& p) { return std::make_unique<EgoPlanner>(p); }},
      {"eni", "ESDF-based optimization initialized from a collision-free A* path",
       [](const LocalPlannerParams& p) {
         return std::make_unique<EsdfPlanner>(EsdfInit::kCollisionFree, p);
       }},
      {"ei", "ESDF-based optimization initialized from the colliding trajectory",
       [](const LocalPlannerParams& p) {
         return std::make_unique<EsdfPlanner>(EsdfInit::kCollisionBased, p);
       }},
  };
  return planners;
}
}  // namespace

search::Index GridFrame::toIndex(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d v = (p - origin) / resolution;
  return Index(floorToInt(v.x()), floorToInt(v.y()), floorToInt(v.z()));
}

Eigen::Vector3d GridFrame::centre(const search::Index& i) const {
  return origin + (i.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution;
}

const char* toString(LocalPlanStatus s) {
  switch (s) {
    case LocalPlanStatus::kSuccess:
      return "success";
    case LocalPlanStatus::kStartOccupied:
      return "start_occupied";
    case LocalPlanStatus::kGoalOccupied:
      return "goal_occupied";
    case LocalPlanStatus::kNoPath:
      return "no_path";
    case LocalPlanStatus::kCollision:
      return "collision";
    case LocalPlanStatus::kInfeasible:
      return "infeasible";
  }
  return "unknown";
}

void registerPlanner(PlannerInfo info) {
  const bool well_formed =
      !info.name.empty() && std::all_of(info.name.begin(), info.name.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
      });
  if (!well_formed)
    throw std::invalid_argument("planner registry: name '" + info.name +
                                "' must be non-empty and of [a-z0-9_]");
  if (!info.make)
    throw std::invalid_argument("planner registry: '" + info.name + "' has no factory");
  std::lock_guard<std::mutex> lock(registry_mutex);
  for (const PlannerInfo& p : registry())
    if (p.name == info.name)
      throw std::invalid_argument("planner registry: '" + info.name + "' is already registered");
  registry().push_back(std::move(info));
}

std::vector<PlannerInfo> registeredPlanners() {
  std::lock_guard<std::mutex> lock(registry_mutex);
  return registry();
}

std::string plannerNameList() {
  std::string list;
  for (const PlannerInfo& p : registeredPlanners()) list += (list.empty() ? "" : ", ") + p.name;
  return list;
}

bool isRegisteredPlanner(const std::string& name) {
  for (const PlannerInfo& p : registeredPlanners())
    if (p.name == name) return true;
  return false;
}

std::unique_ptr<Planner> makePlanner(const std::string& name, const LocalPlannerParams& params) {
  for (const PlannerInfo& p : registeredPlanners())
    if (p.name == name) return p.make(params);
  throw std::invalid_argument("unknown planner '" + name + "' (registered: " + plannerNameList() +
                              ")");
}

void describeFields(LocalPlannerParams& p, FieldList& f) {
  f.group("frontend", p.frontend);
  f.group("search", p.search);
  f.group("optimizer", p.optimizer);
  f.group("ego", p.ego);
  f.group("esdf", p.esdf);
  f.number("knot_span_s", p.knot_span, 0.02, 2, "s, B-spline knot span t_s");
  f.number("reference_speed", p.reference_speed, 0.05, 1,
           "fraction of the speed limit for initial guesses");
  f.integer("max_attempts", p.max_attempts, 1, 20,
            "back-end attempts per plan (λ raised after each failure)");
  f.integer("max_reallocations", p.max_reallocations, 0, 20, "time reallocations per attempt");
  f.number("reallocation_tolerance_m", p.reallocation_tolerance, 0, 1,
           "m a reallocation may move the trajectory without a re-optimization");
}

// ---- building blocks (planner_tools.hpp) ----------------------------------------------------

void validateShared(const LocalPlannerParams& p, const std::string& who) {
  checkFields(p, who);
  if (!(p.optimizer.max_velocity > 0 && p.optimizer.max_acceleration > 0))
    throw InputError(who + ": velocity and acceleration limits must be > 0");
}

trajectory::UniformBspline splineAlongPath(const std::vector<Eigen::Vector3d>& path, double speed,
                                           double ts, const trajectory::BoundaryState& start,
                                           const trajectory::BoundaryState& end) {
  double length = 0;
  for (size_t k = 0; k + 1 < path.size(); ++k) length += (path[k + 1] - path[k]).norm();
  const int segments = std::max(3, static_cast<int>(std::ceil(length / (speed * ts))));
  std::vector<Eigen::Vector3d> points;
  size_t k = 0;
  double before = 0;  // arc length at path[k]
  for (int s = 0; s <= segments; ++s) {
    const double at = length * s / segments;
    while (k + 2 < path.size() && before + (path[k + 1] - path[k]).norm() < at) {
      before += (path[k + 1] - path[k]).norm();
      ++k;
    }
    const double leg = path.size() > 1 ? (path[k + 1] - path[k]).norm() : 0.0;
    const double u = leg > 0 ? std::clamp((at - before) / leg, 0.0, 1.0) : 0.0;
    points.push_back(path.size() > 1 ? Eigen::Vector3d(path[k] + u * (path[k + 1] - path[k]))
                                     : path.front());
  }
  points.front() = start.position;
  points.back() = end.position;
  return trajectory::fitBspline(points, ts, start, end);
}

optimize::OccupiedFn occupiedOn(const search::Grid3& grid, const GridFrame& frame) {
  return [&grid, frame](const Eigen::Vector3d& p) { return grid.blocked(frame.toIndex(p)); };
}

std::optional<LocalPlanStatus> endsBlocked(const search::Grid3& grid, const GridFrame& frame,
                                           const trajectory::BoundaryState& start,
                                           const trajectory::BoundaryState& end) {
  if (grid.blocked(frame.toIndex(start.position))) return LocalPlanStatus::kStartOccupied;
  if (grid.blocked(frame.toIndex(end.position))) return LocalPlanStatus::kGoalOccupied;
  return std::nullopt;
}

std::vector<Eigen::Vector3d> gridPath(search::AStar& astar, const search::Grid3& grid,
                                      const GridFrame& frame, const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b, const search::SearchParams& params,
                                      double* ms) {
  const auto t0 = std::chrono::steady_clock::now();
  const search::SearchResult r = astar.search(grid, frame.toIndex(a), frame.toIndex(b), params);
  std::vector<Eigen::Vector3d> path;
  if (r.status == search::SearchStatus::kFound) {
    for (const Index& i : search::shortcutPath(grid, r.path)) path.push_back(frame.centre(i));
    path.front() = a;
    path.back() = b;
  }
  if (ms)
    *ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return path;
}

bool splineClear(const trajectory::UniformBspline& spline, const search::Grid3& grid,
                 const GridFrame& frame, double step) {
  return !optimize::baselineCollides(spline.controlPoints(), occupiedOn(grid, frame), step);
}

bool stretchUntilFeasible(trajectory::UniformBspline& spline,
                          const trajectory::BoundaryState& start,
                          const trajectory::BoundaryState& end, const LocalPlannerParams& params,
                          const std::function<bool(const trajectory::UniformBspline&)>& clear,
                          const std::function<bool(trajectory::UniformBspline&)>& reoptimize,
                          LocalPlanResult& r) {
  const double vmax = params.optimizer.max_velocity, amax = params.optimizer.max_acceleration;
  optimize::FeasibilityCheck check = optimize::checkFeasibility(spline, vmax, amax);
  for (int k = 0; k < params.max_reallocations && !check.feasible; ++k) {
    ++r.reallocations;
    spline = optimize::rescaleTime(spline, check.stretch * 1.001, start, end);
    if (!clear(spline)) {
      ++r.reoptimizations;
      if (!reoptimize(spline)) return false;
    }
    check = optimize::checkFeasibility(spline, vmax, amax);
  }
  return check.feasible;
}

LocalPlanStatus optimizeAndStretch(trajectory::UniformBspline& spline,
                                   const trajectory::BoundaryState& start,
                                   const trajectory::BoundaryState& end,
                                   const LocalPlannerParams& params, const search::Grid3& grid,
                                   const GridFrame& frame,
                                   const std::function<bool(trajectory::UniformBspline&)>& optimize,
                                   LocalPlanResult& r) {
  const double step = params.optimizer.guide_step;
  bool clear = optimize(spline);
  bool feasible = false;
  if (clear)
    feasible = stretchUntilFeasible(
        spline, start, end, params,
        [&](const trajectory::UniformBspline& s) { return splineClear(s, grid, frame, step); },
        [&](trajectory::UniformBspline& s) { return clear = optimize(s); }, r);
  r.spline = spline;
  return !clear     ? LocalPlanStatus::kCollision
         : feasible ? LocalPlanStatus::kSuccess
                    : LocalPlanStatus::kInfeasible;
}

}  // namespace quadsim::planner::manager
