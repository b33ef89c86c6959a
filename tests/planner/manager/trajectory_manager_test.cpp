#include "planner/manager/trajectory_manager.hpp"

#include "planner/manager/esdf_planner.hpp"
#include "planner/manager/mjps_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace quadsim::planner::manager {
namespace {

// BoundaryState{p, {}, {}} would leave Eigen vectors uninitialized: spell out zeros
const Eigen::Vector3d Z = Eigen::Vector3d::Zero();

using trajectory::BoundaryState;

trajectory::PiecewisePolynomial straightLine() {
  return trajectory::minimumSnap({{0, 0, 1}, {12, 0, 1}},
                                 BoundaryState{Eigen::Vector3d(0, 0, 1), Z, Z}, 2.0, 3.0);
}

FunctionMapView view(std::function<bool(const Eigen::Vector3d&)> blocked) {
  return FunctionMapView(std::move(blocked), 0.1);
}

ManagerParams params() {
  ManagerParams p;
  p.local.optimizer.max_velocity = 2.0;
  p.local.optimizer.max_acceleration = 3.0;
  return p;
}

void expectSameState(const Timeline& a, double ta, const Timeline& b, double tb, double tol) {
  for (int order = 0; order <= 2; ++order)
    EXPECT_NEAR((a.evaluate(ta, order) - b.evaluate(tb, order)).norm(), 0, tol)
        << "order " << order << " at " << ta << " / " << tb;
}

TEST(MinimumSnap, PassesTheWaypointsWithinLimitsAndIsSmooth) {
  const std::vector<Eigen::Vector3d> w{{0, 0, 1}, {3, 1, 1.5}, {5, -1, 1}, {8, 0, 2}};
  const auto p = trajectory::minimumSnap(w, BoundaryState{w[0], Z, Z}, 2.0, 3.0);
  // long segments are split: every waypoint is a segment boundary, and derivatives are
  // continuous at every interior boundary
  ASSERT_GE(p.segments(), 3);
  std::vector<double> boundaries{0};
  for (double d : p.durations()) boundaries.push_back(boundaries.back() + d);
  for (const auto& q : w) {
    double nearest = 1e9;
    for (double t : boundaries) nearest = std::min(nearest, (p.evaluate(t, 0) - q).norm());
    EXPECT_LT(nearest, 1e-6) << q.transpose();
  }
  for (size_t k = 1; k + 1 < boundaries.size(); ++k)
    for (int order = 1; order <= 4; ++order)
      EXPECT_NEAR(
          (p.evaluate(boundaries[k] - 1e-9, order) - p.evaluate(boundaries[k] + 1e-9, order))
              .norm(),
          0, 1e-5);
  EXPECT_NEAR((p.evaluate(p.duration(), 0) - w.back()).norm(), 0, 1e-6);
  EXPECT_NEAR(p.evaluate(0, 1).norm() + p.evaluate(p.duration(), 1).norm(), 0, 1e-9);
  for (double s = 0; s <= p.duration(); s += 0.01) {
    EXPECT_LE(p.evaluate(s, 1).norm(), 2.0 + 1e-6);
    EXPECT_LE(p.evaluate(s, 2).norm(), 3.0 + 1e-6);
  }
  EXPECT_THROW(trajectory::minimumSnap({w[0]}, BoundaryState{w[0], Z, Z}, 2, 3),
               std::invalid_argument);
  EXPECT_THROW(trajectory::minimumSnap({w[0], w[0]}, BoundaryState{w[0], Z, Z}, 2, 3),
               std::invalid_argument);
}

// a long straight segment cruises at the speed limit: its duration is within 10 % of the
// trapezoidal profile's (d / vmax + vmax / amax), the sampled limits hold, and it spends most of
// its time (70 % or more) above 95 % of the limit
TEST(MinimumSnap, ALongStraightSegmentCruisesAtTheSpeedLimit) {
  for (const double vmax : {2.0, 3.0}) {
    const double amax = vmax == 2.0 ? 3.0 : 4.0;
    const std::vector<Eigen::Vector3d> w{{0, 0, 1.2}, {30, 0, 1.2}};
    const auto p = trajectory::minimumSnap(w, BoundaryState{w[0], Z, Z}, vmax, amax);
    const double profile = 30 / vmax + vmax / amax;
    EXPECT_LE(p.duration(), 1.1 * profile) << vmax;
    EXPECT_GE(p.duration(), profile) << vmax;
    double cruising = 0;
    for (double s = 0; s <= p.duration(); s += 0.01) {
      EXPECT_LE(p.evaluate(s, 1).norm(), vmax + 1e-6);
      EXPECT_LE(p.evaluate(s, 2).norm(), amax + 1e-6);
      if (p.evaluate(s, 1).norm() >= 0.95 * vmax) cruising += 0.01;
    }
    EXPECT_GE(cruising, 0.7 * p.duration()) << vmax;
  }
}

// a pillar on the global trajectory after take-off: only the colliding part changes, and the
// joints keep position, velocity and acceleration
TEST(TrajectoryManager, ObstacleOnTheTrajectoryIsAvoidedAndOnlyThatPartChanges) {
  TrajectoryManager m(params());
  m.setGlobal(straightLine(), 0.0);
  const Timeline before = m.timeline();
  EXPECT_EQ(m.update(0.0, view([](const Eigen::Vector3d&) { return false; })).outcome,
            UpdateOutcome::kClear);
  const auto pillar = [](const Eigen::Vector3d& p) {
    return (p.head<2>() - Eigen::Vector2d(4.0, 0.05)).norm() < 0.5;
  };
  // the pillar lies about 2.7 s ahead from t = 1 s
  const UpdateReport r = m.update(1.0, view(pillar));
  ASSERT_EQ(r.outcome, UpdateOutcome::kReplanned) << r.detailText();
  EXPECT_EQ(m.replans(), 1);
  const Timeline& after = m.timeline();
  ASSERT_EQ(after.pieces().size(), 3u);
  const TimelinePiece &head = after.pieces()[0], &local = after.pieces()[1],
                      &rest = after.pieces()[2];
  EXPECT_EQ(local.kind, PieceKind::kLocal);
  // joints: the local piece's start and end states equal its neighbours' (eq. 2)
  const double t_a = local.start, t_b_old = before.pieces()[0].start + rest.offset;
  EXPECT_GT(t_a, 1.0);
  expectSameState(after, t_a, before, t_a, 1e-6);
  for (int order = 0; order <= 2; ++order) {
    EXPECT_NEAR((local.source->evaluate(0, order) - head.source->evaluate(t_a, order)).norm(), 0,
                1e-6);
    EXPECT_NEAR((local.source->evaluate(local.source->duration(), order) -
                 rest.source->evaluate(rest.offset, order))
                    .norm(),
                0, 1e-6);
  }
  // everything before t_a and after the old t_b is the old trajectory (shifted after)
  for (double t = 0; t < t_a; t += 0.05) expectSameState(after, t, before, t, 1e-12);
  const double shift = rest.start - t_b_old;
  for (double t = t_b_old; t <= before.endTime(); t += 0.05)
    expectSameState(after, t + shift, before, t, 1e-12);
  // the new trajectory clears the pillar
  EXPECT_LT(m.firstCollision(0, after.endTime(), view(pillar)), 0);
  EXPECT_NEAR((after.evaluate(after.endTime(), 0) - Eigen::Vector3d(12, 0, 1)).norm(), 0, 1e-6);
}

// a wall across the whole corridor close ahead: no plan exists, so the vehicle brakes to a stop
// and holds; when the wall disappears it resumes towards the goal
TEST(TrajectoryManager, EmergencyStopRecoversWhenTheBlockerDisappears) {
  TrajectoryManager m(params());
  m.setGlobal(straightLine(), 0.0);
  const double t_now = 3.0;
  const double x_now = m.evaluate(t_now, 0).x();
  const auto wall = [x_now](const Eigen::Vector3d& p) {
    return std::abs(p.x() - (x_now + 1.5)) < 0.3;
  };
  const UpdateReport stop = m.update(t_now, view(wall));
  ASSERT_EQ(stop.outcome, UpdateOutcome::kEmergencyStop) << stop.detailText();
  EXPECT_TRUE(m.braking());
  // braking is continuous and comes to rest before the wall
  expectSameState(m.timeline(), t_now, m.timeline(), t_now + 1e-9, 1e-6);
  const Eigen::Vector3d stop_point = m.evaluate(m.timeline().pieces().back().start, 0);
  EXPECT_LT(stop_point.x(), x_now + 1.2);
  EXPECT_NEAR(m.evaluate(t_now + 10, 1).norm(), 0, 1e-9);
  // still blocked: holds (no latch either way)
  EXPECT_EQ(m.update(t_now + 2, view(wall)).outcome, UpdateOutcome::kHolding);
  // the wall is gone: resume, ending at the goal
  const UpdateReport go = m.update(t_now + 3, view([](const Eigen::Vector3d&) { return false; }));
  ASSERT_EQ(go.outcome, UpdateOutcome::kResumed) << go.detailText();
  EXPECT_FALSE(m.braking());
  expectSameState(m.timeline(), t_now + 3 + 0.25 - 1e-9, m.timeline(), t_now + 3 + 0.25, 1e-5);
  EXPECT_NEAR((m.evaluate(m.endTime(), 0) - Eigen::Vector3d(12, 0, 1)).norm(), 0, 1e-6);
}

TEST(TrajectoryManager, GoalInsideAnObstacleIsReportedNotFlownInto) {
  TrajectoryManager m(params());
  m.setGlobal(straightLine(), 0.0);
  const auto around_goal = [](const Eigen::Vector3d& p) {
    return (p - Eigen::Vector3d(12, 0, 1)).norm() < 0.8;
  };
  // from a time where the goal is within the horizon
  const UpdateReport r = m.update(m.endTime() - 2.5, view(around_goal));
  EXPECT_NE(r.outcome, UpdateOutcome::kReplanned);
  EXPECT_NE(r.outcome, UpdateOutcome::kClear);
  EXPECT_NE(r.detail, UpdateDetail::kNone);
}

}  // namespace
}  // namespace quadsim::planner::manager

namespace quadsim::planner::manager {
namespace {

// a brake from a state accelerating beyond the limit (per-axis limits allow up to √3 times it)
// still stops soon, where it should, and keeps its start state
// eni / ei plan on the manager's distance field: rebuilt once per map version, over the position
// ± esdf_half_extent_m and the altitude band, and no longer per plan; other planners get none
TEST(TrajectoryManager, DistanceFieldPlannersGetAFieldRebuiltAfterEachMapUpdate) {
  ManagerParams p = params();
  p.name = "eni";
  TrajectoryManager m(p);
  m.setGlobal(straightLine(), 0.0);
  const auto pillar = [](const Eigen::Vector3d& q) {
    return (q.head<2>() - Eigen::Vector2d(4.0, 0.05)).norm() < 0.5;
  };
  FunctionMapView map = view(pillar);
  map.version_number = 7;
  const UpdateReport first = m.update(1.0, map);
  EXPECT_TRUE(first.esdf_built);
  EXPECT_GT(first.esdf_ms, 0);
  ASSERT_EQ(first.outcome, UpdateOutcome::kReplanned) << first.detailText();
  ASSERT_TRUE(first.plan);
  EXPECT_EQ(first.plan->esdf_ms, 0);  // the plan read the manager's field
  const auto& eni = dynamic_cast<const EsdfPlanner&>(m.planner());
  const map::Esdf& field = eni.esdf();
  const Eigen::Vector3d at = m.evaluate(1.0, 0);
  EXPECT_NEAR(field.origin().x(), at.x() - p.esdf_half_extent_m, 0.1 + 1e-9);
  EXPECT_NEAR(field.size().x() * field.resolution(), 2 * p.esdf_half_extent_m, 0.2 + 1e-9);
  // the field holds the pillar: negative at its axis, about 1.5 m beside it
  EXPECT_LT(field.distance(Eigen::Vector3d(4.0, 0.05, 1.0)), 0);
  EXPECT_NEAR(field.distance(Eigen::Vector3d(4.0, 2.05, 1.0)), 1.5, 0.1);
  // the same map version: not rebuilt; a new one: rebuilt
  EXPECT_FALSE(m.update(1.1, map).esdf_built);
  map.version_number = 8;
  EXPECT_TRUE(m.update(1.2, map).esdf_built);
  // planners without a field build none
  TrajectoryManager mjps(params());
  mjps.setGlobal(straightLine(), 0.0);
  EXPECT_FALSE(mjps.update(1.0, map).esdf_built);
}

TEST(Brake, StopsSoonFromAnyStateAndKeepsItsStart) {
  const trajectory::BoundaryState s{Eigen::Vector3d(1, 2, 1.5), Eigen::Vector3d(2.0, 1.0, -0.5),
                                    Eigen::Vector3d(3.0, 3.0, -2.0)};
  const auto b = makeBrake(s, 3.0, 0.3, 3.0);
  EXPECT_LT(b->duration(), 3.0);
  EXPECT_NEAR((b->evaluate(0, 0) - s.position).norm(), 0, 1e-9);
  EXPECT_NEAR((b->evaluate(0, 1) - s.velocity).norm(), 0, 1e-9);
  EXPECT_NEAR((b->evaluate(0, 2) - s.acceleration).norm(), 0, 1e-9);
  EXPECT_NEAR(b->evaluate(b->duration(), 1).norm(), 0, 1e-9);
  EXPECT_LT((b->evaluate(b->duration(), 0) - s.position).norm(), 3.0);
  EXPECT_GE(b->evaluate(b->duration(), 0).z(), 0.3 - 1e-9);
}

}  // namespace
}  // namespace quadsim::planner::manager

namespace quadsim::planner::manager {
namespace {

// unknown space counts as blocked only near the vehicle (between unknown_clear_m and
// unknown_near_m), as free farther away
TEST(TrajectoryManager, UnknownSpaceIsBlockedOnlyNearTheVehicle) {
  ManagerParams p;
  p.local.optimizer.max_velocity = 2.0;
  p.local.optimizer.max_acceleration = 3.0;
  TrajectoryManager m(p);
  m.setGlobal(trajectory::minimumSnap(
                  {{0, 0, 1}, {12, 0, 1}},
                  trajectory::BoundaryState{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero(),
                                            Eigen::Vector3d::Zero()},
                  2.0, 3.0),
              0.0);
  const double t = 3.0;
  const double x = m.evaluate(t, 0).x();
  // a patch of unknown space on the trajectory, 3 m ahead: free for now
  FunctionMapView far;
  far.blocked_fn = [](const Eigen::Vector3d&) { return false; };
  far.unknown_fn = [x](const Eigen::Vector3d& q) { return std::abs(q.x() - (x + 3.0)) < 0.3; };
  EXPECT_EQ(m.update(t, far).outcome, UpdateOutcome::kClear);
  // the same patch 1 m ahead: blocked, so the manager acts (replans round it or brakes)
  FunctionMapView near = far;
  near.unknown_fn = [x](const Eigen::Vector3d& q) {
    return std::abs(q.x() - (x + 1.0)) < 0.3 && std::abs(q.y()) < 0.5;
  };
  const UpdateReport r = m.update(t, near);
  EXPECT_NE(r.outcome, UpdateOutcome::kClear);
  EXPECT_GT(r.collision_time, t);
}

// with unknown_radius_m, unknown space beside the trajectory near the vehicle blocks it too:
// a patch 1 m ahead, 0.12-0.5 m to the side of the path, is clear for the point rule (0) and
// blocks with 0.19 m (the vehicle's radius)
TEST(TrajectoryManager, UnknownSpaceWithinTheRadiusBesideThePathBlocksIt) {
  for (double radius : {0.0, 0.19}) {
    ManagerParams p = params();
    p.unknown_radius_m = radius;
    TrajectoryManager m(p);
    m.setGlobal(straightLine(), 0.0);
    const double t = 3.0;
    const double x = m.evaluate(t, 0).x();
    FunctionMapView beside;
    beside.blocked_fn = [](const Eigen::Vector3d&) { return false; };
    beside.unknown_fn = [x](const Eigen::Vector3d& q) {
      return std::abs(q.x() - (x + 1.0)) < 0.3 && q.y() > 0.12 && q.y() < 0.5;
    };
    const UpdateReport r = m.update(t, beside);
    if (radius == 0)
      EXPECT_EQ(r.outcome, UpdateOutcome::kClear);
    else
      EXPECT_NE(r.outcome, UpdateOutcome::kClear);
  }
  for (double bad : {-0.1, 3.0, std::nan("")}) {
    ManagerParams p;
    p.unknown_radius_m = bad;
    EXPECT_THROW(TrajectoryManager{p}, std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace quadsim::planner::manager

namespace quadsim::planner::manager {
namespace {

// a wall whose inflated zone is x > 4.6 (obstacle surface at x = 5, inflation 0.4)
FunctionMapView wallAhead() {
  FunctionMapView m;
  m.blocked_fn = [](const Eigen::Vector3d& p) { return p.x() > 4.6; };
  m.clearance_fn = [](const Eigen::Vector3d& p) { return std::clamp(5.0 - p.x(), 0.0, 0.5); };
  return m;
}

// a vehicle inside the inflated map may leave it, but not go deeper: a trajectory that goes on
// toward the obstacle is a collision at once, one leading away is clear
TEST(TrajectoryManager, InsideTheInflatedMapOnlyMovesAwayFromTheObstacle) {
  const BoundaryState rest{Eigen::Vector3d(4.75, 0, 1), Z, Z};
  TrajectoryManager toward(params());
  toward.setGlobal(trajectory::minimumSnap({{4.75, 0, 1}, {9, 0, 1}}, rest, 2.0, 3.0), 0.0);
  const UpdateReport r = toward.update(0.0, wallAhead());
  EXPECT_NE(r.outcome, UpdateOutcome::kClear);
  EXPECT_GE(r.collision_time, 0.0);
  EXPECT_LT(r.collision_time, 1.0);

  TrajectoryManager away(params());
  away.setGlobal(trajectory::minimumSnap({{4.75, 0, 1}, {1, 0, 1}}, rest, 2.0, 3.0), 0.0);
  EXPECT_EQ(away.update(0.0, wallAhead()).outcome, UpdateOutcome::kClear);
}

// a brake that would run into blocked space brakes harder where that stops it in time
TEST(Brake, BrakesHarderToStopShortOfBlockedSpace) {
  const BoundaryState s{Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(2.0, 0, 0), Z};
  const auto soft = makeBrake(s, 3.0, 0.3, 3.0);
  const double soft_stop = soft->evaluate(soft->duration(), 0).x();
  // blocked from a bit before the soft brake's stop
  const double wall = soft_stop - 0.15;
  const auto hard =
      makeBrake(s, 3.0, 0.3, 3.0, [wall](const Eigen::Vector3d& p) { return p.x() > wall; });
  EXPECT_LT(hard->evaluate(hard->duration(), 0).x(), wall);
  EXPECT_NEAR((hard->evaluate(0, 1) - s.velocity).norm(), 0, 1e-9);
  for (double t = 0; t <= hard->duration(); t += 0.01)
    EXPECT_LE(hard->evaluate(t, 2).norm(), 1.7 * 3.0 * 1.001) << t;
  // nothing in the way: the soft brake
  const auto free = makeBrake(s, 3.0, 0.3, 3.0, [](const Eigen::Vector3d&) { return false; });
  EXPECT_NEAR(free->evaluate(free->duration(), 0).x(), soft_stop, 1e-9);
}

// a vehicle held above the altitude band (a brake can stop it there) still gets plans
TEST(TrajectoryManager, PlansFromAboveTheAltitudeBand) {
  ManagerParams p = params();
  p.z_max = 2.0;
  TrajectoryManager m(p);
  const BoundaryState high{Eigen::Vector3d(0, 0, 2.0), Z, Z};
  m.setGlobal(trajectory::minimumSnap({{0, 0, 2.0}, {8, 0, 2.0}}, high, 2.0, 3.0), 0.0);
  const auto post = [](const Eigen::Vector3d& q) { return std::hypot(q.x() - 4.0, q.y()) < 0.6; };
  FunctionMapView map(post);
  const UpdateReport r = m.update(0.0, map);
  ASSERT_EQ(r.outcome, UpdateOutcome::kReplanned) << r.detailText();
  for (double t = 0; t <= m.endTime(); t += 0.01) EXPECT_FALSE(post(m.evaluate(t, 0))) << t;
}

}  // namespace
}  // namespace quadsim::planner::manager

namespace quadsim::planner::manager {
namespace {

// a collision found on a local part joins the new plan to the global trajectory: the older
// local part (planned on an older map) is planned again with it, not kept after the joint
TEST(TrajectoryManager, ReplansRejoinTheGlobalTrajectory) {
  TrajectoryManager m(params());
  m.setGlobal(straightLine(), 0.0);
  const auto pillar = [](const Eigen::Vector3d& p) {
    return (p.head<2>() - Eigen::Vector2d(5.0, 0.05)).norm() < 0.5;
  };
  ASSERT_EQ(m.update(1.5, view(pillar)).outcome, UpdateOutcome::kReplanned);
  ASSERT_EQ(m.timeline().pieces()[1].kind, PieceKind::kLocal);
  const TimelinePiece first = m.timeline().pieces()[1];
  // a second obstacle on the local part, where it passes the pillar
  const Eigen::Vector3d on_local = first.source->evaluate(first.source->duration() / 2, 0);
  const auto both = [&](const Eigen::Vector3d& p) {
    return pillar(p) || (p - on_local).norm() < 0.3;
  };
  const UpdateReport r = m.update(1.6, view(both));
  ASSERT_EQ(r.outcome, UpdateOutcome::kReplanned) << r.detailText();
  // the new local part is the last one; after it only the global trajectory, and the old
  // local part appears (cut) only before it
  const auto& pieces = m.timeline().pieces();
  size_t last_local = 0;
  for (size_t k = 0; k < pieces.size(); ++k)
    if (pieces[k].kind == PieceKind::kLocal) last_local = k;
  EXPECT_NE(pieces[last_local].source, first.source);
  ASSERT_LT(last_local + 1, pieces.size());
  for (size_t k = last_local + 1; k < pieces.size(); ++k)
    EXPECT_EQ(pieces[k].kind, PieceKind::kGlobal) << k;
  EXPECT_LT(m.firstCollision(1.6, m.endTime(), view(both)), 0);
}

}  // namespace
}  // namespace quadsim::planner::manager

namespace quadsim::planner::manager {
namespace {

// after an emergency stop in front of a wall with a hole off to the side, the held vehicle
// gets going again through the hole (rejoining at speed, or moving to a point past the wall
// and stopping there first); every trajectory it is given stays continuous and off the wall
TEST(TrajectoryManager, HeldVehicleGetsThroughAWallWithAHole) {
  TrajectoryManager m(params());
  m.setGlobal(straightLine(), 0.0);
  const double t_now = 3.0;
  const double x_wall = m.evaluate(t_now, 0).x() + 1.5;
  const auto closed = [x_wall](const Eigen::Vector3d& p) { return std::abs(p.x() - x_wall) < 0.3; };
  ASSERT_EQ(m.update(t_now, view(closed)).outcome, UpdateOutcome::kEmergencyStop);
  // as a voxel map answers: by the centre of the 0.1 m voxel holding p
  const auto holed = [x_wall](const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = ((p / 0.1).array().floor() + 0.5).matrix() * 0.1;
    return std::abs(c.x() - x_wall) < 0.3 &&
           !(std::abs(c.y() - 2.0) < 0.6 && std::abs(c.z() - 1) < 0.6);
  };
  bool going = false;
  for (int k = 0; k < 40 && !going; ++k) {
    const double t = t_now + 2.0 + 0.1 * k;
    const Timeline before = m.timeline();
    const UpdateReport r = m.update(t, view(holed));
    if (r.outcome == UpdateOutcome::kResumed || r.outcome == UpdateOutcome::kRepositioned) {
      // continuous where the new part starts, and clear of the wall from there on
      const double t_a = t + 0.25;
      expectSameState(m.timeline(), t_a, before, t_a, 1e-5);
      const double hit = m.firstCollision(t, m.endTime(), view(holed));
      EXPECT_LT(hit, 0) << toString(r.outcome) << " at " << t << ": blocked at " << hit << " ("
                        << toString(m.timeline().kindAt(hit)) << ", "
                        << m.evaluate(hit, 0).transpose() << ")";
      going = r.outcome == UpdateOutcome::kResumed;
    } else {
      EXPECT_EQ(r.outcome, UpdateOutcome::kHolding) << r.detailText();
    }
  }
  EXPECT_TRUE(going);
  EXPECT_FALSE(m.braking());
  EXPECT_NEAR((m.evaluate(m.endTime(), 0) - Eigen::Vector3d(12, 0, 1)).norm(), 0, 1e-6);
}

}  // namespace
}  // namespace quadsim::planner::manager

namespace quadsim::planner::manager {
namespace {

// a brake that runs into what the map shows only now (space seen while braking) is replaced,
// from where the vehicle is, by a harder one that stops short of it; continuous where it starts
TEST(TrajectoryManager, ABrakeRunningIntoNewlySeenSpaceIsReplacedByAHarderOne) {
  TrajectoryManager m(params());
  m.setGlobal(straightLine(), 0.0);
  const double t_stop = 3.0;
  const double x_wall = m.evaluate(t_stop, 0).x() + 1.5;
  const auto wall = [x_wall](const Eigen::Vector3d& p) { return std::abs(p.x() - x_wall) < 0.3; };
  ASSERT_EQ(m.update(t_stop, view(wall)).outcome, UpdateOutcome::kEmergencyStop);
  ASSERT_TRUE(m.braking());
  double first_stop = -1e9;
  for (double t = t_stop; t <= t_stop + 5; t += 0.01)
    first_stop = std::max(first_stop, m.evaluate(t, 0).x());
  // blocked from a bit before where that brake stops, seen 0.1 s into it
  const double x_new = first_stop - 0.15;
  const auto nearer = [x_new](const Eigen::Vector3d& p) { return p.x() > x_new; };
  const double t_seen = t_stop + 0.1;
  ASSERT_GT(m.evaluate(t_seen, 0).x(), m.evaluate(t_stop, 0).x());
  ASSERT_LT(m.evaluate(t_seen, 0).x(), x_new - 0.3);
  const Timeline before = m.timeline();
  const UpdateReport r = m.update(t_seen, view(nearer));
  EXPECT_EQ(r.outcome, UpdateOutcome::kEmergencyStop) << r.detailText();
  EXPECT_EQ(r.detail, UpdateDetail::kHeldTrajectoryBlocked);
  expectSameState(m.timeline(), t_seen, before, t_seen, 1e-6);
  for (double t = t_seen; t <= t_seen + 5; t += 0.01) EXPECT_LT(m.evaluate(t, 0).x(), x_new) << t;
}

// local grids read in bulk (MapView::blockedBox) equal the grids read voxel by voxel, with the
// manager's rules near the vehicle (unknown space nearby counts as blocked) applied where its
// views list them; without the exceptions the unknown voxels near the vehicle would read free
TEST(TrajectoryManager, LocalGridsReadInBulkEqualThoseReadVoxelByVoxel) {
  long near_unknown_at_radius_0 = 0;
  for (double radius : {0.0, 0.19}) {  // unknown_radius_m: the point, or a cube around it
    ManagerParams p = params();
    p.unknown_radius_m = radius;
    const auto pillar = [](const Eigen::Vector3d& p) {
      return (p.head<2>() - Eigen::Vector2d(4.0, 0.05)).norm() < 0.5;
    };
    // a side never seen, reaching within unknown_clear_m (0.5 m) of the vehicle, where it stays
    // free
    const auto unseen = [](const Eigen::Vector3d& p) { return p.y() > 0.3; };
    FunctionMapView slow = view(pillar);
    slow.unknown_fn = unseen;
    // box readers of a predicate at the view's voxel centres
    const auto box = [&slow](std::function<bool(const Eigen::Vector3d&)> f) {
      return [&slow, f](const search::Index& first, const search::Index& size, std::uint8_t* out) {
        for (int z = 0; z < size.z(); ++z)
          for (int y = 0; y < size.y(); ++y)
            for (int x = 0; x < size.x(); ++x) {
              const search::Index j = first + search::Index(x, y, z);
              *out++ = f(slow.origin() +
                         (j.cast<double>() + Eigen::Vector3d::Constant(0.5)) * slow.resolution())
                           ? 1
                           : 0;
            }
      };
    };
    FunctionMapView blocked_only = slow;  // the rule near the vehicle read voxel by voxel
    blocked_only.blocked_box_fn = box(pillar);
    FunctionMapView both = blocked_only;  // and in bulk
    both.unknown_box_fn = box(unseen);
    TrajectoryManager a(p);
    a.setGlobal(straightLine(), 0.0);
    const UpdateReport ra = a.update(1.0, slow);
    ASSERT_TRUE(a.lastProblem());
    const search::Grid3& ga = a.lastProblem()->grid;
    long near_unknown = 0;
    for (long k = 0; k < ga.cellCount(); ++k)
      near_unknown += ga.data()[k] && !pillar(a.lastProblem()->frame.centre(ga.fromLinear(k)));
    EXPECT_GT(near_unknown, 0);  // the rule near the vehicle did block voxels the map has free
    if (radius == 0)
      near_unknown_at_radius_0 = near_unknown;
    else
      EXPECT_GT(near_unknown, near_unknown_at_radius_0);  // and more of them with the radius
    for (const MapView* bulk : {&blocked_only, &both}) {
      TrajectoryManager b(p);
      b.setGlobal(straightLine(), 0.0);
      const UpdateReport rb = b.update(1.0, *bulk);
      ASSERT_TRUE(b.lastProblem());
      const search::Grid3& gb = b.lastProblem()->grid;
      ASSERT_EQ(ga.size(), gb.size());
      long differ = 0;
      for (long k = 0; k < ga.cellCount(); ++k) differ += ga.data()[k] != gb.data()[k];
      EXPECT_EQ(differ, 0) << (bulk == &both ? "unknown in bulk" : "unknown voxel by voxel")
                           << ", radius " << radius;
      EXPECT_EQ(ra.outcome, rb.outcome);
      EXPECT_EQ(ra.detailText(), rb.detailText());
    }
  }
}

// M-JPS behind a recorder: every plan's problem and result, and the changes it was told of
class RecordingPlanner final : public Planner {
 public:
  struct Plan {
    search::Grid3 grid;
    GridFrame frame;
    BoundaryState start, end;
    std::optional<trajectory::UniformBspline> initial;
    LocalPlanResult result;
  };
  explicit RecordingPlanner(const LocalPlannerParams& p) : inner_(p) {}
  std::string name() const override { return "mjps"; }
  LocalPlanResult plan(const search::Grid3& grid, const GridFrame& frame, const BoundaryState& a,
                       const BoundaryState& b,
                       const std::optional<trajectory::UniformBspline>& initial) override {
    LocalPlanResult r = inner_.plan(grid, frame, a, b, initial);
    plans.push_back({search::Grid3(grid), frame, a, b, initial, r});
    return r;
  }
  void mapChanged(const search::Grid3& grid, const search::Index& lo,
                  const search::Index& hi) override {
    ++changes;
    inner_.mapChanged(grid, lo, hi);
  }
  std::vector<Plan> plans;
  int changes = 0;

 private:
  MJpsPlanner inner_;
};

// the kept search grid, updated where the map changed, and M-JPS's tables on it: every plan
// equals a plan by a new planner on a new grid holding the same voxels
TEST(TrajectoryManager, PlansOnTheKeptGridEqualPlansOnAFreshGridAfterRandomMapChanges) {
  long reused = 0, plans = 0, changes = 0, searched = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Eigen::Vector3d> pillars;  // x, y, radius
    FunctionMapView map = view([&pillars](const Eigen::Vector3d& p) {
      for (const Eigen::Vector3d& c : pillars)
        if ((p.head<2>() - c.head<2>()).norm() < c.z()) return true;
      return false;
    });
    ManagerParams p = params();
    p.grid_slack_m = 1.0;
    auto recorder = std::make_unique<RecordingPlanner>(p.local);
    RecordingPlanner* rec = recorder.get();
    TrajectoryManager m(p, std::move(recorder));
    m.setGlobal(straightLine(), 0.0);
    for (double t = 0; t < 7; t += 0.1) {
      // pillars appear (not on the vehicle) and disappear at random
      const Eigen::Vector3d here = m.evaluate(t, 0);
      if (u(rng) < 0.35) {
        const Eigen::Vector3d c(here.x() + 1.5 + 4 * u(rng), 1.4 * (2 * u(rng) - 1),
                                0.3 + 0.2 * u(rng));
        if ((c.head<2>() - here.head<2>()).norm() > c.z() + 0.8) pillars.push_back(c);
      }
      if (!pillars.empty() && u(rng) < 0.15)
        pillars.erase(pillars.begin() + static_cast<long>(u(rng) * pillars.size()));
      ++map.version_number;
      m.update(t, map);
    }
    EXPECT_EQ(m.localPlans(), static_cast<long>(rec->plans.size()));
    reused += m.gridReuses();
    plans += m.localPlans();
    changes += rec->changes;
    for (const RecordingPlanner::Plan& kept : rec->plans) {
      MJpsPlanner fresh(p.local);
      const LocalPlanResult r =
          fresh.plan(search::Grid3(kept.grid), kept.frame, kept.start, kept.end, kept.initial);
      searched += r.runs_computed > 0;
      ASSERT_EQ(r.status, kept.result.status) << "seed " << seed;
      ASSERT_EQ(r.guide, kept.result.guide) << "seed " << seed;
      ASSERT_EQ(r.spline.has_value(), kept.result.spline.has_value());
      if (r.spline) {
        EXPECT_EQ(r.spline->controlPoints(), kept.result.spline->controlPoints())
            << "seed " << seed;
      }
    }
  }
  // the case is exercised: plans that searched, on kept grids changed in between
  EXPECT_GT(searched, 5);
  EXPECT_GT(reused, plans / 4) << reused << " of " << plans;
  EXPECT_GT(changes, 5);
}

}  // namespace
}  // namespace quadsim::planner::manager
