#include "planner/map/voxel_map.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <set>

namespace quadsim::planner::map {
namespace {

// camera at `position` looking along world +x (optical z = world x, optical x = -y, y = -z)
Eigen::Isometry3d lookingAlongX(const Eigen::Vector3d& position) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  T.translation() = position;
  return T;
}

// depth image of a wall perpendicular to the optical axis at distance `d` (0: no return)
DepthImage wall(const CameraIntrinsics& k, float d) {
  DepthImage img{k.width, k.height, std::vector<float>(static_cast<size_t>(k.width) * k.height, d)};
  return img;
}

VoxelMapParams smallMap() {
  VoxelMapParams p;
  p.window_size = Eigen::Vector3d(12.8, 12.8, 6.4);
  p.inflation_radius = 0.29;  // 3 voxels: the expectations below count them
  return p;
}

const CameraIntrinsics kCamera = CameraIntrinsics::fromFovy(160, 120, 58);

// a scene of varying depth at pixel (u, v), with no-return and too-near pixels
float variedDepth(int u, int v) {
  if ((u * 7 + v * 3) % 97 == 0) return 0.1f;   // nearer than min_range
  if ((u / 40 + v / 30) % 5 == 0) return 0.0f;  // no return
  return 2.0f + 1.2f * std::sin(u / 17.0f) * std::cos(v / 11.0f);
}

// the image of variedDepth for camera k
DepthImage variedImage(const CameraIntrinsics& k) {
  DepthImage img{k.width, k.height, std::vector<float>(static_cast<size_t>(k.width) * k.height)};
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u)
      img.depth[static_cast<size_t>(v) * k.width + u] = variedDepth(u, v);
  return img;
}

TEST(VoxelMap, WallBecomesOccupiedAndSpaceBeforeItFree) {
  VoxelMap map(smallMap(), Eigen::Vector3d(0, 0, 1));
  const auto T = lookingAlongX(Eigen::Vector3d(0, 0, 1));
  for (int i = 0; i < 3; ++i) map.integrate(wall(kCamera, 3.0f), kCamera, T);  // 3 hits: occupied
  EXPECT_EQ(map.state(Eigen::Vector3d(3.02, 0.0, 1.0)), Occupancy::kOccupied);
  EXPECT_EQ(map.state(Eigen::Vector3d(1.5, 0.0, 1.0)), Occupancy::kFree);
  EXPECT_EQ(map.state(Eigen::Vector3d(4.0, 0.0, 1.0)), Occupancy::kUnknown);   // behind the wall
  EXPECT_EQ(map.state(Eigen::Vector3d(-1.0, 0.0, 1.0)), Occupancy::kUnknown);  // behind the camera
  // inflation reaches inflation_radius in front of the wall, not farther
  EXPECT_TRUE(map.inflatedOccupied(Eigen::Vector3d(2.85, 0.0, 1.0)));   // 2 voxels: 0.2 m
  EXPECT_FALSE(map.inflatedOccupied(Eigen::Vector3d(2.75, 0.0, 1.0)));  // 3 voxels: 0.3 m
  EXPECT_TRUE(map.segmentBlocked(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(5, 0, 1), false));
  EXPECT_FALSE(map.segmentBlocked(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(2, 0, 1), false));
  EXPECT_TRUE(
      map.segmentBlocked(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -3), true));  // unknown
}

TEST(VoxelMap, TwoHitsAreNotYetOccupied) {
  VoxelMap map(smallMap(), Eigen::Vector3d(0, 0, 1));
  const auto T = lookingAlongX(Eigen::Vector3d(0, 0, 1));
  for (int i = 0; i < 2; ++i) map.integrate(wall(kCamera, 3.0f), kCamera, T);
  EXPECT_EQ(map.state(Eigen::Vector3d(3.02, 0.0, 1.0)),
            Occupancy::kFree);  // p = 0.5 + evidence < 0.8
}

// a map that has seen a wall 3 m ahead of the camera pose T ten times (occupied at its clamp)
VoxelMap wallSeenTenTimes(const Eigen::Isometry3d& T) {
  VoxelMap map(smallMap(), Eigen::Vector3d(0, 0, 1));
  for (int i = 0; i < 10; ++i) map.integrate(wall(kCamera, 3.0f), kCamera, T);
  return map;
}

TEST(VoxelMap, ObstacleSeenThenGoneIsCleared) {
  const auto T = lookingAlongX(Eigen::Vector3d(0, 0, 1));
  VoxelMap map = wallSeenTenTimes(T);
  ASSERT_EQ(map.state(Eigen::Vector3d(3.02, 0.0, 1.0)), Occupancy::kOccupied);
  const std::uint64_t version = map.version();
  // the obstacle moves away: no returns, free space up to the 5 m range
  int frames = 0;
  while (map.state(Eigen::Vector3d(3.02, 0.0, 1.0)) == Occupancy::kOccupied && frames < 50) {
    map.integrate(wall(kCamera, 0.0f), kCamera, T);
    ++frames;
  }
  EXPECT_EQ(map.state(Eigen::Vector3d(3.02, 0.0, 1.0)), Occupancy::kFree);
  EXPECT_LE(frames, 6);  // from the upper clamp, (2.197 - 1.386) / 0.2 -> 5 misses
  // early termination skips some voxels in some frames: a few frames more clear the whole wall
  for (int i = 0; i < 4; ++i) map.integrate(wall(kCamera, 0.0f), kCamera, T);
  EXPECT_GT(map.version(), version);
  EXPECT_FALSE(map.inflatedOccupied(Eigen::Vector3d(2.85, 0.0, 1.0)));
  EXPECT_EQ(map.state(Eigen::Vector3d(4.5, 0.0, 1.0)), Occupancy::kFree);  // cleared to max range
}

// a pixel without a measurement (NaN: dropout, a failed stereo match) changes nothing, while one
// without a return (0, +inf) clears its ray to the range
TEST(VoxelMap, PixelsWithoutAMeasurementLeaveTheMapAlone) {
  const auto T = lookingAlongX(Eigen::Vector3d(0, 0, 1));
  VoxelMap map = wallSeenTenTimes(T);
  ASSERT_EQ(map.state(Eigen::Vector3d(3.02, 0.0, 1.0)), Occupancy::kOccupied);
  const std::uint64_t version = map.version();
  for (int i = 0; i < 20; ++i)
    map.integrate(wall(kCamera, std::numeric_limits<float>::quiet_NaN()), kCamera, T);
  EXPECT_EQ(map.version(), version);
  EXPECT_EQ(map.state(Eigen::Vector3d(3.02, 0.0, 1.0)), Occupancy::kOccupied);
  EXPECT_EQ(map.state(Eigen::Vector3d(4.5, 0.0, 1.0)), Occupancy::kUnknown);
  for (int i = 0; i < 20; ++i)
    map.integrate(wall(kCamera, std::numeric_limits<float>::infinity()), kCamera, T);
  EXPECT_EQ(map.state(Eigen::Vector3d(3.02, 0.0, 1.0)), Occupancy::kFree);
}

// core_clearing: a ray that crosses only the corner of an occupied voxel (an obstacle's
// surface voxel seen edge-on) does not clear it; one through its core does
TEST(VoxelMap, WithCoreClearingGrazingRaysDoNotEraseAnOccupiedVoxel) {
  VoxelMapParams p = smallMap();
  p.core_clearing = true;
  VoxelMap map(p, Eigen::Vector3d(0, 0, 1));
  CameraIntrinsics one;  // a single pixel on the optical axis
  one.width = one.height = 1;
  one.fx = one.fy = 100;
  one.cx = one.cy = 0;
  const Index v = map.toIndex(Eigen::Vector3d(2.05, 0.05, 1.05));
  map.setState(v, Occupancy::kOccupied);
  // the axis crosses the voxel 0.064 m (0.64 voxel) from its centre, no return: free space
  for (int i = 0; i < 20; ++i)
    map.integrate(wall(one, 0.0f), one, lookingAlongX(Eigen::Vector3d(0, 0.005, 1.005)));
  EXPECT_EQ(map.state(v), Occupancy::kOccupied);
  EXPECT_EQ(map.state(Eigen::Vector3d(1.05, 0.005, 1.005)), Occupancy::kFree);  // before it
  EXPECT_EQ(map.state(Eigen::Vector3d(3.05, 0.005, 1.005)), Occupancy::kFree);  // beyond it
  // through the centre: cleared
  for (int i = 0; i < 20; ++i)
    map.integrate(wall(one, 0.0f), one, lookingAlongX(Eigen::Vector3d(0, 0.05, 1.05)));
  EXPECT_EQ(map.state(v), Occupancy::kFree);
  // off (the default): the grazing ray clears it
  VoxelMap plain(smallMap(), Eigen::Vector3d(0, 0, 1));
  plain.setState(v, Occupancy::kOccupied);
  for (int i = 0; i < 20; ++i)
    plain.integrate(wall(one, 0.0f), one, lookingAlongX(Eigen::Vector3d(0, 0.005, 1.005)));
  EXPECT_EQ(plain.state(v), Occupancy::kFree);
}

TEST(VoxelMap, ChangeTrackingBoundsWhatChanged) {
  VoxelMap map(smallMap(), Eigen::Vector3d(0, 0, 1));
  const auto T = lookingAlongX(Eigen::Vector3d(0, 0, 1));
  for (int i = 0; i < 5; ++i) map.integrate(wall(kCamera, 3.0f), kCamera, T);
  const std::uint64_t v = map.version();
  // a fourth frame of the same scene with the wall saturated: no state changes, same version
  const MapUpdate& u = map.integrate(wall(kCamera, 3.0f), kCamera, T);
  EXPECT_FALSE(u.changed);
  EXPECT_EQ(map.version(), v);
  // set one voxel: the box is that voxel, the inflated box that voxel plus the radius
  const Index i = map.toIndex(Eigen::Vector3d(1.0, 0.5, 1.0));
  map.setState(i, Occupancy::kOccupied);
  EXPECT_EQ(map.lastUpdate().changed_min, i);
  EXPECT_EQ(map.lastUpdate().changed_max, i);
  EXPECT_EQ(map.lastUpdate().inflated_min, i - Index::Constant(3));
  EXPECT_GT(map.version(), v);
}

TEST(VoxelMap, RollingWindowKeepsItsContentsWhenItMoves) {
  VoxelMapParams p = smallMap();
  VoxelMap map(p, Eigen::Vector3d(0, 0, 1));
  // a few occupied voxels spread over the window
  std::vector<Index> occupied;
  for (int k = -5; k <= 5; ++k)
    occupied.push_back(map.toIndex(Eigen::Vector3d(0.7 * k, 0.3 * k, 1.0)));
  for (const Index& i : occupied) map.setState(i, Occupancy::kOccupied);
  map.setState(map.toIndex(Eigen::Vector3d(1.0, 1.0, 1.0)), Occupancy::kFree);

  ASSERT_TRUE(map.recenter(Eigen::Vector3d(5.5, -1.5, 1.2)));  // x = -3.5 .. -1.4 leave
  for (const Index& i : occupied) {
    if (map.inWindow(i))
      EXPECT_EQ(map.state(i), Occupancy::kOccupied) << i.transpose();
    else
      EXPECT_EQ(map.state(i), Occupancy::kUnknown);
  }
  EXPECT_EQ(map.state(Eigen::Vector3d(1.0, 1.0, 1.0)), Occupancy::kFree);
  // inflation equals a from-scratch count everywhere near the occupied voxels
  const int r = 3;
  for (const Index& c : occupied)
    for (int z = -r - 1; z <= r + 1; ++z)
      for (int y = -r - 1; y <= r + 1; ++y)
        for (int x = -r - 1; x <= r + 1; ++x) {
          const Index n = c + Index(x, y, z);
          if (!map.inWindow(n)) continue;
          bool expected = false;
          for (const Index& o : occupied)
            expected = expected ||
                       (map.inWindow(o) &&
                        (o - n).cast<double>().norm() * p.resolution <= p.inflation_radius + 1e-9);
          ASSERT_EQ(map.inflatedOccupied(n), expected) << n.transpose();
        }
  // a small move does not recentre
  EXPECT_FALSE(map.recenter(Eigen::Vector3d(5.6, -1.5, 1.2)));
}

// a box read at once equals inflatedOccupied() (and state() == kUnknown) voxel by voxel, also
// where the box reaches beyond the window (outside: not occupied) and after the window moved
// (rolling storage)
TEST(VoxelMap, BoxReadsEqualVoxelQueries) {
  VoxelMap map(smallMap(), Eigen::Vector3d(0, 0, 1));
  for (int k = -5; k <= 5; ++k)
    map.setState(map.toIndex(Eigen::Vector3d(0.7 * k, 0.3 * k, 1.0)), Occupancy::kOccupied);
  ASSERT_TRUE(map.recenter(Eigen::Vector3d(1.7, -0.9, 1.1)));
  // and voxels on every face of the window: a read past a face that wrapped round the rolling
  // storage would find their inflation on the opposite side
  const Index lo = map.windowOrigin(), hi = lo + map.windowSize() - Index::Ones();
  for (int a = 0; a < 3; ++a)
    for (const int at : {lo[a], hi[a]}) {
      Index i = lo + map.windowSize() / 2;
      i[a] = at;
      map.setState(i, Occupancy::kOccupied);
    }
  const Index first = map.windowOrigin() - Index(4, 3, 2), size = map.windowSize() + Index(9, 5, 3);
  map.setState(lo + map.windowSize() / 3, Occupancy::kFree);
  std::vector<std::uint8_t> box(static_cast<size_t>(size.prod()), 7), unknown = box;
  map.inflatedOccupiedBox(first, size, box.data());
  map.unknownBox(first, size, unknown.data());
  long occupied = 0, known = 0;
  size_t k = 0;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x, ++k) {
        const Index i = first + Index(x, y, z);
        ASSERT_EQ(box[k], map.inflatedOccupied(i) ? 1 : 0) << i.transpose();
        ASSERT_EQ(unknown[k], map.state(i) == Occupancy::kUnknown ? 1 : 0) << i.transpose();
        occupied += box[k];
        known += !unknown[k];
      }
  EXPECT_GT(occupied, 0);
  EXPECT_GT(known, 0);
}

TEST(VoxelMap, WindowMovesKeepInflationExact) {
  // moves along and across axes, backwards and one jump farther than the window: after each,
  // occupancy and inflation equal a map built from scratch at the new place, and clearing every
  // occupied voxel leaves no inflation behind (the counts neither over- nor underflow)
  VoxelMapParams p = smallMap();
  p.window_size = Eigen::Vector3d(3.2, 3.2, 1.6);  // 32 x 32 x 16 voxels
  VoxelMap map(p, Eigen::Vector3d(0, 0, 1));
  std::vector<Index> occupied;
  unsigned state = 12345;
  auto next = [&state](int n) {
    state = state * 1103515245u + 12345u;
    return static_cast<int>((state >> 16) % static_cast<unsigned>(n));
  };
  const std::vector<Eigen::Vector3d> path = {{1.3, 0, 1},      {1.3, 1.7, 1}, {-0.4, 0.2, 0.1},
                                             {-0.4, 0.2, 2.9}, {9.0, -7, 1},  {7.6, -5.5, 1.6}};
  for (const Eigen::Vector3d& at : path) {
    // new occupied voxels all over the current window
    for (int n = 0; n < 60; ++n) {
      const Index i =
          map.windowOrigin() +
          Index(next(map.windowSize().x()), next(map.windowSize().y()), next(map.windowSize().z()));
      map.setState(i, Occupancy::kOccupied);
      occupied.push_back(i);
    }
    ASSERT_TRUE(map.recenter(at)) << at.transpose();
    // voxels that left the window are forgotten, also when they come back
    std::erase_if(occupied, [&](const Index& i) { return !map.inWindow(i); });
    VoxelMap fresh(p, at);
    ASSERT_EQ(fresh.windowOrigin(), map.windowOrigin());
    for (const Index& i : occupied) fresh.setState(i, Occupancy::kOccupied);
    const Index o = map.windowOrigin(), s = map.windowSize();
    for (int z = o.z(); z < o.z() + s.z(); ++z)
      for (int y = o.y(); y < o.y() + s.y(); ++y)
        for (int x = o.x(); x < o.x() + s.x(); ++x) {
          const Index i(x, y, z);
          ASSERT_EQ(map.state(i) == Occupancy::kOccupied, fresh.state(i) == Occupancy::kOccupied)
              << i.transpose() << " after the move to " << at.transpose();
          ASSERT_EQ(map.inflatedOccupied(i), fresh.inflatedOccupied(i))
              << i.transpose() << " after the move to " << at.transpose();
        }
  }
  for (const Index& i : occupied) map.setState(i, Occupancy::kFree);
  const Index o = map.windowOrigin(), s = map.windowSize();
  for (int z = o.z(); z < o.z() + s.z(); ++z)
    for (int y = o.y(); y < o.y() + s.y(); ++y)
      for (int x = o.x(); x < o.x() + s.x(); ++x)
        ASSERT_FALSE(map.inflatedOccupied(Index(x, y, z))) << Index(x, y, z).transpose();
}

TEST(VoxelMap, BandsOnThreadsGiveTheMapOfOneThread) {
  // a scene of varying depth with no-return and too-near pixels, seen from a few poses: the
  // map integrated in 2 and 3 bands of rows (threads) has the one-thread map's occupied voxels
  // and inflation exactly, and its free voxels plus a few more (rays of different bands do not
  // merge, so a band boundary casts a few rays the one thread skips)
  const CameraIntrinsics k = CameraIntrinsics::fromFovy(320, 240, 58);
  const DepthImage img = variedImage(k);
  auto build = [&](int threads) {
    VoxelMapParams p = smallMap();
    p.threads = threads;
    VoxelMap map(p, Eigen::Vector3d(0, 0, 1));
    for (int i = 0; i < 4; ++i)
      map.integrate(img, k, lookingAlongX(Eigen::Vector3d(0.3 * i, 0.1 * i, 1.0 + 0.05 * i)));
    return map;
  };
  const VoxelMap one = build(1);
  for (int threads : {2, 3}) {
    const VoxelMap many = build(threads);
    const Index o = one.windowOrigin(), s = one.windowSize();
    int occupied = 0, free = 0, extra_free = 0;
    for (int z = o.z(); z < o.z() + s.z(); ++z)
      for (int y = o.y(); y < o.y() + s.y(); ++y)
        for (int x = o.x(); x < o.x() + s.x(); ++x) {
          const Index i(x, y, z);
          const Occupancy a = one.state(i), b = many.state(i);
          if (a != b) {
            ASSERT_TRUE(a == Occupancy::kUnknown && b == Occupancy::kFree)
                << i.transpose() << " with " << threads << ": " << toString(a) << " vs "
                << toString(b);
            ++extra_free;
          }
          ASSERT_EQ(one.inflatedOccupied(i), many.inflatedOccupied(i)) << i.transpose();
          occupied += a == Occupancy::kOccupied;
          free += a == Occupancy::kFree;
        }
    EXPECT_LE(extra_free, free / 1000) << threads;  // 9 of 45,456 with 2 and 3 threads together
    EXPECT_GT(occupied, 1000);  // the scene is seen: the comparison is not between empty maps
    EXPECT_GT(free, 10000);
  }
}

TEST(VoxelMap, EveryReturnsVoxelIsHit) {
  // the pixels the integration skips (their ray ends in a voxel an earlier pixel of the row or
  // the row above ended in) lose no hit: after three frames of a scene of varying depth, the
  // occupied voxels are exactly those the returns end in (end points computed here in double;
  // those within 1e-3 voxel of a face may fall on either side)
  const CameraIntrinsics k = CameraIntrinsics::fromFovy(320, 240, 58);
  const DepthImage img = variedImage(k);
  const VoxelMapParams p = smallMap();
  VoxelMap map(p, Eigen::Vector3d(0, 0, 1));
  const Eigen::Isometry3d T = lookingAlongX(Eigen::Vector3d(0.05, 0.02, 1.03));
  for (int i = 0; i < 3; ++i) map.integrate(img, k, T);
  std::set<std::array<int, 3>> sure, possible;
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const double z = img.at(u, v);
      if (z < p.min_range || z > p.max_range) continue;
      const Eigen::Vector3d end =
          T * Eigen::Vector3d(z * (u - k.cx) / k.fx, z * (v - k.cy) / k.fy, z) / p.resolution;
      const Eigen::Vector3d lo = (end.array() - 1e-3).floor(), hi = (end.array() + 1e-3).floor();
      if (lo == hi) sure.insert({int(lo.x()), int(lo.y()), int(lo.z())});
      for (int c = 0; c < 8; ++c)
        possible.insert(
            {int((c & 1 ? hi : lo).x()), int((c & 2 ? hi : lo).y()), int((c & 4 ? hi : lo).z())});
    }
  for (const auto& i : sure)
    ASSERT_EQ(map.state(Index(i[0], i[1], i[2])), Occupancy::kOccupied)
        << i[0] << " " << i[1] << " " << i[2];
  int occupied = 0;
  map.forEachOccupied([&](const Index& i) {
    ++occupied;
    EXPECT_TRUE(possible.count({i.x(), i.y(), i.z()})) << i.transpose();
  });
  EXPECT_GT(sure.size(), 1000u);  // the scene is seen
  EXPECT_LE(static_cast<size_t>(occupied), possible.size());
}

TEST(VoxelMap, PixelStrideIsTheSubsampledImage) {
  // integrating every second pixel of each second row equals integrating the image made of
  // those pixels, with the intrinsics scaled to it (fx, cx chosen so that both give the same
  // ray directions to the bit): the pass that picks the pixels to look at skips by stride
  CameraIntrinsics k;
  k.width = 320;
  k.height = 240;
  k.fx = k.fy = 256;
  k.cx = 160;
  k.cy = 128;
  CameraIntrinsics half = k;
  half.width = 160;
  half.height = 120;
  half.fx = half.fy = 128;
  half.cx = 80;
  half.cy = 64;
  DepthImage img{k.width, k.height, std::vector<float>(static_cast<size_t>(k.width) * k.height)};
  DepthImage sub{half.width, half.height,
                 std::vector<float>(static_cast<size_t>(half.width) * half.height)};
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      img.depth[static_cast<size_t>(v) * k.width + u] = variedDepth(u, v);
      if (u % 2 == 0 && v % 2 == 0)
        sub.depth[static_cast<size_t>(v / 2) * half.width + u / 2] = variedDepth(u, v);
    }
  VoxelMapParams strided = smallMap();
  strided.pixel_stride = 2;
  VoxelMap a(strided, Eigen::Vector3d(0, 0, 1)), b(smallMap(), Eigen::Vector3d(0, 0, 1));
  for (int i = 0; i < 3; ++i) {
    const auto T = lookingAlongX(Eigen::Vector3d(0.3 * i, 0.1 * i, 1.0 + 0.05 * i));
    const MapUpdate ua = a.integrate(img, k, T), ub = b.integrate(sub, half, T);
    EXPECT_EQ(ua.hit_voxels, ub.hit_voxels);
    EXPECT_EQ(ua.free_voxels, ub.free_voxels);
  }
  const Index o = a.windowOrigin(), s = a.windowSize();
  int occupied = 0;
  for (int z = o.z(); z < o.z() + s.z(); ++z)
    for (int y = o.y(); y < o.y() + s.y(); ++y)
      for (int x = o.x(); x < o.x() + s.x(); ++x) {
        const Index i(x, y, z);
        ASSERT_EQ(a.state(i), b.state(i)) << i.transpose();
        occupied += a.state(i) == Occupancy::kOccupied;
      }
  EXPECT_GT(occupied, 300);  // the scene is seen
}

TEST(VoxelMap, FramesFromOutsideTheWindowAreIgnored) {
  VoxelMap map(smallMap(), Eigen::Vector3d(0, 0, 1));
  const MapUpdate& u =
      map.integrate(wall(kCamera, 3.0f), kCamera, lookingAlongX(Eigen::Vector3d(50, 0, 1)));
  EXPECT_TRUE(u.camera_outside_window);
  EXPECT_EQ(map.version(), 0u);
  EXPECT_EQ(map.state(Eigen::Vector3d(53, 0, 1)), Occupancy::kUnknown);
}

TEST(VoxelMap, RejectsBadParameters) {
  VoxelMapParams p;
  p.p_hit = 0.4;
  EXPECT_THROW(VoxelMap{p}, std::invalid_argument);
  p = VoxelMapParams{};
  p.resolution = 0;
  EXPECT_THROW(VoxelMap{p}, std::invalid_argument);
}

}  // namespace
}  // namespace quadsim::planner::map

namespace quadsim::planner::map {
namespace {

// the distance to the nearest occupied voxel, against brute force over the occupied set
TEST(VoxelMap, ObstacleDistanceIsTheNearestOccupiedVoxelWithinTheRadius) {
  VoxelMap map(smallMap(), Eigen::Vector3d(1, 1, 1));
  const std::vector<Index> occupied{map.toIndex(Eigen::Vector3d(1.0, 1.0, 1.0)),
                                    map.toIndex(Eigen::Vector3d(1.25, 1.1, 1.0))};
  for (const Index& i : occupied) map.setState(i, Occupancy::kOccupied);
  const double r = smallMap().inflation_radius, res = smallMap().resolution;
  int within = 0;
  for (int dz = -4; dz <= 4; ++dz)
    for (int dy = -4; dy <= 4; ++dy)
      for (int dx = -4; dx <= 4; ++dx) {
        const Index i = occupied[0] + Index(dx, dy, dz);
        double best = 1e9;
        for (const Index& o : occupied) best = std::min(best, (i - o).cast<double>().norm() * res);
        const double d = map.obstacleDistance(i);
        if (best <= r + 1e-9) {
          ++within;
          EXPECT_NEAR(d, best, 1e-9) << i.transpose();
          EXPECT_TRUE(map.inflatedOccupied(i));
        } else {
          EXPECT_NEAR(d, r + res, 1e-9) << i.transpose();
        }
      }
  EXPECT_GT(within, 100);
}

}  // namespace
}  // namespace quadsim::planner::map

namespace quadsim::planner::map {
namespace {

// forEachOccupied walks the rolling storage: after the window moved, it still visits each
// occupied voxel of the window exactly once, and nothing else
TEST(VoxelMap, ForEachOccupiedVisitsEachOccupiedVoxelOfTheWindowOnce) {
  VoxelMapParams p;
  p.window_size = Eigen::Vector3d(3.2, 3.2, 1.6);
  p.recenter_distance = 0.5;
  VoxelMap map(p, Eigen::Vector3d(0, 0, 0.8));
  std::uint64_t state = 12345;
  const auto next = [&state](int n) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<int>((state >> 33) % static_cast<std::uint64_t>(n));
  };
  const auto scatter = [&] {
    for (int k = 0; k < 400; ++k) {
      const Index i =
          map.windowOrigin() +
          Index(next(map.windowSize().x()), next(map.windowSize().y()), next(map.windowSize().z()));
      map.setState(i, next(3) ? Occupancy::kOccupied : Occupancy::kFree);
    }
  };
  scatter();
  for (const Eigen::Vector3d& to :
       {Eigen::Vector3d(1.3, -0.7, 0.8), Eigen::Vector3d(2.9, 0.4, 1.1)}) {
    ASSERT_TRUE(map.recenter(to));
    scatter();
    std::set<std::array<int, 3>> expected, seen;
    const Index& o = map.windowOrigin();
    const Index& n = map.windowSize();
    for (int z = o.z(); z < o.z() + n.z(); ++z)
      for (int y = o.y(); y < o.y() + n.y(); ++y)
        for (int x = o.x(); x < o.x() + n.x(); ++x)
          if (map.state(Index(x, y, z)) == Occupancy::kOccupied) expected.insert({x, y, z});
    map.forEachOccupied([&](const Index& i) {
      EXPECT_TRUE(map.inWindow(i)) << i.transpose();
      EXPECT_TRUE(seen.insert({i.x(), i.y(), i.z()}).second) << "twice: " << i.transpose();
    });
    EXPECT_GT(expected.size(), 200u);
    EXPECT_EQ(seen, expected);
  }
}

}  // namespace
}  // namespace quadsim::planner::map
