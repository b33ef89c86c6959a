#include "planner/manager/voxel_map_view.hpp"

#include "planner/manager/trajectory_manager.hpp"

#include <gtest/gtest.h>

#include <random>

namespace quadsim::planner::manager {
namespace {

const Eigen::Vector3d Z = Eigen::Vector3d::Zero();

// a voxel map that has seen, from (0, 0, 1) looking along +x, a pillar 0.6 m wide at x = 3
map::VoxelMap pillarSeen() {
  map::VoxelMapParams p;
  p.window_size = Eigen::Vector3d(12.8, 12.8, 6.4);
  map::VoxelMap m(p, Eigen::Vector3d(0, 0, 1));
  const map::CameraIntrinsics k = map::CameraIntrinsics::fromFovy(160, 120, 58);
  map::DepthImage img{k.width, k.height,
                      std::vector<float>(static_cast<size_t>(k.width * k.height), 0.0f)};
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const double lateral = (u - k.cx) / k.fx * 3.0;  // optical x at 3 m depth
      if (std::abs(lateral) < 0.3) img.depth[v * k.width + u] = 3.0f;
    }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // optical z = world x
  T.translation() = Eigen::Vector3d(0, 0, 1);
  for (int i = 0; i < 3; ++i) m.integrate(img, k, T);
  return m;
}

TEST(VoxelMapView, AnswersAsTheMapAndReadsBoxesAsItsVoxels) {
  const map::VoxelMap m = pillarSeen();
  const VoxelMapView view = voxelMapView(m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(-1, 6), uy(-3, 3), uz(0, 2);
  int blocked = 0, unknown = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));
    ASSERT_EQ(view.blocked(p), m.inflatedOccupied(p));
    ASSERT_EQ(view.unknown(p), m.state(p) == map::Occupancy::kUnknown);
    ASSERT_EQ(view.clearance(p), m.obstacleDistance(p));
    blocked += view.blocked(p);
    unknown += view.unknown(p);
  }
  EXPECT_GT(blocked, 0);  // the pillar is in the map
  EXPECT_GT(unknown, 0);  // and the space behind it is not seen
  // a box read in bulk equals the voxels read one by one at their centres
  // the voxels from (2, -1.5, 0.5) on: the pillar's front and the unknown space behind it
  const search::Index first =
      ((Eigen::Vector3d(2, -1.5, 0.5) - view.origin()) / 0.1).array().floor().cast<int>().matrix();
  const search::Index size(25, 30, 10);
  std::vector<std::uint8_t> bulk(static_cast<size_t>(size.prod())), unknown_bulk(bulk.size());
  const GridFrame frame{view.origin() + first.cast<double>() * view.resolution(),
                        view.resolution()};
  view.blockedBox(frame, size, bulk.data());
  view.unknownBox(frame, size, unknown_bulk.data());
  int bulk_blocked = 0;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const search::Index j = first + search::Index(x, y, z);
        const Eigen::Vector3d c = view.origin() + (j.cast<double>().array() + 0.5).matrix() * 0.1;
        const size_t i = static_cast<size_t>(x + size.x() * (y + size.y() * z));
        ASSERT_EQ(bulk[i] != 0, view.blocked(c)) << x << " " << y << " " << z;
        ASSERT_EQ(unknown_bulk[i] != 0, view.unknown(c)) << x << " " << y << " " << z;
        bulk_blocked += bulk[i];
      }
  EXPECT_GT(bulk_blocked, 0);
}

// the manager flies round what the voxel map shows through the view
TEST(VoxelMapView, TheManagerReplansRoundWhatTheMapHolds) {
  const map::VoxelMap m = pillarSeen();
  const VoxelMapView view = voxelMapView(m);
  ManagerParams p;
  p.local.optimizer.max_velocity = 2.0;
  p.local.optimizer.max_acceleration = 3.0;
  // this map has seen only the rays to the pillar, at rest: the unknown space beside them,
  // near the vehicle, would block every way (unknown_radius_m), so the rule keeps to points
  p.unknown_radius_m = 0;
  TrajectoryManager manager(p);
  manager.setGlobal(trajectory::minimumSnap({{0, 0, 1}, {6, 0, 1}},
                                            trajectory::BoundaryState{{0, 0, 1}, Z, Z}, 2.0, 3.0),
                    0.0);
  ASSERT_GE(manager.firstCollision(0, manager.endTime(), view), 0);
  const UpdateReport r = manager.update(0.0, view);
  ASSERT_EQ(r.outcome, UpdateOutcome::kReplanned) << r.detailText();
  EXPECT_LT(manager.firstCollision(0, manager.endTime(), view), 0);
}

// a planner that finds nothing: what the manager does with no plan
class NoPlanPlanner final : public Planner {
 public:
  std::string name() const override { return "none"; }
  LocalPlanResult plan(const search::Grid3&, const GridFrame&, const trajectory::BoundaryState&,
                       const trajectory::BoundaryState&,
                       const std::optional<trajectory::UniformBspline>&) override {
    LocalPlanResult r;
    r.status = LocalPlanStatus::kNoPath;
    return r;
  }
};

// a column of occupied voxels at x = 3, `voxels` voxel rows beside the line y = 0 (between
// voxel centres: voxels x 0.1 m), the space round it observed free unless `unknown_around`;
// `unseen_side`: the column of voxels two rows nearer the line never observed
map::VoxelMap columnBeside(int voxels, bool unknown_around = false, bool unseen_side = false) {
  map::VoxelMapParams p;
  p.window_size = Eigen::Vector3d(12.8, 12.8, 6.4);
  map::VoxelMap m(p, Eigen::Vector3d(0, 0, 1));
  if (!unknown_around)
    for (int x = -10; x < 70; ++x)
      for (int y = -20; y <= 20; ++y)
        for (int z = 0; z < 20; ++z) m.setState(map::Index(x, y, z), map::Occupancy::kFree);
  for (int z = 0; z < 20; ++z) {
    m.setState(map::Index(30, voxels, z), map::Occupancy::kOccupied);
    if (unseen_side) m.setState(map::Index(30, voxels - 2, z), map::Occupancy::kUnknown);
  }
  return m;
}

// with no plan and the collision close, the vehicle brakes, unless its trajectory only crosses
// the inflated margin farther than brake_clearance_m from the obstacle: then it is kept
TEST(VoxelMapView, NoPlanBrakesUnlessTheTrajectoryOnlyCrossesTheOuterMargin) {
  const auto outcome = [](const map::VoxelMap& m, double brake_clearance,
                          const std::optional<Eigen::AlignedBox3d>& bounds = std::nullopt) {
    const VoxelMapView view = voxelMapView(m, bounds);
    ManagerParams p;
    p.local.optimizer.max_velocity = 2.0;
    p.local.optimizer.max_acceleration = 3.0;
    p.brake_clearance_m = brake_clearance;
    TrajectoryManager manager(p, std::make_unique<NoPlanPlanner>());
    manager.setGlobal(trajectory::minimumSnap({{0, 0, 1}, {6, 0, 1}},
                                              trajectory::BoundaryState{{0, 0, 1}, Z, Z}, 2.0, 3.0),
                      0.0);
    const double t_hit = manager.firstCollision(0, manager.endTime(), view);
    EXPECT_GT(t_hit, 1.0);
    const double now = t_hit - 1.0;
    const Eigen::Vector3d ahead = manager.evaluate(now + 1.5, 0);
    const UpdateReport r = manager.update(now, view);
    if (r.outcome == UpdateOutcome::kKeptInMargin) {
      // the trajectory is the one it was
      EXPECT_FALSE(manager.braking());
      EXPECT_NEAR((manager.evaluate(now + 1.5, 0) - ahead).norm(), 0, 1e-12);
    }
    if (r.outcome == UpdateOutcome::kEmergencyStop) {
      EXPECT_TRUE(manager.braking());
    }
    return r.outcome;
  };
  // 0.4 m from the line: within the inflation (0.4), beyond 0.35
  const map::VoxelMap outer = columnBeside(4);
  EXPECT_EQ(outcome(outer, 0.35), UpdateOutcome::kKeptInMargin);
  EXPECT_EQ(outcome(outer, 0.45), UpdateOutcome::kEmergencyStop);
  // 0.2 m from it
  EXPECT_EQ(outcome(columnBeside(2), 0.3), UpdateOutcome::kEmergencyStop);
  // unknown space near the vehicle or near the margin crossed (the obstacle's side may be
  // nearer than seen), or bounds the trajectory leaves, are no margin
  EXPECT_EQ(outcome(columnBeside(4, true), 0.3), UpdateOutcome::kEmergencyStop);
  EXPECT_EQ(outcome(columnBeside(4, false, true), 0.3), UpdateOutcome::kEmergencyStop);
  const VoxelMapView bounded = voxelMapView(
      outer, Eigen::AlignedBox3d(Eigen::Vector3d(-1, -5, 0), Eigen::Vector3d(4, 5, 3)));
  EXPECT_TRUE(bounded.blockedNearer(Eigen::Vector3d(4.5, 0, 1), 0.3));
  EXPECT_FALSE(bounded.blockedNearer(Eigen::Vector3d(3, 0, 1), 0.3));
  EXPECT_TRUE(bounded.blocked(Eigen::Vector3d(3, 0, 1)));
  EXPECT_TRUE(bounded.blockedNearer(Eigen::Vector3d(3, 0.2, 1), 0.3));
}

// a pillar seen only from far to its side: occupied voxels on the face the camera saw, 0.55 m
// from the line y = 0 (beyond the 0.4 m inflation), the rest of it unknown and 0.15 m from the
// line, the space round it observed free. Flown along the line with the unknown-space rule at
// its defaults, the trajectory is no longer clear once the pillar is near (1.4 m ahead): unknown
// space within the vehicle's radius of it counts as blocked, as an occupied voxel's inflation would
TEST(VoxelMapView, AnUnseenSideOfAPillarIsNotSkirtedCloserThanTheVehicleRadius) {
  map::VoxelMapParams mp;
  mp.window_size = Eigen::Vector3d(12.8, 12.8, 6.4);
  map::VoxelMap m(mp, Eigen::Vector3d(0, 0, 1));
  for (int x = -10; x < 70; ++x)
    for (int y = -20; y <= 20; ++y)
      for (int z = 0; z < 20; ++z) {
        const bool pillar = x >= 30 && x <= 35 && y >= 1 && y <= 6;
        const bool seen_face = pillar && x == 30 && y >= 5;
        m.setState(map::Index(x, y, z), seen_face ? map::Occupancy::kOccupied
                                        : pillar  ? map::Occupancy::kUnknown
                                                  : map::Occupancy::kFree);
      }
  const VoxelMapView view = voxelMapView(m);
  const auto fly = [&](const ManagerParams& p) {
    TrajectoryManager manager(p);
    manager.setGlobal(trajectory::minimumSnap({{0, 0, 1}, {6, 0, 1}},
                                              trajectory::BoundaryState{{0, 0, 1}, Z, Z}, 2.0, 3.0),
                      0.0);
    EXPECT_LT(manager.firstCollision(0, manager.endTime(), view), 0);  // the map alone: clear
    double now = 0;
    while (manager.evaluate(now, 0).x() < 1.6) now += 0.01;  // the pillar 1.4 m ahead
    const UpdateReport r = manager.update(now, view);
    // the trajectory flown from here, to the pillar's far end: its least distance to the
    // centres of the pillar's unknown voxels nearest the line (x 3.05-3.55, y 0.15-0.45 m)
    double nearest = 1e9;
    for (double t = now; manager.evaluate(t, 0).x() < 3.7 && t < manager.endTime(); t += 0.01) {
      const Eigen::Vector3d q = manager.evaluate(t, 0);
      const double dx = std::max({3.05 - q.x(), q.x() - 3.55, 0.0});
      const double dy = std::max({0.15 - q.y(), q.y() - 0.45, 0.0});
      nearest = std::min(nearest, std::hypot(dx, dy));
    }
    return std::make_pair(r.outcome, nearest);
  };
  ManagerParams p;
  p.local.optimizer.max_velocity = 2.0;
  p.local.optimizer.max_acceleration = 3.0;
  ManagerParams point_rule = p;
  point_rule.unknown_radius_m = 0;
  const auto [skirted, skirted_by] = fly(point_rule);
  EXPECT_EQ(skirted, UpdateOutcome::kClear);
  EXPECT_LT(skirted_by, 0.19);
  const auto [outcome, nearest] = fly(p);
  ASSERT_EQ(outcome, UpdateOutcome::kReplanned);
  EXPECT_GE(nearest, 0.19);
}

}  // namespace
}  // namespace quadsim::planner::manager
