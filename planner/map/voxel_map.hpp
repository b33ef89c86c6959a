#pragma once
// Log-odds occupancy voxel map in a local window that follows the vehicle, integrated from depth
// images by ray casting, with an inflated layer and change tracking for the planner's caches.
// Pure library code: it knows nothing of MuJoCo.

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <vector>

#include "common/fields.hpp"
#include "planner/map/depth_image.hpp"
#include "planner/map/raycast.hpp"

namespace quadsim::planner::map {

/// Occupancy of one voxel.
enum class Occupancy : std::uint8_t { kUnknown, kFree, kOccupied };
const char* toString(Occupancy o);

/// Map parameters. Probabilities follow EGO-Planner's grid map.
struct VoxelMapParams {
  double resolution = 0.1;  ///< m, voxel side (> 0)
  /// m, extent of the local window; each axis is rounded up to a power of two voxels
  Eigen::Vector3d window_size{25.6, 25.6, 6.4};
  double p_hit = 0.65;  ///< probability update of a voxel where a ray ends (0.5, 1)
  /// probability update of a voxel a ray passes (0, 0.5). EGO-Planner uses 0.35; at 0.35 the
  /// rays that graze thin pillars at their sides erode surface voxels that direct hits build up
  /// (`quadsim eval-map --world worlds/default.yaml`: recall 0.88 at 0.35, 0.96 at 0.45, with
  /// precision 1.00 either way), so quadsim clears more gently.
  double p_miss = 0.45;
  double p_min = 0.12;       ///< lower clamp of the probability
  double p_max = 0.90;       ///< upper clamp of the probability
  double p_occupied = 0.80;  ///< above this a voxel is occupied; observed and not above: free
  double min_range = 0.2;    ///< m: depths below are ignored (no information)
  double max_range = 5.0;    ///< m: depths beyond, or no return, clear free space up to here
  int pixel_stride = 1;      ///< integrate every n-th pixel in each direction (>= 1)
  /// Threads an image is integrated on, in as many bands of image rows, [1, 16]. Rays of
  /// different bands do not merge, so the map can depend on this number (never on timing): a
  /// band boundary casts a few rays one thread would skip (test
  /// BandsOnThreadsGiveTheMapOfOneThread; `quadsim bench map` counts the same voxel updates
  /// on 1 and 2 threads). Default 1: in the testbed's flights 2 gained little (README.md), and
  /// sweeps run flights side by side on both cores; bench map measures both
  /// (integrate_ms_median, integrate_2threads_ms_median).
  int threads = 1;
  /// Stop a ray toward the camera once it reaches a voxel another ray of the same frame already
  /// cleared (EGO-Planner's approximation: the rest of the way is nearly the same voxels). Off
  /// by default: rays merge within a few voxels of their ends, so most of the view is then
  /// cleared by few rays and a removed obstacle can stay in the map while the camera stands
  /// still. Without it the map still casts one ray per distinct end voxel (and per voxel at
  /// 32, 16 and 8 voxel steps from the camera), approximating each skipped ray by one that
  /// runs within a voxel of it; image-border pixels always cast, so the frustum's edges clear.
  bool early_termination = false;
  /// Clear an occupied voxel only by a ray through its core (within half a voxel of its
  /// centre). Rays grazing an obstacle's edge cross the empty corner of its surface voxels and
  /// can erase the side of a pillar the vehicle flies along (seen in a replay of forest seed 66
  /// with `planner.local.frontend.lambda_heur: 1`, which collides with this off and succeeds with
  /// it on). `quadsim eval-map --world worlds/default.yaml --set
  /// perception.map.core_clearing=true`: recall 0.951 against 0.931 off, precision 1.000 both. Off
  /// by default: over 100 random forests (`quadsim sweep`, seeds 1-50 and 51-100) it gave 96/100 (1
  /// collision, 3 timeouts) against 100/100 off, in one sweep each (within what changing seeds
  /// gives, but no gain).
  bool core_clearing = false;
  double inflation_radius = 0.4;  ///< m: vehicle radius (0.19) + margin (0.21: surfaces seen
                                  ///< at grazing angles leave free voxels up to a voxel deep)
  /// m: the window recentres when the vehicle is farther than this from the window centre
  double recenter_distance = 1.0;
};

/// What the last change did (one integration or one window move).
struct MapUpdate {
  std::uint64_t version = 0;  ///< increases with every change of any voxel's state
  bool changed = false;       ///< some voxel changed state (unknown / free / occupied)
  Index changed_min = Index::Zero(), changed_max = Index::Zero();  ///< bounding box, inclusive
  /// bounding box of voxels whose inflated state may have changed (changed box + radius)
  Index inflated_min = Index::Zero(), inflated_max = Index::Zero();
  int voxels_changed = 0;
  int hit_voxels = 0, free_voxels = 0;  ///< voxels updated as hit / as free in this frame
  bool camera_outside_window = false;   ///< the frame was ignored: the camera was outside
};

/// Voxel slots marked during one frame: a bit set that remembers the words it set, so that
/// clearing it costs what was marked, not the window's size.
class FrameMarks {
 public:
  void resize(size_t slots) {
    words_.assign((slots + 63) / 64, 0);
    touched_.clear();
  }
  bool test(size_t i) const { return (words_[i >> 6] >> (i & 63)) & 1; }
  const std::uint64_t* words() const { return words_.data(); }  ///< bit i: slot i marked
  void mark(size_t i) {
    std::uint64_t& w = words_[i >> 6];
    if (w == 0) touched_.push_back(static_cast<std::uint32_t>(i >> 6));
    w |= std::uint64_t{1} << (i & 63);
  }
  void clear() {
    for (std::uint32_t t : touched_) words_[t] = 0;
    touched_.clear();
  }

 private:
  std::vector<std::uint64_t> words_;
  std::vector<std::uint32_t> touched_;  // words set since the last clear
};

/// Declares VoxelMapParams' fields (common/fields.hpp); min_range and max_range are the
/// camera's, which the map's user sets.
void describeFields(VoxelMapParams& p, FieldList& f);

/// Throws InputError for out-of-range parameters (as the VoxelMap constructor does), among them
/// a window of more than 2^27 voxels (window_size / resolution per axis, each rounded up to a
/// power of two).
void validate(const VoxelMapParams& params);

/// The voxel map.
class VoxelMap {
 public:
  /// An axis-aligned box of voxel indices, [lo, hi) per axis.
  struct Box {
    Index lo, hi;
    bool contains(const Index& i) const {
      return (i.array() >= lo.array()).all() && (i.array() < hi.array()).all();
    }
  };

  /// Throws std::invalid_argument for out-of-range parameters. The window starts centred on
  /// `center`.
  explicit VoxelMap(const VoxelMapParams& params,
                    const Eigen::Vector3d& center = Eigen::Vector3d::Zero());

  // --- geometry -------------------------------------------------------------------------
  double resolution() const { return params_.resolution; }
  const VoxelMapParams& params() const { return params_; }
  Index toIndex(const Eigen::Vector3d& p) const;
  Eigen::Vector3d centerOf(const Index& i) const;
  /// Global index of the window's lowest corner, and its size in voxels.
  const Index& windowOrigin() const { return origin_; }
  const Index& windowSize() const { return size_; }
  bool inWindow(const Index& i) const;

  // --- updates --------------------------------------------------------------------------
  /// Integrates one depth image taken from camera pose `world_from_optical` (optical frame of
  /// depth_image.hpp). Each voxel gets at most one update per frame: hit where a ray ends,
  /// miss where rays pass (hits win); with core_clearing, an occupied voxel gets a miss only
  /// from a ray through its core. Runs on params().threads threads (the calling one among
  /// them); not to be called concurrently on the same map.
  const MapUpdate& integrate(const DepthImage& image, const CameraIntrinsics& intrinsics,
                             const Eigen::Isometry3d& world_from_optical);

  /// Moves the window so that `position` is near its centre, if it is farther than
  /// recenter_distance from it. Voxels that leave the window are forgotten; those that stay
  /// keep their contents. Returns whether it moved.
  bool recenter(const Eigen::Vector3d& position);

  /// Sets a voxel's state directly (tests, ground-truth maps, benchmarks). Ignored outside
  /// the window.
  void setState(const Index& i, Occupancy state);

  // --- queries --------------------------------------------------------------------------
  /// Raw occupancy; outside the window: unknown.
  Occupancy state(const Index& i) const;
  Occupancy state(const Eigen::Vector3d& p) const { return state(toIndex(p)); }
  /// Whether an occupied voxel lies within inflation_radius of voxel `i` (outside: false).
  bool inflatedOccupied(const Index& i) const;
  bool inflatedOccupied(const Eigen::Vector3d& p) const { return inflatedOccupied(toIndex(p)); }
  /// inflatedOccupied() of the box of voxels first .. first + size - 1 into `out` (1 or 0, x
  /// fastest, then y, then z): what a planner's local grid reads, row by row instead of voxel by
  /// voxel.
  void inflatedOccupiedBox(const Index& first, const Index& size, std::uint8_t* out) const;
  /// The same for state() == kUnknown (outside the window: unknown).
  void unknownBox(const Index& first, const Index& size, std::uint8_t* out) const;
  /// Distance between the centres of voxel `i` and of the nearest occupied voxel, when one
  /// lies within inflation_radius (0 when `i` itself is occupied); otherwise, and outside the
  /// window, inflation_radius + resolution. Used to tell whether a move leads deeper into the
  /// inflated map or out of it.
  double obstacleDistance(const Index& i) const;
  double obstacleDistance(const Eigen::Vector3d& p) const { return obstacleDistance(toIndex(p)); }
  /// Whether the segment a-b crosses an inflated-occupied voxel (or, if `unknown_is_occupied`,
  /// an unknown one; outside the window counts as unknown).
  bool segmentBlocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                      bool unknown_is_occupied) const;
  /// Calls `fn` with every occupied voxel in the window, in storage order (a rolling order
  /// that depends on the window's position: sort the indices when the order matters).
  void forEachOccupied(const std::function<void(const Index&)>& fn) const;

  const MapUpdate& lastUpdate() const { return update_; }
  std::uint64_t version() const { return update_.version; }

 private:
  size_t slot(const Index& i) const;  // rolling storage: global index -> array slot
  // the box reads: `outside` for the voxels beyond the window; within it, per run of
  // consecutive slots, read(first slot, count, out) writes their 0 / 1 values (flat loops over
  // the storage, vectorized)
  template <typename Fn>
  void readBox(const Index& first, const Index& size, std::uint8_t outside, std::uint8_t* out,
               Fn&& read) const;
  Index indexOf(size_t slot) const;  // and back, within the window
  bool occupiedAt(size_t slot) const { return log_odds_[slot] > l_occupied_; }
  void occupancyChanged(const Index& i, bool now_occupied);  // inflation counts and box
  // adds delta to the inflation count of the voxels within the inflation radius of `i` that
  // lie in `in` and not in `except` (if given)
  void addInflation(const Index& i, int delta, const Box& in, const Box* except);
  void beginUpdate();
  void noteChange(const Index& i);
  void finishUpdate();
  void inflateChangedBox();  // inflated box = changed box grown by the inflation radius

  VoxelMapParams params_;
  Index origin_, size_, mask_, shift_;
  std::int16_t l_hit_, l_miss_, l_min_, l_max_, l_occupied_;  // log-odds in thousandths
  std::vector<std::int16_t> log_odds_;    // kUnknown sentinel for never observed
  std::vector<std::uint16_t> inflation_;  // occupied voxels within the inflation radius
  struct FrameSetup;  // one frame's camera, window and image geometry (voxel_map.cpp)
  // one band's per-frame marks, row buffers and updates
  struct RayWork {
    FrameMarks hit_marks, free_marks, end_marks;  // this frame's hit / free / ray-end marks
    FrameMarks checkpoint_marks;                  // checkpoint voxels a ray passed this frame
    // two image rows' ray ends (this row and the one above, alternating), each as its end
    // voxel's slot and its class in one word (voxel_map.cpp)
    std::vector<std::uint32_t> row_ends;
    std::vector<std::uint8_t> row_look;      // the pixels of the row that are looked at
    std::vector<std::uint32_t> hits, frees;  // this frame's updates (slots)
    std::vector<Eigen::Vector3f> ray_ends;   // voxel units
    std::vector<std::uint8_t> ray_hit;
    void resize(size_t slots) {
      for (FrameMarks* m : {&hit_marks, &free_marks, &end_marks, &checkpoint_marks})
        m->resize(slots);
    }
    void clear() {  // for a new frame (the buffers keep their storage)
      for (FrameMarks* m : {&hit_marks, &free_marks, &end_marks, &checkpoint_marks}) m->clear();
      hits.clear();
      frees.clear();
      ray_ends.clear();
      ray_hit.clear();
    }
  };
  void castBand(const FrameSetup& f, int v_begin, int v_end, RayWork& w) const;
  template <bool kCoreOnly>
  void walkRays(const Eigen::Vector3f& cam_v, RayWork& w) const;  // pass 2 of castBand

  std::vector<RayWork> work_;  // one per thread
  std::vector<float> column_x_, column_y_,
      column_z_;  // per image column: ray direction part, voxel units
  struct KernelRow {
    int dy, dz, half;  // offsets (x, dy, dz) for x in [-half, half]
  };
  std::vector<KernelRow> kernel_rows_;  // offsets within the inflation radius, as rows along x
  int kernel_reach_ = 0;                // their largest coordinate
  std::vector<Index> nearest_first_;    // the same, by distance
  MapUpdate update_;
};

}  // namespace quadsim::planner::map
