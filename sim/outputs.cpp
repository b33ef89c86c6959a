#include "sim/outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <stdexcept>

#include "worlds/yaml_util.hpp"

namespace quadsim::sim {
namespace {

// JSON has no infinity: a clearance with no obstacle in the world is written as null
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

std::ofstream openOut(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  return out;
}

void closeOut(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace

nlohmann::json summaryJson(const FlightResult& r, const RunInfo& info) {
  nlohmann::json j;
  j["success"] = r.success;
  j["failure_reason"] = toString(r.failure_reason);
  j["world"] = info.world_file;
  j["reference"] = info.reference;
  if (!info.planner.empty()) j["planner"] = info.planner;
  j["seed"] = info.seed;
  j["sim_time_s"] = r.sim_time_s;
  j["flight_time_s"] = r.flight_time_s;
  j["tracking_rms_m"] = r.tracking_rms_m;
  j["tracking_max_m"] = r.tracking_max_m;
  j["min_clearance_m"] = number(r.min_clearance_m);
  j["min_clearance_obstacle"] = r.min_clearance_obstacle;
  j["collided"] = r.collided;
  j["collision_with"] = r.collision_with;
  j["collision_time_s"] = r.collided ? nlohmann::json(r.collision_time_s) : nlohmann::json();
  j["max_speed_mps"] = r.max_speed_mps;
  j["avg_speed_mps"] = r.avg_speed_mps;
  j["path_length_m"] = r.path_length_m;
  j["mission_time_s"] = r.mission_time_s;
  j["avg_mission_speed_mps"] = r.avg_mission_speed_mps;
  j["time_braking_s"] = r.time_braking_s;
  j["time_holding_s"] = r.time_holding_s;
  j["time_below_half_speed_s"] = r.time_below_half_speed_s;
  j["longest_hold_s"] = r.longest_hold_s;
  j["final_position"] = {r.final_position.x(), r.final_position.y(), r.final_position.z()};
  if (r.out_of_bounds_time_s >= 0) {
    j["out_of_bounds_time_s"] = r.out_of_bounds_time_s;
    j["out_of_bounds_position"] = {r.out_of_bounds_position.x(), r.out_of_bounds_position.y(),
                                   r.out_of_bounds_position.z()};
  }
  j["events"] = r.events.size();
  // fault models (faults.*): how far the position estimate strayed, odometry jumps
  j["estimate_error_max_m"] = r.estimate_error_max_m;
  j["odometry_jumps"] = r.odometry_jumps;
  // the columns of the paper's Table I (planner figures are 0 without the autonomous mission)
  j["failure_detail"] = r.failure_detail;
  j["replans"] = r.replans;
  j["emergency_stops"] = r.emergency_stops;
  j["margin_keeps"] = r.margin_keeps;
  j["frontend_ms_median"] = median(r.frontend_ms);
  j["optimize_ms_median"] = median(r.optimizer_ms);
  j["replan_ms_median"] = median(r.replan_ms);
  // the search grid kept across plans (planner.grid_slack_m), and with it M-JPS's tables
  j["local_plans"] = r.local_plans;
  j["grid_reuse_share"] =
      r.local_plans > 0 ? static_cast<double>(r.grid_reuses) / static_cast<double>(r.local_plans)
                        : 0.0;
  j["jps_runs_computed_median"] = median(r.runs_computed);
  j["mapping_ms_median"] = median(r.map_integrate_ms);
  // the distance field's time per plan (ESDF planners only, 0 for the others): the mapping time
  // of the paper's Table I
  j["esdf_ms_median"] = median(r.esdf_ms);
  return j;
}

nlohmann::json timingJson(const FlightResult& r) {
  return {{"wall_time_s", r.wall_time_s},
          {"sim_time_s", r.sim_time_s},
          {"real_time_factor", r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0}};
}

void makeDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create directory: " + ec.message());
}

extern const char* const kBuildCommit;  // build_commit.cpp, generated at every build

std::string sourceCommit() { return kBuildCommit; }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(v.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(rank));
  const size_t above = std::min(below + 1, v.size() - 1);
  return v[below] + (rank - static_cast<double>(below)) * (v[above] - v[below]);
}

void writeJson(const std::string& path, const nlohmann::json& json) {
  std::ofstream out = openOut(path);
  out << json.dump(2) << "\n";
  closeOut(out, path);
}

void writeTimeline(const std::string& path, const FlightResult& r) {
  std::ofstream out = openOut(path);
  out << "t,state,x,y,z,vx,vy,vz,ref_x,ref_y,ref_z,roll_deg,pitch_deg,yaw_deg,tracking_error_m,"
         "clearance_m";
  const size_t rotors = r.timeline.empty() ? 0 : r.timeline.front().thrusts.size();
  for (size_t i = 0; i < rotors; ++i) out << ",thrust" << i << "_n";
  out << "\n" << std::setprecision(6) << std::fixed;
  for (const TimelineRow& row : r.timeline) {
    out << row.time << "," << controllers::toString(row.state);
    for (const auto* v : {&row.position, &row.velocity, &row.reference, &row.rpy_deg})
      out << "," << v->x() << "," << v->y() << "," << v->z();
    out << "," << row.tracking_error << ",";
    if (std::isfinite(row.clearance)) out << row.clearance;
    for (double f : row.thrusts) out << "," << f;
    out << "\n";
  }
  closeOut(out, path);
}

void writeEvents(const std::string& path, const FlightResult& r) {
  std::ofstream out = openOut(path);
  for (const controllers::FlightEvent& e : r.events) {
    nlohmann::json j{{"t", e.time},
                     {"type", e.accepted ? "transition" : "refused_transition"},
                     {"from", controllers::toString(e.from)},
                     {"to", controllers::toString(e.to)},
                     {"reason", e.reason}};
    out << j.dump() << "\n";
  }
  for (const FlightResult::PlannerEvent& e : r.planner_events) {
    nlohmann::json j{{"t", e.time},
                     {"type", "planner"},
                     {"outcome", e.outcome},
                     {"detail", e.detail},
                     {"collision_ahead_t", e.collision_time},
                     {"position", {e.position.x(), e.position.y(), e.position.z()}},
                     {"attempts", e.attempts},
                     {"update_ms", e.update_ms}};
    if (e.planned) {
      j["plan_from"] = {e.plan_from.x(), e.plan_from.y(), e.plan_from.z()};
      j["plan_to"] = {e.plan_to.x(), e.plan_to.y(), e.plan_to.z()};
      j["guide_length_m"] = e.guide_length_m;
    }
    out << j.dump() << "\n";
  }
  if (r.out_of_bounds_time_s >= 0) {
    const Eigen::Vector3d& p = r.out_of_bounds_position;
    out << nlohmann::json{{"t", r.out_of_bounds_time_s},
                          {"type", "out_of_bounds"},
                          {"position", {p.x(), p.y(), p.z()}}}
               .dump()
        << "\n";
  }
  if (r.collided) {
    out << nlohmann::json{{"t", r.collision_time_s},
                          {"type", "collision"},
                          {"with", r.collision_with}}
               .dump()
        << "\n";
  }
  closeOut(out, path);
}

}  // namespace quadsim::sim
