#include "planner/manager/trajectory_manager.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

namespace quadsim::planner::manager {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

class PolynomialPiece final : public TrajectoryPiece {
 public:
  explicit PolynomialPiece(trajectory::PiecewisePolynomial p) : p_(std::move(p)) {}
  double duration() const override { return p_.duration(); }
  Eigen::Vector3d evaluate(double t, int order) const override { return p_.evaluate(t, order); }

 private:
  trajectory::PiecewisePolynomial p_;
};

class BsplinePiece final : public TrajectoryPiece {
 public:
  explicit BsplinePiece(trajectory::UniformBspline s) : s_(std::move(s)) {}
  double duration() const override { return s_.duration(); }
  Eigen::Vector3d evaluate(double t, int order) const override { return s_.evaluate(t, order); }

 private:
  trajectory::UniformBspline s_;
};

// per-axis quintic from (p0, v0, a0) to (p1, 0, 0) over T, then held
class QuinticPiece final : public TrajectoryPiece {
 public:
  QuinticPiece(const trajectory::BoundaryState& s, const Eigen::Vector3d& p1, double T) : T_(T) {
    const Eigen::Vector3d p0 = s.position, v0 = s.velocity, a0 = s.acceleration;
    c_[0] = p0;
    c_[1] = v0;
    c_[2] = a0 / 2;
    c_[3] = (20 * (p1 - p0) - 12 * v0 * T - 3 * a0 * T * T) / (2 * std::pow(T, 3));
    c_[4] = (30 * (p0 - p1) + 16 * v0 * T + 3 * a0 * T * T) / (2 * std::pow(T, 4));
    c_[5] = (12 * (p1 - p0) - 6 * v0 * T - a0 * T * T) / (2 * std::pow(T, 5));
  }
  double duration() const override { return T_; }
  Eigen::Vector3d evaluate(double t, int order) const override {
    t = std::clamp(t, 0.0, T_);
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    for (int j = order; j < 6; ++j) {
      double f = 1;
      for (int k = 0; k < order; ++k) f *= j - k;
      r += c_[j] * f * std::pow(t, j - order);
    }
    return r;
  }

 private:
  Eigen::Vector3d c_[6];
  double T_;
};

class HoldPiece final : public TrajectoryPiece {
 public:
  HoldPiece(const Eigen::Vector3d& p, double d) : p_(p), d_(d) {}
  double duration() const override { return d_; }
  Eigen::Vector3d evaluate(double, int order) const override {
    return order == 0 ? p_ : Eigen::Vector3d::Zero();
  }

 private:
  Eigen::Vector3d p_;
  double d_;
};

// unknown space near the vehicle counts as blocked: in the shell between unknown_clear_m and
// unknown_near_m of `at` (the space the camera should have seen), where unknown space lies
// within unknown_radius_m (in whole voxels along every axis) of a point's voxel
class UnknownNearVehicleView final : public NearPointView {
 public:
  UnknownNearVehicleView(const MapView& raw, const Eigen::Vector3d& at, const ManagerParams& p)
      : NearPointView(raw, at, p.unknown_near_m),
        at_(at),
        near2_(p.unknown_near_m * p.unknown_near_m),
        clear2_(p.unknown_clear_m * p.unknown_clear_m),
        reach_(p.unknown_radius_m > 0
                   ? static_cast<int>(std::ceil(p.unknown_radius_m / raw.resolution() - 1e-9))
                   : 0),
        voxels_{raw.origin(), raw.resolution()} {}

  bool blocked(const Eigen::Vector3d& p) const override {
    return inner().blocked(p) || (inShell(p) && unknownNear(p));
  }
  bool blockedNearer(const Eigen::Vector3d& p, double clearance) const override {
    return inner().blockedNearer(p, clearance) || (inShell(p) && unknownNear(p));
  }

 protected:
  // the rule with unknown() read in bulk (over the box grown by the reach, then dilated by a
  // cube of that reach, one axis at a time): free voxels in the shell with unknown space near
  bool patch(const GridFrame& frame, const search::Index& size, const search::Index& lo,
             const search::Index& hi, std::uint8_t* cells) const override {
    const int reach = reach_;
    const search::Index g = search::Index::Constant(reach);
    const search::Index n = hi - lo + search::Index::Ones() + 2 * g;
    std::vector<std::uint8_t> unknown(static_cast<size_t>(n.prod()));
    const search::Index first = firstVoxel(frame) + lo - g;
    inner().unknownBox(GridFrame{origin() + first.cast<double>() * resolution(), resolution()}, n,
                       unknown.data());
    if (reach > 0) {
      std::vector<std::uint8_t> line;
      const long stride[3] = {1, n.x(), static_cast<long>(n.x()) * n.y()};
      for (int axis = 0; axis < 3; ++axis) {
        const int len = n[axis];
        line.resize(static_cast<size_t>(len));
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        for (int j = 0; j < n[a2]; ++j)
          for (int i = 0; i < n[a1]; ++i) {
            std::uint8_t* base = unknown.data() + i * stride[a1] + j * stride[a2];
            for (int k = 0; k < len; ++k) line[static_cast<size_t>(k)] = base[k * stride[axis]];
            for (int k = 0; k < len; ++k) {
              std::uint8_t any = 0;
              for (int d = std::max(0, k - reach); d <= std::min(len - 1, k + reach); ++d)
                any |= line[static_cast<size_t>(d)];
              base[k * stride[axis]] = any;
            }
          }
      }
    }
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          std::uint8_t& c = cells[static_cast<size_t>(x) +
                                  static_cast<size_t>(size.x()) *
                                      (static_cast<size_t>(y) + static_cast<size_t>(size.y()) * z)];
          const size_t k =
              static_cast<size_t>(x - lo.x() + reach) +
              static_cast<size_t>(n.x()) * (static_cast<size_t>(y - lo.y() + reach) +
                                            static_cast<size_t>(n.y()) * (z - lo.z() + reach));
          if (!c && unknown[k] && inShell(frame.centre(search::Index(x, y, z)))) c = 1;
        }
    return true;
  }

 private:
  bool inShell(const Eigen::Vector3d& p) const {
    const double d2 = (p - at_).squaredNorm();
    return d2 <= near2_ && d2 > clear2_;
  }
  bool unknownNear(const Eigen::Vector3d& p) const {
    if (reach_ == 0) return inner().unknown(p);
    const search::Index voxel = voxels_.toIndex(p);
    for (int dz = -reach_; dz <= reach_; ++dz)
      for (int dy = -reach_; dy <= reach_; ++dy)
        for (int dx = -reach_; dx <= reach_; ++dx)
          if (inner().unknown(voxels_.centre(voxel + search::Index(dx, dy, dz)))) return true;
    return false;
  }

  Eigen::Vector3d at_;
  double near2_, clear2_;
  int reach_;
  GridFrame voxels_;
};

// a vehicle at `at` inside the inflated map (after braking near an obstacle, or a map that grew
// around it) may leave it: within start_clear_m of `at` only points closer to the obstacle than
// `at` count as blocked (with clearances; without, none)
class EscapeView final : public NearPointView {
 public:
  EscapeView(const MapView& inner, const Eigen::Vector3d& at, double reach)
      : NearPointView(inner, at, reach),
        at_(at),
        reach_(reach),
        // distances are between voxel centres, so that of `at` is its voxel's: points as far
        // as that (moving along the obstacle) are free, nearer ones blocked; no slack, or
        // successive replans could creep ever closer
        depth_(inner.knowsClearance() ? inner.clearance(at) - 1e-9 : 0) {}

  bool blocked(const Eigen::Vector3d& p) const override {
    if (!inner().knowsClearance()) return inner().blocked(p) && (p - at_).norm() > reach_;
    return inner().blocked(p) && ((p - at_).norm() > reach_ || inner().clearance(p) < depth_);
  }
  bool blockedNearer(const Eigen::Vector3d& p, double clearance) const override {
    return blocked(p) && inner().blockedNearer(p, clearance);
  }

 private:
  Eigen::Vector3d at_;
  double reach_, depth_;
};

}  // namespace

const char* toString(PieceKind k) {
  switch (k) {
    case PieceKind::kGlobal:
      return "global";
    case PieceKind::kLocal:
      return "local";
    case PieceKind::kBrake:
      return "brake";
    case PieceKind::kHold:
      return "hold";
  }
  return "unknown";
}

const char* toString(UpdateDetail d) {
  switch (d) {
    case UpdateDetail::kNone:
    case UpdateDetail::kPlanStatus:
      return "";
    case UpdateDetail::kHeldTrajectoryBlocked:
      return "held_trajectory_blocked";
    case UpdateDetail::kGoalBlocked:
      return "goal_blocked";
    case UpdateDetail::kTooClose:
      return "too_close";
  }
  return "?";
}

std::string UpdateReport::detailText() const {
  if (detail == UpdateDetail::kPlanStatus) return plan ? toString(plan->status) : "";
  return toString(detail);
}

const char* toString(UpdateOutcome o) {
  switch (o) {
    case UpdateOutcome::kClear:
      return "clear";
    case UpdateOutcome::kReplanned:
      return "replanned";
    case UpdateOutcome::kReplanFailed:
      return "replan_failed";
    case UpdateOutcome::kEmergencyStop:
      return "emergency_stop";
    case UpdateOutcome::kKeptInMargin:
      return "kept_in_margin";
    case UpdateOutcome::kResumed:
      return "resumed";
    case UpdateOutcome::kRepositioned:
      return "repositioned";
    case UpdateOutcome::kHolding:
      return "holding";
  }
  return "unknown";
}

std::shared_ptr<const TrajectoryPiece> makePiece(const trajectory::PiecewisePolynomial& p) {
  return std::make_shared<PolynomialPiece>(p);
}
std::shared_ptr<const TrajectoryPiece> makePiece(const trajectory::UniformBspline& s) {
  return std::make_shared<BsplinePiece>(s);
}
std::shared_ptr<const TrajectoryPiece> makeHold(const Eigen::Vector3d& p, double duration) {
  return std::make_shared<HoldPiece>(p, duration);
}

namespace {

// adds the times of `earlier`, a plan tried before `r` for the same part, to r's
void addTimes(LocalPlanResult& r, const LocalPlanResult& earlier) {
  r.frontend_ms += earlier.frontend_ms;
  r.optimizer_ms += earlier.optimizer_ms;
  r.total_ms += earlier.total_ms;
  r.runs_computed += earlier.runs_computed;
}

std::shared_ptr<const TrajectoryPiece> brakeWithin(const trajectory::BoundaryState& s,
                                                   double max_accel, double z_min, double z_max) {
  double T = std::max(0.3, 1.5 * s.velocity.norm() / max_accel + 0.1);
  // the brake starts with the current acceleration, which may exceed max_accel (per-axis
  // limits allow up to √3 times it): the limit checked is the larger of the two
  const double limit = std::max(max_accel, s.acceleration.norm()) * 1.0001;
  for (int round = 0; round < 20; ++round) {
    // stop where constant deceleration would: p + v T / 2 (+ the acceleration's share)
    Eigen::Vector3d p1 = s.position + s.velocity * T / 2 + s.acceleration * T * T / 12;
    p1.z() = std::clamp(p1.z(), std::min(z_min, s.position.z()), std::max(z_max, s.position.z()));
    auto q = std::make_shared<QuinticPiece>(s, p1, T);
    double a = 0;
    for (double t = 0; t <= T; t += T / 50) a = std::max(a, q->evaluate(t, 2).norm());
    if (a <= limit || round == 19) return q;
    T *= 1.15;
  }
  return nullptr;  // not reached
}

}  // namespace

std::shared_ptr<const TrajectoryPiece> makeBrake(
    const trajectory::BoundaryState& s, double max_accel, double z_min, double z_max,
    const std::function<bool(const Eigen::Vector3d&)>& blocked) {
  std::shared_ptr<const TrajectoryPiece> q;
  for (double factor : {1.0, 1.35, 1.7}) {
    q = brakeWithin(s, factor * max_accel, z_min, z_max);
    if (!blocked) return q;
    bool free = true;
    for (int k = 1; k <= 40 && free; ++k) free = !blocked(q->evaluate(q->duration() * k / 40, 0));
    if (free) return q;
  }
  return q;
}

// ---- Timeline -------------------------------------------------------------------------------

void Timeline::append(std::shared_ptr<const TrajectoryPiece> source, PieceKind kind, double offset,
                      double length) {
  const double start = endTime();
  const double len = length >= 0 ? length : source->duration() - offset;
  pieces_.push_back(TimelinePiece{start, start + len, std::move(source), offset, kind});
}

void Timeline::setStart(double t0) {
  const double shift = t0 - startTime();
  for (auto& p : pieces_) {
    p.start += shift;
    p.end += shift;
  }
}

void Timeline::replace(double from, double to, std::shared_ptr<const TrajectoryPiece> source,
                       PieceKind kind) {
  std::vector<TimelinePiece> out;
  for (const TimelinePiece& p : pieces_) {
    if (p.end <= from) {
      out.push_back(p);
    } else if (p.start < from) {
      TimelinePiece cut = p;
      cut.end = from;
      out.push_back(cut);
    }
  }
  const double length = source->duration();
  out.push_back(TimelinePiece{from, from + length, source, 0.0, kind});
  if (std::isfinite(to)) {
    const double shift = length - (to - from);
    for (const TimelinePiece& p : pieces_) {
      if (p.end <= to) continue;
      TimelinePiece moved = p;
      if (moved.start < to) {
        moved.offset += to - moved.start;
        moved.start = to;
      }
      moved.start += shift;
      moved.end += shift;
      out.push_back(moved);
    }
  }
  pieces_ = std::move(out);
}

std::vector<TimelinePiece> Timeline::tail(double from) const {
  std::vector<TimelinePiece> out;
  for (const TimelinePiece& p : pieces_) {
    if (p.end <= from) continue;
    TimelinePiece cut = p;
    if (cut.start < from) {
      cut.offset += from - cut.start;
      cut.start = from;
    }
    out.push_back(cut);
  }
  return out;
}

void Timeline::appendPieces(const std::vector<TimelinePiece>& pieces, double at) {
  if (pieces.empty()) return;
  const double shift = at - pieces.front().start;
  for (TimelinePiece p : pieces) {
    p.start += shift;
    p.end += shift;
    pieces_.push_back(p);
  }
}

Eigen::Vector3d Timeline::evaluate(double t, int order) const {
  if (pieces_.empty()) return Eigen::Vector3d::Zero();
  if (t >= pieces_.back().end) {
    const TimelinePiece& p = pieces_.back();
    return order == 0 ? p.source->evaluate(p.offset + (p.end - p.start), 0)
                      : Eigen::Vector3d::Zero();
  }
  const TimelinePiece& p = pieceAt(t);
  return p.source->evaluate(p.offset + std::max(0.0, t - p.start), order);
}

const TimelinePiece& Timeline::pieceAt(double t) const {
  // the last piece starting at or before t, else the first (pieces are few: linear search
  // from the back)
  for (auto it = pieces_.rbegin(); it != pieces_.rend(); ++it)
    if (it->start <= t) return *it;
  return pieces_.front();
}

PieceKind Timeline::kindAt(double t) const {
  return pieces_.empty() ? PieceKind::kGlobal : pieceAt(t).kind;
}

// ---- TrajectoryManager ----------------------------------------------------------------------

void describeFields(ManagerParams& p, FieldList& f) {
  std::vector<std::string> names;
  for (const PlannerInfo& info : registeredPlanners()) names.push_back(info.name);
  f.choice("name", p.name, names,
           "local planner of the autonomous mission (see `quadsim fly --planner`)");
  f.group("local", p.local);
  f.number("horizon_s", p.horizon_s, 0.5, 30, "s of trajectory ahead checked against the map");
  f.number("check_step_s", p.check_step_s, 0.001, 1,
           "s between the samples of a trajectory checked against the map");
  f.number("lead_s", p.lead_s, 0, 2, "s: a replaced part starts this far ahead");
  f.number("margin_before_s", p.margin_before_s, 0, 5,
           "s of free trajectory kept before a collision");
  f.number("margin_after_s", p.margin_after_s, 0, 5, "s of free trajectory required after it");
  f.number("emergency_time_s", p.emergency_time_s, 0, 10,
           "s: brake when no plan exists and the collision is this close");
  f.number("brake_clearance_m", p.brake_clearance_m, 0.05, 5,
           "m: ... and the trajectory comes this near an occupied voxel (or into unknown space "
           "or out of bounds); through the inflation beyond it the trajectory is kept");
  f.number("box_margin_m", p.box_margin_m, 0.5, 20,
           "m, local search grid beyond the colliding part (x, y)");
  f.number("z_min_m", p.z_min, -1000, 1000, "m, lowest planned altitude");
  f.number("z_max_m", p.z_max, -1000, 1000, "m, highest planned altitude");
  f.number("unknown_near_m", p.unknown_near_m, 0, 20,
           "m: unknown space nearer than this counts as blocked");
  f.number("unknown_clear_m", p.unknown_clear_m, 0, 20,
           "m: ... but not nearer than this (outside the camera's view)");
  f.number("unknown_radius_m", p.unknown_radius_m, 0, 2,
           "m: ... and so does space with unknown space this near (0: the point only)");
  f.number("start_clear_m", p.start_clear_m, 0, 2,
           "m a vehicle inside the inflated map may move to leave it");
  f.number("vertical_margin_m", p.vertical_margin_m, 0.1, 20,
           "m, local search grid above and below the colliding part");
  f.number("grid_slack_m", p.grid_slack_m, 0, 10,
           "m a local search grid extends beyond its plan's box, kept for later plans (0: none)");
  f.number("esdf_half_extent_m", p.esdf_half_extent_m, 1, 50,
           "m, eni/ei: the distance field rebuilt after each map update spans the vehicle's "
           "position ± this horizontally");
}

void validate(const ManagerParams& p) {
  // the planner's own fields are checked by the planner (its name may be one of one's own)
  ManagerParams own = p;
  own.name = "mjps";
  own.local = LocalPlannerParams{};
  checkFields(own, "trajectory manager");
  if (!(p.z_max > p.z_min)) throw InputError("trajectory manager: need z_min_m < z_max_m");
}

TrajectoryManager::TrajectoryManager(const ManagerParams& p, std::unique_ptr<Planner> planner)
    : params_(p), local_(planner ? std::move(planner) : makePlanner(p.name, p.local)) {
  validate(p);
}

void TrajectoryManager::setGlobal(const trajectory::PiecewisePolynomial& global, double t0) {
  global_ = makePiece(global);
  global_z_min_ = global_z_max_ = global.evaluate(0, 0).z();
  for (double t = 0; t <= global.duration(); t += 0.05) {
    const double z = global.evaluate(t, 0).z();
    global_z_min_ = std::min(global_z_min_, z);
    global_z_max_ = std::max(global_z_max_, z);
  }
  timeline_.clear();
  timeline_.append(global_, PieceKind::kGlobal);
  timeline_.setStart(t0);
  stopped_ = false;
  suspended_.clear();
}

double TrajectoryManager::firstCollision(double from, double to, const MapView& map) const {
  for (double t = from; t <= to + 1e-9; t += params_.check_step_s)
    if (map.blocked(timeline_.evaluate(std::min(t, to), 0))) return std::min(t, to);
  return -1;
}

UpdateReport TrajectoryManager::update(double now, const MapView& map) {
  if (timeline_.pieces().empty()) return {};
  // planners with a distance field: rebuilt when the map changed (or may have)
  double esdf_ms = -1;
  if (local_->usesDistanceField() &&
      (!field_ || map.version() == 0 || map.version() != field_version_))
    esdf_ms = rebuildDistanceField(now, map);
  UpdateReport r = check(now, map);
  if (esdf_ms >= 0) {
    r.esdf_built = true;
    r.esdf_ms = esdf_ms;
  }
  return r;
}

double TrajectoryManager::rebuildDistanceField(double now, const MapView& map) {
  const auto t0 = std::chrono::steady_clock::now();
  // the box: the position ± esdf_half_extent_m, the local plans' altitude band (planInBox())
  const Eigen::Vector3d at = timeline_.evaluate(now, 0);
  const double res = map.resolution(), half = params_.esdf_half_extent_m;
  Eigen::Vector3d lo(at.x() - half, at.y() - half,
                     std::max(global_z_min_ - params_.vertical_margin_m, params_.z_min));
  Eigen::Vector3d hi(at.x() + half, at.y() + half,
                     std::min(global_z_max_ + params_.vertical_margin_m, params_.z_max));
  lo.z() = std::min(lo.z(), at.z() - res);
  hi.z() = std::max(hi.z(), at.z() + res);
  GridFrame frame;
  search::Grid3 grid(localFrame(map, lo, hi, frame));
  // the map itself, without the rules the manager adds near the vehicle
  readGrid(map, frame, grid);
  if (!field_) field_ = std::make_shared<map::Esdf>();
  field_->build(grid.data(), grid.size(), frame.origin, frame.resolution);
  field_version_ = map.version();
  local_->useDistanceField(field_);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

UpdateReport TrajectoryManager::check(double now, const MapView& raw) {
  // the view used for this update: unknown space near the vehicle counts as blocked
  const Eigen::Vector3d here = timeline_.evaluate(now, 0);
  std::optional<UnknownNearVehicleView> unknown_rule;
  const MapView* view = &raw;
  if (raw.knowsUnknown() && params_.unknown_near_m > params_.unknown_clear_m)
    view = &unknown_rule.emplace(raw, here, params_);
  // a vehicle inside the inflated map (see start_clear_m) is leaving it: near here, only
  // points closer to the obstacle than here count as blocked
  std::optional<EscapeView> escape;
  if (view->blocked(here)) view = &escape.emplace(*view, here, params_.start_clear_m);
  const MapView& map = *view;
  if (stopped_) {
    // a move toward the rejoin point (see kRepositioned), or the brake itself, may run into
    // what the map shows now (a pillar seen only while braking): brake again from here, as hard
    // as it takes to stop short of it (makeBrake), or else as hard as the limits allow
    const double t_hit = firstCollision(now, std::min(now + params_.horizon_s, endOfMotion()), map);
    if (t_hit >= 0 && (timeline_.kindAt(t_hit) == PieceKind::kLocal ||
                       timeline_.kindAt(t_hit) == PieceKind::kBrake)) {
      UpdateReport report;
      report.collision_time = t_hit;
      report.detail = UpdateDetail::kHeldTrajectoryBlocked;
      brakeAndHold(now, map);
      report.outcome = UpdateOutcome::kEmergencyStop;
      return report;
    }
    return resume(now, map);
  }
  const double t_hit =
      firstCollision(now, std::min(now + params_.horizon_s, timeline_.endTime()), map);
  if (t_hit < 0) return {};
  return replaceCollision(now, t_hit, map);
}

LocalPlanResult TrajectoryManager::planBetween(const trajectory::BoundaryState& a,
                                               const trajectory::BoundaryState& b,
                                               const std::vector<Eigen::Vector3d>& through,
                                               double through_duration, const MapView& map) {
  LocalPlanResult r = planInBox(a, b, through, through_duration, map, params_.box_margin_m);
  if (r.status != LocalPlanStatus::kNoPath) return r;
  // no path within the box: the way round may lie beyond it (a chain of obstacles across the
  // box), so once more with twice the margin
  LocalPlanResult wide = planInBox(a, b, through, through_duration, map, 2 * params_.box_margin_m);
  addTimes(wide, r);
  return wide;
}

void TrajectoryManager::readGrid(const MapView& m, const GridFrame& frame, search::Grid3& grid) {
  cells_.resize(static_cast<size_t>(grid.cellCount()));
  m.blockedBox(frame, grid.size(), cells_.data());
  grid.assign(cells_.data());
}

search::Index TrajectoryManager::localFrame(const MapView& map, const Eigen::Vector3d& lo,
                                            const Eigen::Vector3d& hi, GridFrame& frame) {
  const double res = map.resolution();
  frame.resolution = res;
  frame.origin = map.origin() + ((lo - map.origin()) / res).array().floor().matrix() * res;
  return (((hi - frame.origin) / res).array().ceil().matrix()).cast<int>().cwiseMax(1);
}

search::Grid3 TrajectoryManager::searchGrid(const MapView& view, const Eigen::Vector3d& lo,
                                            const Eigen::Vector3d& hi, GridFrame& frame,
                                            bool& reused) {
  const double res = view.resolution(), slack = params_.grid_slack_m;
  GridFrame need;
  const search::Index need_size = localFrame(view, lo, hi, need);
  // the kept grid serves when it is on the same voxels, spans the same altitudes and holds the
  // box with at most twice the slack to spare on each side (a larger one would search farther
  // than planBetween's margins say)
  // (the kept grid is the last problem's)
  reused = false;
  if (slack > 0 && last_problem_ && last_problem_->frame.resolution == res) {
    const Eigen::Vector3d shift = (need.origin - last_problem_->frame.origin) / res;
    const Eigen::Vector3d whole = shift.array().round().matrix();
    if ((shift - whole).cwiseAbs().maxCoeff() < 1e-6) {
      const search::Index first = whole.cast<int>(), end = first + need_size;
      const search::Index& size = last_problem_->grid.size();
      const int spare = static_cast<int>(std::ceil(2 * slack / res - 1e-9));
      reused = first.z() == 0 && end.z() == size.z();
      for (int i = 0; i < 2; ++i)
        reused = reused && first[i] >= 0 && end[i] <= size[i] && first[i] <= spare &&
                 size[i] - end[i] <= spare;
    }
  }
  ++grid_plans_;
  if (reused) {
    ++grid_reuses_;
    // moved out (keeping its id, which the planner's tables know it by) and back with the plan
    search::Grid3 grid = std::move(last_problem_->grid);
    frame = last_problem_->frame;
    updateGrid(view, frame, grid);
    return grid;
  }
  // a new grid, the slack larger than the box on each side horizontally
  const Eigen::Vector3d grow(slack, slack, 0);
  search::Grid3 grid(localFrame(view, lo - grow, hi + grow, frame));
  readGrid(view, frame, grid);
  return grid;
}

void TrajectoryManager::updateGrid(const MapView& m, const GridFrame& frame, search::Grid3& grid) {
  const size_t n = static_cast<size_t>(grid.cellCount());
  cells_.resize(n);
  m.blockedBox(frame, grid.size(), cells_.data());
  if (std::memcmp(cells_.data(), grid.data(), n) == 0) return;
  // the voxels that changed, and their bounding box for the planner's tables
  search::Index lo = grid.size(), hi = search::Index::Constant(-1);
  const std::uint8_t* old = grid.data();
  for (size_t k = 0; k < n; ++k)
    if (old[k] != cells_[k]) {
      const search::Index i = grid.fromLinear(static_cast<long>(k));
      lo = lo.cwiseMin(i);
      hi = hi.cwiseMax(i);
    }
  grid.assign(cells_.data());
  local_->mapChanged(grid, lo, hi);
}

LocalPlanResult TrajectoryManager::planInBox(const trajectory::BoundaryState& a,
                                             const trajectory::BoundaryState& b,
                                             const std::vector<Eigen::Vector3d>& through,
                                             double through_duration, const MapView& map,
                                             double box_margin) {
  // the search grid: the part's bounding box plus a margin, within the altitude band
  Eigen::Vector3d lo = a.position.cwiseMin(b.position), hi = a.position.cwiseMax(b.position);
  for (const auto& p : through) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.head<2>() -= Eigen::Vector2d::Constant(box_margin);
  hi.head<2>() += Eigen::Vector2d::Constant(box_margin);
  // vertically: the global trajectory's altitudes plus the margin (not the part's, which would
  // let successive replans drift ever higher or lower), within [z_min, z_max], and both ends
  // (a brake may stop a vehicle outside the band)
  const double res = map.resolution();
  lo.z() = std::min(std::max(global_z_min_ - params_.vertical_margin_m, params_.z_min),
                    std::min(a.position.z(), b.position.z()) - res);
  hi.z() = std::max(std::min(global_z_max_ + params_.vertical_margin_m, params_.z_max),
                    std::max(a.position.z(), b.position.z()) + res);
  // a start within the inflated map (after braking near an obstacle, or a map that grew around
  // the vehicle) may lead out of it: see escapeView()
  std::optional<EscapeView> escape;
  if (map.blocked(a.position)) escape.emplace(map, a.position, params_.start_clear_m);
  GridFrame frame;
  bool reused = false;
  search::Grid3 grid =
      searchGrid(escape ? static_cast<const MapView&>(*escape) : map, lo, hi, frame, reused);
  // initial trajectory: the current one between the joints (`through` is uniform in time over
  // through_duration), re-fitted with the ends' states kept (eq. 6-8)
  std::optional<trajectory::UniformBspline> initial;
  if (through_duration > 0 && through.size() >= 2) {
    const int K =
        std::max(3, static_cast<int>(std::ceil(through_duration / params_.local.knot_span)));
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k <= K; ++k) {
      const double x = double(k) / K * (through.size() - 1);
      const size_t i = std::min(static_cast<size_t>(x), through.size() - 2);
      points.push_back(through[i] + (x - i) * (through[i + 1] - through[i]));
    }
    initial = trajectory::fitBspline(points, through_duration / K, a, b);
  }
  LocalPlanResult r = local_->plan(grid, frame, a, b, initial);
  r.grid_reused = reused;
  last_problem_ = LocalProblem{std::move(grid), frame, a, b, initial, r};
  return r;
}

UpdateReport TrajectoryManager::replaceCollision(double now, double t_hit, const MapView& map) {
  UpdateReport report;
  report.collision_time = t_hit;
  const double end = timeline_.endTime();
  // the joints: free trajectory before and after the colliding part; when no plan joins them,
  // up to two more tries with joints 1 s farther out on each side (a short part leaves no room
  // to turn at speed)
  const auto joints = [&](double extra) {
    const double t_a = std::max(now + params_.lead_s, t_hit - params_.margin_before_s - extra);
    double t_b = -1, free_since = -1;
    for (double t = t_hit; t <= end + 1e-9; t += params_.check_step_s) {
      const double tt = std::min(t, end);
      if (map.blocked(timeline_.evaluate(tt, 0))) {
        free_since = -1;
        continue;
      }
      if (free_since < 0) free_since = tt;
      // the joint is on the global trajectory: a local part planned on an older map (whose
      // detour may no longer make sense) is planned again with the rest
      if ((tt - free_since >= params_.margin_after_s + extra &&
           timeline_.kindAt(tt) == PieceKind::kGlobal) ||
          tt >= end) {
        t_b = tt;
        break;
      }
    }
    return std::make_pair(t_a, t_b);
  };
  std::optional<LocalPlanResult> plan;  // the last try, with the times of all tries
  double t_a = -1, t_b = -1;
  for (int k = 0; k < 3; ++k) {
    const auto [a, b] = joints(k);
    if (k > 0 && a == t_a && b == t_b) break;  // nothing farther out
    t_a = a;
    t_b = b;
    if (!(t_a < t_hit && t_b > t_a)) {
      report.detail = t_b < 0 ? UpdateDetail::kGoalBlocked : UpdateDetail::kTooClose;
      break;
    }
    std::vector<Eigen::Vector3d> through;
    const int n = std::max(4, static_cast<int>(std::ceil((t_b - t_a) / 0.1)));
    for (int i = 0; i <= n; ++i)
      through.push_back(timeline_.evaluate(t_a + (t_b - t_a) * i / n, 0));
    LocalPlanResult next =
        planBetween(timeline_.state(t_a), timeline_.state(t_b), through, t_b - t_a, map);
    if (plan) addTimes(next, *plan);
    plan = std::move(next);
    report.detail = UpdateDetail::kPlanStatus;
    if (plan->status == LocalPlanStatus::kSuccess) break;
  }
  if (plan && plan->status == LocalPlanStatus::kSuccess) {
    timeline_.replace(t_a, t_b, makePiece(*plan->spline), PieceKind::kLocal);
    ++replans_;
    report.outcome = UpdateOutcome::kReplanned;
  } else if (t_hit - now <= params_.emergency_time_s && onlyThroughMargin(t_hit, now, map)) {
    // no plan, but the trajectory only crosses the outer part of the inflated margin (an
    // obstacle seen a voxel thicker than when it was planned), in space the camera has seen:
    // it still keeps brake_clearance_m from the obstacle, which a brake straight ahead need
    // not; kept, planned again next update
    report.outcome = UpdateOutcome::kKeptInMargin;
  } else if (t_hit - now <= params_.emergency_time_s) {
    // no plan and the collision is close: brake to a stop and hover; the rest waits
    suspended_ = timeline_.tail(now);
    brakeAndHold(now, map);
    report.outcome = UpdateOutcome::kEmergencyStop;
  } else {
    report.outcome = UpdateOutcome::kReplanFailed;
  }
  report.plan = std::move(plan);
  return report;
}

bool TrajectoryManager::onlyThroughMargin(double t_hit, double now, const MapView& map) const {
  const double to = std::min(now + params_.emergency_time_s, timeline_.endTime());
  for (double t = t_hit; t <= to + 1e-9; t += params_.check_step_s)
    if (map.blockedNearer(timeline_.evaluate(std::min(t, to), 0), params_.brake_clearance_m))
      return false;
  return true;
}

void TrajectoryManager::brakeAndHold(double now, const MapView& map) {
  auto brake =
      makeBrake(timeline_.state(now), params_.local.optimizer.max_acceleration, params_.z_min,
                params_.z_max, [&map](const Eigen::Vector3d& p) { return map.blocked(p); });
  const Eigen::Vector3d stop = brake->evaluate(brake->duration(), 0);
  timeline_.replace(now, kInf, brake, PieceKind::kBrake);
  timeline_.append(makeHold(stop, 1e6), PieceKind::kHold);
  stopped_ = true;
}

double TrajectoryManager::endOfMotion() const {
  const auto& pieces = timeline_.pieces();
  return !pieces.empty() && pieces.back().kind == PieceKind::kHold ? pieces.back().start
                                                                   : timeline_.endTime();
}

UpdateReport TrajectoryManager::resume(double now, const MapView& map) {
  UpdateReport report;
  report.outcome = UpdateOutcome::kHolding;
  if (suspended_.empty()) return report;
  // the rejoin point: after the last blocked sample of the suspended trajectory within reach,
  // free for margin_after
  Timeline rest;
  rest.appendPieces(suspended_, suspended_.front().start);
  const double s0 = rest.startTime(), s1 = rest.endTime();
  double last_blocked = -1;
  for (double t = s0; t <= std::min(s1, s0 + 2 * params_.horizon_s) + 1e-9;
       t += params_.check_step_s)
    if (map.blocked(rest.evaluate(std::min(t, s1), 0))) last_blocked = t;
  if (map.blocked(rest.evaluate(s1, 0))) {
    report.detail = UpdateDetail::kGoalBlocked;
    return report;
  }
  // ... and far enough from where the vehicle is to get up to the speed there from rest
  const double t_a = now + params_.lead_s;
  const Eigen::Vector3d here = timeline_.evaluate(t_a, 0);
  const double amax = params_.local.optimizer.max_acceleration;
  double t_r = std::min(s1, std::max(s0, last_blocked) + params_.margin_after_s);
  for (; t_r < s1; t_r += params_.check_step_s) {
    const double v = rest.evaluate(t_r, 1).norm();
    if ((rest.evaluate(t_r, 0) - here).norm() >= v * v / amax + 1.0) break;
  }
  // successive tries rejoin 0, 1, 2 or 3 s later (a point just past an obstacle can be
  // unreachable from where the vehicle stopped while a later one is not), at a free point;
  // every other round of four tries instead moves to that point and stops there (rest to
  // rest: no end velocity to meet), to try again from nearer
  // (a move under way, braking or repositioning, is let finish: only rejoins are tried)
  const int tries = resume_tries_++;
  const bool reposition = (tries / 4) % 2 == 1 && now >= endOfMotion();
  t_r = std::min(s1, t_r + static_cast<double>(tries % 4));
  while (t_r < s1 && (map.blocked(rest.evaluate(t_r, 0)) || rest.kindAt(t_r) != PieceKind::kGlobal))
    t_r += params_.check_step_s;
  t_r = std::min(t_r, s1);
  std::vector<Eigen::Vector3d> through{here};
  for (double t = s0; t <= t_r; t += 0.1) through.push_back(rest.evaluate(t, 0));
  through.push_back(rest.evaluate(t_r, 0));
  const trajectory::BoundaryState rejoin =
      reposition ? trajectory::BoundaryState{rest.evaluate(t_r, 0), Eigen::Vector3d::Zero(),
                                             Eigen::Vector3d::Zero()}
                 : rest.state(t_r);
  LocalPlanResult plan = planBetween(timeline_.state(t_a), rejoin, through, 0.0, map);
  report.detail = UpdateDetail::kPlanStatus;
  if (plan.status != LocalPlanStatus::kSuccess) {
    report.plan = std::move(plan);
    return report;
  }
  timeline_.replace(t_a, kInf, makePiece(*plan.spline), PieceKind::kLocal);
  ++replans_;
  if (reposition) {
    // still held: the rest waits; the next updates try to rejoin from the new stop
    timeline_.append(makeHold(rejoin.position, 1e6), PieceKind::kHold);
    report.outcome = UpdateOutcome::kRepositioned;
  } else {
    timeline_.appendPieces(rest.tail(t_r), timeline_.endTime());
    stopped_ = false;
    suspended_.clear();
    resume_tries_ = 0;
    report.outcome = UpdateOutcome::kResumed;
  }
  report.plan = std::move(plan);
  return report;
}

}  // namespace quadsim::planner::manager
