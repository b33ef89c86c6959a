#pragma once
// The map as the planner sees it: an interface (occupancy, unknown space, clearance, box reads)
// that the voxel map implements (voxel_map_view.hpp), one made of functions for tests and
// simple maps, and the trajectory manager's views that add its rules near the vehicle.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <limits>

#include "planner/manager/planner.hpp"

namespace quadsim::planner::manager {

/// The map as the manager sees it: blocked(p) is the inflated occupancy (what unknown space
/// counts as is the implementation's choice; see ManagerParams::unknown_near_m for the
/// manager's own rule), on voxels of resolution() whose voxel j is centred at
/// origin() + (j + 0.5) resolution().
class MapView {
 public:
  virtual ~MapView() = default;
  double resolution() const { return resolution_; }          ///< m per voxel
  const Eigen::Vector3d& origin() const { return origin_; }  ///< m, corner of voxel 0
  /// Changes whenever the map does; 0: unknown, every update counts as a map update.
  virtual std::uint64_t version() const { return 0; }
  virtual bool blocked(const Eigen::Vector3d& p) const = 0;
  /// Whether unknown() tells space never observed (ManagerParams::unknown_near_m).
  virtual bool knowsUnknown() const { return false; }
  virtual bool unknown(const Eigen::Vector3d& p) const;
  /// Whether clearance() tells the distance from p to the nearest occupied voxel (any value
  /// above the inflation radius where none is within it). With it, a vehicle inside the
  /// inflated map may only move to points at least as far from the obstacle
  /// (ManagerParams::start_clear_m); without it, anywhere within start_clear_m.
  virtual bool knowsClearance() const { return false; }
  virtual double clearance(const Eigen::Vector3d& p) const;
  /// Whether p is blocked other than by the outer part of the inflation: a point blocked only
  /// because an occupied voxel lies within the inflation radius, but none nearer than
  /// `clearance` and no unobserved voxel either, is not (the trajectory manager keeps a
  /// trajectory through such points rather than brake, ManagerParams::brake_clearance_m). The
  /// default: every blocked point is.
  virtual bool blockedNearer(const Eigen::Vector3d& p, double clearance) const {
    (void)clearance;
    return blocked(p);
  }
  /// blocked() for the voxels 0 .. size - 1 of `frame` (whose voxels are the view's, offset by
  /// a whole number) into `out`, 1 or 0, x fastest, then y, then z: the local search grids are
  /// read this way. The default asks blocked() voxel by voxel; the voxel map reads in bulk.
  virtual void blockedBox(const GridFrame& frame, const search::Index& size,
                          std::uint8_t* out) const;
  /// unknown() for such a box, as blockedBox().
  virtual void unknownBox(const GridFrame& frame, const search::Index& size,
                          std::uint8_t* out) const;
  /// The view's index of the voxel 0 of `frame` (a frame on the view's voxels).
  search::Index firstVoxel(const GridFrame& frame) const;

 protected:
  MapView(double resolution, const Eigen::Vector3d& origin)
      : resolution_(resolution), origin_(origin) {}

 private:
  double resolution_;
  Eigen::Vector3d origin_;
};

/// A view whose answers are functions (tests, maps given as formulas). `blocked` is required;
/// the others optional: without `unknown` no space is unknown, without `clearance` none is
/// known, and without the box functions boxes are read voxel by voxel. The box functions take
/// the view's index of the box's first voxel.
class FunctionMapView final : public MapView {
 public:
  using PointTest = std::function<bool(const Eigen::Vector3d&)>;
  using BoxRead =
      std::function<void(const search::Index& first, const search::Index& size, std::uint8_t*)>;
  explicit FunctionMapView(PointTest blocked_at = {}, double resolution = 0.1,
                           const Eigen::Vector3d& origin = Eigen::Vector3d::Zero())
      : MapView(resolution, origin), blocked_fn(std::move(blocked_at)) {}

  PointTest blocked_fn, unknown_fn;
  std::function<double(const Eigen::Vector3d&)> clearance_fn;
  BoxRead blocked_box_fn, unknown_box_fn;
  std::uint64_t version_number = 0;

  std::uint64_t version() const override { return version_number; }
  bool blocked(const Eigen::Vector3d& p) const override { return blocked_fn(p); }
  bool knowsUnknown() const override { return static_cast<bool>(unknown_fn); }
  bool unknown(const Eigen::Vector3d& p) const override { return unknown_fn && unknown_fn(p); }
  bool knowsClearance() const override { return static_cast<bool>(clearance_fn); }
  double clearance(const Eigen::Vector3d& p) const override;
  void blockedBox(const GridFrame& frame, const search::Index& size,
                  std::uint8_t* out) const override;
  void unknownBox(const GridFrame& frame, const search::Index& size,
                  std::uint8_t* out) const override;
};

/// A view that wraps another and changes blocked() near one point only (the manager's rules
/// near the vehicle): everything else, and blockedBox() beyond `radius` of `centre`, is the
/// inner view's. blockedBox() reads the inner view's box and then its own rule within the
/// radius (voxel by voxel unless patch() is given in bulk).
class NearPointView : public MapView {
 public:
  NearPointView(const MapView& inner, const Eigen::Vector3d& centre, double radius)
      : MapView(inner.resolution(), inner.origin()),
        inner_(inner),
        centre_(centre),
        radius_(radius) {}
  std::uint64_t version() const override { return inner_.version(); }
  bool knowsUnknown() const override { return inner_.knowsUnknown(); }
  bool unknown(const Eigen::Vector3d& p) const override { return inner_.unknown(p); }
  bool knowsClearance() const override { return inner_.knowsClearance(); }
  double clearance(const Eigen::Vector3d& p) const override { return inner_.clearance(p); }
  void blockedBox(const GridFrame& frame, const search::Index& size, std::uint8_t* out) const final;
  void unknownBox(const GridFrame& frame, const search::Index& size,
                  std::uint8_t* out) const override {
    inner_.unknownBox(frame, size, out);
  }

 protected:
  const MapView& inner() const { return inner_; }
  /// Turns `cells` (the inner view's answers for the box of `frame` and `size`) into this
  /// view's within the voxels [lo, hi] of the box, which hold every voxel within the radius;
  /// false: not in bulk, read blocked() voxel by voxel there instead.
  virtual bool patch(const GridFrame& frame, const search::Index& size, const search::Index& lo,
                     const search::Index& hi, std::uint8_t* cells) const {
    (void)frame, (void)size, (void)lo, (void)hi, (void)cells;
    return false;
  }

 private:
  const MapView& inner_;
  Eigen::Vector3d centre_;
  double radius_;
};

}  // namespace quadsim::planner::manager
