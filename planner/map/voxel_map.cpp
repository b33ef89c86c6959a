#include "planner/map/voxel_map.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <climits>
#include <cmath>
#include <cstring>
#include <future>
#include <limits>
#include <stdexcept>
#include <string>

namespace quadsim::planner::map {
namespace {

// log-odds are stored as 16-bit integers in thousandths (half the memory of float: the window's
// arrays then stay in cache better); the sentinel marks never-observed voxels
constexpr std::int16_t kUnknown = INT16_MIN;
constexpr double kLogOddsScale = 1000.0;

// checkpoints of the free-space walk: voxels at these Manhattan distances (in voxel steps) from
// the camera's voxel. A voxel's distance is its own, whichever ray reaches it, so one set of
// marks serves all checkpoints.
constexpr int kLastCheckpointStep = 32;
constexpr auto kIsCheckpoint = [] {
  std::array<bool, kLastCheckpointStep + 1> is{};
  for (int step : {32, 16, 8}) is[step] = true;
  return is;
}();

// an occupied voxel is cleared only by rays within this distance of its centre (voxel units,
// squared: half a voxel, the inscribed sphere)
constexpr float kCoreRadius2 = 0.25f;

std::int16_t logOdds(double p) {
  return static_cast<std::int16_t>(std::lround(kLogOddsScale * std::log(p / (1.0 - p))));
}

int ceilPow2Shift(long n) {
  int s = 0;
  while ((1L << s) < n) ++s;
  return s;
}

// log2 of the window's voxels along axis i: window_size / resolution rounded up to a power of 2
int windowShift(const VoxelMapParams& p, int i) {
  return ceilPow2Shift(static_cast<long>(std::ceil(p.window_size[i] / p.resolution - 1e-9)));
}

// floor to int for the range of voxel indices, without the library call (so that loops using it
// vectorize)
inline int floorInt(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i));
}

// where a pixel's ray ends, per axis, in voxel units: the camera plus the ray's length along the
// optical axis times its direction (column part plus row part). One expression for the row loop
// and for the end points recomputed later, so that both give the same floats.
inline float rayEnd(float cam, float t, float column, float row) {
  return cam + t * (column + row);
}

// A ray's end as one word: the storage slot of its end voxel in the low bits (meaningful inside
// the window only) and its class above them: 1 valid return, 2 nearer than min_range, 4 leaves
// the window. Equal words inside the window are equal end voxels and classes.
constexpr int kClassShift = 27;  // the window holds at most 2^27 voxels
constexpr std::uint32_t kSlotBits = (std::uint32_t{1} << kClassShift) - 1;
constexpr std::uint32_t kNoRay = ~std::uint32_t{0};  // class 7: equals no ray's word

// One image row's rays: their end words (`ends`, as just described) and which rays the caller
// looks at (`look`, one byte per pixel, 1 or 0): every stride-th pixel except returns nearer
// than min_range (no information) and rays that end in the voxel of the ray `stride` pixels
// before them or of the ray in the same column of the row above (`above`: that row's words,
// kNoRay where there is none), with the same class and inside the window, short of
// `inner_end` (pixels from there on are on the image border and always cast). The caller would
// skip those anyway: the earlier ray's voxel is marked already. Branch-free, and the restrict
// pointers rule out aliasing between the arrays, so that the compiler vectorizes the loops; the
// caller then skips eight pixels at a time where no byte is set (most of a row: testing every
// pixel cost more than the rest of the row's work).
struct RowGeometry {
  Eigen::Vector3f cam, row, lo, hi;  // camera, row direction part, window bounds (voxel units)
  float min_range, max_range;
  int mask_x, mask_y, mask_z, shift_y, shift_z;  // the window's storage layout (VoxelMap::slot)
};

#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target_clones("avx2", "default")))
#endif
void castRow(int n, const RowGeometry& g, const float* __restrict depth,
             const float* __restrict cdx, const float* __restrict cdy, const float* __restrict cdz,
             std::uint32_t* __restrict ends, const std::uint32_t* __restrict above, int stride,
             int inner_end, std::uint8_t* __restrict look) {
  const float rx = g.row.x(), ry = g.row.y(), rz = g.row.z();
  const float cx = g.cam.x(), cy = g.cam.y(), cz = g.cam.z();
  const float lx = g.lo.x(), ly = g.lo.y(), lz = g.lo.z();
  const float hx = g.hi.x(), hy = g.hi.y(), hz = g.hi.z();
  const float min_range = g.min_range, max_range = g.max_range;
  const int mask_x = g.mask_x, mask_y = g.mask_y, mask_z = g.mask_z;
  const int shift_y = g.shift_y, shift_z = g.shift_z;
  for (int u = 0; u < n; ++u) {
    const float z = depth[u];
    const bool valid = (z > 0) & (z <= max_range);  // false for NaN too
    const bool unmeasured = z != z;                 // NaN: no measurement, skipped as too near
    const float t = valid ? z : max_range;
    const float x = rayEnd(cx, t, cdx[u], rx), y = rayEnd(cy, t, cdy[u], ry),
                w = rayEnd(cz, t, cdz[u], rz);
    const int slot = (floorInt(x) & mask_x) | ((floorInt(y) & mask_y) << shift_y) |
                     ((floorInt(w) & mask_z) << shift_z);
    const bool outside = (x > hx) | (x < lx) | (y > hy) | (y < ly) | (w > hz) | (w < lz);
    const int cls =
        int{valid} | (int{(valid & (z < min_range)) | unmeasured} << 1) | (int{outside} << 2);
    ends[u] = static_cast<std::uint32_t>(slot) | (static_cast<std::uint32_t>(cls) << kClassShift);
  }
  constexpr std::uint32_t kTooNear = std::uint32_t{2} << kClassShift;
  constexpr std::uint32_t kTooNearOrOutside = std::uint32_t{6} << kClassShift;
  const int first = std::min(stride, n);
  for (int u = 0; u < first; ++u) look[u] = (ends[u] & kTooNear) == 0;
  for (int u = first; u < n; ++u) {
    const bool same = ((ends[u] & kTooNearOrOutside) == 0) &
                      ((ends[u] == ends[u - stride]) | (ends[u] == above[u]));
    look[u] = ((ends[u] & kTooNear) == 0) & (!same | (u >= inner_end));
  }
  if (stride > 1)
    for (int u = 0; u < n; ++u)
      if (u % stride) look[u] = 0;
}

}  // namespace

const char* toString(Occupancy o) {
  switch (o) {
    case Occupancy::kUnknown:
      return "unknown";
    case Occupancy::kFree:
      return "free";
    case Occupancy::kOccupied:
      return "occupied";
  }
  return "?";
}

void describeFields(VoxelMapParams& p, FieldList& f) {
  f.number("resolution_m", p.resolution, 0.01, 1, "m, voxel side");
  f.vector3("window_size_m", p.window_size.data(), 1, 200,
            "m, the local window [x, y, z] (each rounded up to 2^n voxels)");
  f.number("p_hit", p.p_hit, 0.501, 0.999, "probability update at a ray's end");
  f.number("p_miss", p.p_miss, 0.001, 0.499, "probability update along a ray");
  f.number("p_min", p.p_min, 0.001, 0.499, "lower clamp");
  f.number("p_max", p.p_max, 0.501, 0.999, "upper clamp");
  f.number("p_occupied", p.p_occupied, 0.5, 0.999, "occupied above this probability");
  f.derived("min_range", "the camera's nearest depth");
  f.derived("max_range", "the camera's range");
  f.integer("pixel_stride", p.pixel_stride, 1, 16, "integrate every n-th pixel");
  f.integer("threads", p.threads, 1, 16,
            "threads (bands of image rows) one frame is integrated on");
  f.flag("early_termination", p.early_termination,
         "stop rays at voxels already cleared this frame");
  f.flag("core_clearing", p.core_clearing, "clear occupied voxels only by rays through their core");
  f.number("inflation_radius_m", p.inflation_radius, 0, 2, "m, vehicle radius + margin");
  f.number("recenter_distance_m", p.recenter_distance, 0, 20, "m, window moves beyond this");
}

void validate(const VoxelMapParams& p) {
  checkFields(p, "voxel map");
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("voxel map: " + what);
  };
  require(p.p_min < p.p_occupied && p.p_occupied < p.p_max, "need p_min < p_occupied < p_max");
  require(p.min_range >= 0 && p.max_range > p.min_range, "need 0 <= min_range < max_range");
  int shifts = 0;
  for (int i = 0; i < 3; ++i) {
    require(p.window_size[i] >= 4 * p.resolution, "window_size must span at least 4 voxels");
    shifts += windowShift(p, i);
  }
  require(shifts <= 27,
          "the window (window_size / resolution per axis, each rounded up to a "
          "power of two) holds more than 2^27 voxels");
}

VoxelMap::VoxelMap(const VoxelMapParams& p, const Eigen::Vector3d& center) : params_(p) {
  validate(p);
  for (int i = 0; i < 3; ++i) {
    shift_[i] = windowShift(p, i);
    size_[i] = 1 << shift_[i];
    mask_[i] = size_[i] - 1;
  }
  l_hit_ = logOdds(p.p_hit);
  l_miss_ = logOdds(p.p_miss);
  l_min_ = logOdds(p.p_min);
  l_max_ = logOdds(p.p_max);
  l_occupied_ = logOdds(p.p_occupied);

  const size_t n = static_cast<size_t>(size_.x()) * size_.y() * size_.z();
  log_odds_.assign(n, kUnknown);
  inflation_.assign(n, 0);
  work_.resize(static_cast<size_t>(p.threads));
  for (RayWork& w : work_) w.resize(n);
  origin_ = toIndex(center) - size_ / 2;

  // inflation kernel: voxel offsets whose centres lie within the radius, and the same as rows
  // along x (the kernel is symmetric: offsets -half..half for each y and z offset)
  kernel_reach_ = static_cast<int>(std::floor(p.inflation_radius / p.resolution));
  const int r = kernel_reach_;
  std::vector<Index> kernel;
  for (int z = -r; z <= r; ++z)
    for (int y = -r; y <= r; ++y) {
      int half = -1;
      for (int x = -r; x <= r; ++x)
        if (std::sqrt(double(x * x + y * y + z * z)) * p.resolution <= p.inflation_radius + 1e-9) {
          kernel.emplace_back(x, y, z);
          half = std::max(half, x);
        }
      if (half >= 0) kernel_rows_.push_back({y, z, half});
    }
  nearest_first_ = kernel;
  std::stable_sort(
      nearest_first_.begin(), nearest_first_.end(),
      [](const Index& a, const Index& b) { return a.squaredNorm() < b.squaredNorm(); });
}

Index VoxelMap::toIndex(const Eigen::Vector3d& p) const {
  return Index(static_cast<int>(std::floor(p.x() / params_.resolution)),
               static_cast<int>(std::floor(p.y() / params_.resolution)),
               static_cast<int>(std::floor(p.z() / params_.resolution)));
}

Eigen::Vector3d VoxelMap::centerOf(const Index& i) const {
  return (i.cast<double>() + Eigen::Vector3d::Constant(0.5)) * params_.resolution;
}

bool VoxelMap::inWindow(const Index& i) const {
  return ((i - origin_).array() >= 0).all() && ((i - origin_ - size_).array() < 0).all();
}

size_t VoxelMap::slot(const Index& i) const {
  return static_cast<size_t>(i.x() & mask_.x()) |
         (static_cast<size_t>(i.y() & mask_.y()) << shift_.x()) |
         (static_cast<size_t>(i.z() & mask_.z()) << (shift_.x() + shift_.y()));
}

Index VoxelMap::indexOf(size_t slot) const {
  // the global index in the window whose low bits are the slot's
  const Index low(static_cast<int>(slot) & mask_.x(),
                  static_cast<int>(slot >> shift_.x()) & mask_.y(),
                  static_cast<int>(slot >> (shift_.x() + shift_.y())) & mask_.z());
  return Index(origin_.x() + ((low.x() - origin_.x()) & mask_.x()),
               origin_.y() + ((low.y() - origin_.y()) & mask_.y()),
               origin_.z() + ((low.z() - origin_.z()) & mask_.z()));
}

Occupancy VoxelMap::state(const Index& i) const {
  if (!inWindow(i)) return Occupancy::kUnknown;
  const std::int16_t l = log_odds_[slot(i)];
  if (l == kUnknown) return Occupancy::kUnknown;
  return l > l_occupied_ ? Occupancy::kOccupied : Occupancy::kFree;
}

bool VoxelMap::inflatedOccupied(const Index& i) const {
  return inWindow(i) && inflation_[slot(i)] > 0;
}

template <typename Fn>
void VoxelMap::readBox(const Index& first, const Index& size, std::uint8_t outside,
                       std::uint8_t* out, Fn&& read) const {
  const int shift_z = shift_.x() + shift_.y();
  // x within the window, the same for every row
  const int x0 = std::max(first.x(), origin_.x()),
            x1 = std::min(first.x() + size.x(), origin_.x() + size_.x());
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y) {
      std::uint8_t* row = out + (static_cast<size_t>(z) * size.y() + y) * size.x();
      std::fill(row, row + size.x(), outside);
      const int gy = first.y() + y, gz = first.z() + z;
      if (gy < origin_.y() || gy >= origin_.y() + size_.y() || gz < origin_.z() ||
          gz >= origin_.z() + size_.z())
        continue;
      const size_t base = (static_cast<size_t>(gy & mask_.y()) << shift_.x()) |
                          (static_cast<size_t>(gz & mask_.z()) << shift_z);
      // the row's slots are consecutive but where x wraps round the rolling storage: at most
      // two runs of consecutive slots
      for (int gx = x0; gx < x1;) {
        const int run_end = std::min(x1, (gx | mask_.x()) + 1);
        read(base + static_cast<size_t>(gx & mask_.x()), run_end - gx, row + (gx - first.x()));
        gx = run_end;
      }
    }
}

void VoxelMap::inflatedOccupiedBox(const Index& first, const Index& size, std::uint8_t* out) const {
  const std::uint16_t* inflation = inflation_.data();
  readBox(first, size, 0, out, [inflation](size_t sl, int n, std::uint8_t* __restrict o) {
    const std::uint16_t* __restrict in = inflation + sl;
    for (int k = 0; k < n; ++k) o[k] = in[k] > 0;
  });
}

void VoxelMap::unknownBox(const Index& first, const Index& size, std::uint8_t* out) const {
  const std::int16_t* log_odds = log_odds_.data();
  readBox(first, size, 1, out, [log_odds](size_t sl, int n, std::uint8_t* __restrict o) {
    const std::int16_t* __restrict in = log_odds + sl;
    for (int k = 0; k < n; ++k) o[k] = in[k] == kUnknown;
  });
}

double VoxelMap::obstacleDistance(const Index& i) const {
  const double beyond = params_.inflation_radius + params_.resolution;
  if (!inflatedOccupied(i)) return beyond;
  for (const Index& k : nearest_first_) {
    const Index j = i + k;
    if (inWindow(j) && occupiedAt(slot(j)))
      return std::sqrt(double(k.squaredNorm())) * params_.resolution;
  }
  return beyond;
}

void VoxelMap::beginUpdate() {
  update_.changed = false;
  update_.voxels_changed = 0;
  update_.hit_voxels = update_.free_voxels = 0;
  update_.camera_outside_window = false;
  update_.changed_min = Index::Constant(INT_MAX);
  update_.changed_max = Index::Constant(INT_MIN);
}

void VoxelMap::noteChange(const Index& i) {
  update_.changed = true;
  ++update_.voxels_changed;
  update_.changed_min = update_.changed_min.cwiseMin(i);
  update_.changed_max = update_.changed_max.cwiseMax(i);
}

void VoxelMap::finishUpdate() {
  if (!update_.changed) return;
  ++update_.version;
  inflateChangedBox();
}

void VoxelMap::inflateChangedBox() {
  const int r = static_cast<int>(std::ceil(params_.inflation_radius / params_.resolution));
  update_.inflated_min = update_.changed_min - Index::Constant(r);
  update_.inflated_max = update_.changed_max + Index::Constant(r);
}

void VoxelMap::occupancyChanged(const Index& i, bool now_occupied) {
  addInflation(i, now_occupied ? 1 : -1, Box{origin_, origin_ + size_}, nullptr);
}

void VoxelMap::addInflation(const Index& i, int delta, const Box& in, const Box* except) {
  // row by row: the row's slot part in y and z once, then the voxels along x within `in` (and,
  // where the row crosses `except`, only before and after it)
  const int shift_z = shift_.x() + shift_.y();
  for (const KernelRow& k : kernel_rows_) {
    const int y = i.y() + k.dy, z = i.z() + k.dz;
    if (y < in.lo.y() || y >= in.hi.y() || z < in.lo.z() || z >= in.hi.z()) continue;
    const int a = std::max(i.x() - k.half, in.lo.x()), b = std::min(i.x() + k.half + 1, in.hi.x());
    const size_t base = (static_cast<size_t>(y & mask_.y()) << shift_.x()) |
                        (static_cast<size_t>(z & mask_.z()) << shift_z);
    auto run = [&](int from, int to) {
      for (int x = from; x < to; ++x) {
        std::uint16_t& c = inflation_[base | static_cast<size_t>(x & mask_.x())];
        c = static_cast<std::uint16_t>(c + delta);
      }
    };
    if (except && y >= except->lo.y() && y < except->hi.y() && z >= except->lo.z() &&
        z < except->hi.z()) {
      run(a, std::min(b, except->lo.x()));
      run(std::max(a, except->hi.x()), b);
    } else {
      run(a, b);
    }
  }
}

void VoxelMap::setState(const Index& i, Occupancy s) {
  if (!inWindow(i)) return;
  const size_t sl = slot(i);
  const Occupancy before = state(i);
  if (before == s) return;
  log_odds_[sl] = s == Occupancy::kUnknown ? kUnknown : s == Occupancy::kOccupied ? l_max_ : l_min_;
  if ((before == Occupancy::kOccupied) != (s == Occupancy::kOccupied))
    occupancyChanged(i, s == Occupancy::kOccupied);
  // direct edits accumulate into the last update until the next integrate or recenter
  const bool was_changed = update_.changed;
  if (!was_changed) beginUpdate();
  noteChange(i);
  if (!was_changed) ++update_.version;
  inflateChangedBox();
}

struct VoxelMap::FrameSetup {
  const DepthImage& image;
  const CameraIntrinsics& k;
  Eigen::Matrix3d R;                  // camera orientation in the world
  Eigen::Vector3f cam_v, lo_v, hi_v;  // camera and window bounds, voxel units
  float inv_res, min_range, max_range;
  int width, height, stride;
  const float *column_x, *column_y, *column_z;  // per image column: ray direction part
};

// Passes 1 and 2 for the image rows [v_begin, v_end) into one worker's marks and lists. Reads
// the map (core_clearing) without changing it, so that bands can run in parallel.
void VoxelMap::castBand(const FrameSetup& f, int v_begin, int v_end, RayWork& w) const {
  w.clear();
  const DepthImage& image = f.image;
  const CameraIntrinsics& k = f.k;
  const Eigen::Matrix3d& R = f.R;
  const Eigen::Vector3f &cam_v = f.cam_v, &lo_v = f.lo_v, &hi_v = f.hi_v;
  const float inv_res = f.inv_res, min_range = f.min_range, max_range = f.max_range;
  const int width = f.width, height = f.height, stride = f.stride;
  // pass 1: end point of every pixel's ray; hits are marked (once per voxel)
  size_t last_slot = SIZE_MAX;
  bool last_hit = false;
  // per row: the end word of every ray first (branch-free loops the compiler vectorizes), then
  // the few decisions per distinct voxel. Two rows of words, this row's and the one above (the
  // band's first row has none above: kNoRay).
  w.row_ends.assign(2 * static_cast<size_t>(width), kNoRay);
  int this_row = 0;
  // one byte per pixel, and zeros up to a multiple of eight (read eight at a time)
  w.row_look.assign((static_cast<size_t>(width) + 7) / 8 * 8, 0);
  for (int v = v_begin; v < v_end; v += stride) {
    const Eigen::Vector3f row =
        ((((v - k.cy) / k.fy) * R.col(1) + R.col(2)) * inv_res).cast<float>();
    const float* depth_row = image.depth.data() + static_cast<size_t>(v) * image.width;
    const RowGeometry g{cam_v,
                        row,
                        lo_v,
                        hi_v,
                        min_range,
                        max_range,
                        mask_.x(),
                        mask_.y(),
                        mask_.z(),
                        shift_.x(),
                        shift_.x() + shift_.y()};
    const bool border_row = v == 0 || v + stride >= height;
    const int inner_end = border_row ? 0 : width - stride;  // pixels before it are not border
    std::uint32_t* ends = w.row_ends.data() + static_cast<size_t>(this_row) * width;
    castRow(width, g, depth_row, f.column_x, f.column_y, f.column_z, ends,
            w.row_ends.data() + static_cast<size_t>(1 - this_row) * width, stride, inner_end,
            w.row_look.data());
    this_row = 1 - this_row;
    const std::uint8_t* look = w.row_look.data();
    // eight bytes as one word: byte k is bits 8k..8k+7 on a little-endian machine
    static_assert(std::endian::native == std::endian::little);
    for (int u8 = 0; u8 < width; u8 += 8) {
      std::uint64_t bytes;
      std::memcpy(&bytes, look + u8, 8);
      for (; bytes != 0; bytes &= bytes - 1) {  // each set byte holds 1: one bit per pixel
        const int u = u8 + (__builtin_ctzll(bytes) >> 3);
        const int c = static_cast<int>(ends[u] >> kClassShift);
        bool hit = c & 1;
        size_t sl = ends[u] & kSlotBits;
        // the end point again, as castRow computed it (the same float operations): storing it
        // for every pixel cost more than this for the few looked at
        const float t = (c & 1) ? depth_row[u] : max_range;
        Eigen::Vector3f end(rayEnd(cam_v.x(), t, f.column_x[u], row.x()),
                            rayEnd(cam_v.y(), t, f.column_y[u], row.y()),
                            rayEnd(cam_v.z(), t, f.column_z[u], row.z()));
        if (c & 4) {
          // clip rays that leave the window: their end is then free space, not a hit
          float t_exit = 1.0f;
          for (int i = 0; i < 3; ++i) {
            const float d = end[i] - cam_v[i];
            if (d > 0 && end[i] > hi_v[i]) t_exit = std::min(t_exit, (hi_v[i] - cam_v[i]) / d);
            if (d < 0 && end[i] < lo_v[i]) t_exit = std::min(t_exit, (lo_v[i] - cam_v[i]) / d);
          }
          end = cam_v + t_exit * (end - cam_v);
          hit = false;
          sl = slot(Index(floorInt(end.x()), floorInt(end.y()), floorInt(end.z())));
        }
        // one ray per distinct end voxel: pixels ending in a voxel another pixel already ended in
        // are skipped (their paths run within a voxel of that pixel's). Pixels on the image border
        // always cast, so that the edges of the view frustum are cleared too.
        const bool border = border_row || u == 0 || u + stride >= width;
        if (!border && sl == last_slot && hit == last_hit) continue;  // without touching memory
        last_slot = sl;
        last_hit = hit;
        if (hit) {
          if (!w.hit_marks.test(sl)) {
            w.hit_marks.mark(sl);
            w.hits.push_back(static_cast<std::uint32_t>(sl));
          } else if (!border) {
            continue;
          }
        } else {
          if (w.end_marks.test(sl) && !border) continue;
          w.end_marks.mark(sl);
        }
        w.ray_ends.push_back(end);
        w.ray_hit.push_back(hit);
      }
    }
  }

  // pass 2: walk each ray from its end back to the camera, marking free voxels
  if (params_.core_clearing)
    walkRays<true>(cam_v, w);
  else
    walkRays<false>(cam_v, w);
}

// The same 3D DDA as VoxelRay, specialised: voxel units in float, and per axis the steps left to
// the camera's voxel and the storage slot's part, stepped with wrap-around in the window; the
// state stays in registers. kCoreOnly: params_.core_clearing (a template parameter, so that the
// default path pays nothing for it).
template <bool kCoreOnly>
void VoxelMap::walkRays(const Eigen::Vector3f& cam_v, RayWork& w) const {
  const Index cam_idx(floorInt(cam_v.x()), floorInt(cam_v.y()), floorInt(cam_v.z()));
  const int shift_y = shift_.x(), shift_z = shift_.x() + shift_.y();
  const size_t mask_x = static_cast<size_t>(mask_.x()),
               mask_y = static_cast<size_t>(mask_.y()) << shift_y,
               mask_z = static_cast<size_t>(mask_.z()) << shift_z;
  const bool early_termination = params_.early_termination;
  const std::uint64_t* const hit_words = w.hit_marks.words();
  const std::uint64_t* const free_words = w.free_marks.words();
  constexpr float kNever = std::numeric_limits<float>::infinity();
  for (size_t r = 0; r < w.ray_ends.size(); ++r) {
    const Eigen::Vector3f a = w.ray_ends[r];
    const Eigen::Vector3f d = cam_v - a;
    const Index v(floorInt(a.x()), floorInt(a.y()), floorInt(a.z()));
    // per axis: steps left, next crossing (never once the camera's voxel is reached: rounding
    // at edges and corners must not step past it), crossing interval, slot step
    int n[3];
    float t[3], dt[3];
    size_t ds[3];
    const size_t unit[3] = {1, size_t{1} << shift_y, size_t{1} << shift_z};
    for (int i = 0; i < 3; ++i) {
      n[i] = std::abs(cam_idx[i] - v[i]);
      if (d[i] > 0) {
        dt[i] = 1.0f / d[i];
        t[i] = (v[i] + 1 - a[i]) * dt[i];
        ds[i] = unit[i];
      } else {
        dt[i] = d[i] < 0 ? -1.0f / d[i] : kNever;
        t[i] = d[i] < 0 ? (a[i] - v[i]) * dt[i] : kNever;
        ds[i] = size_t{0} - unit[i];  // -unit, wrapping: the mask keeps the axis' bits
      }
      if (n[i] == 0) t[i] = kNever;
    }
    int nx = n[0], ny = n[1], nz = n[2];
    float tx = t[0], ty = t[1], tz = t[2];
    const float dtx = dt[0], dty = dt[1], dtz = dt[2];
    const size_t dsx = ds[0], dsy = ds[1], dsz = ds[2];
    int left = nx + ny + nz;
    size_t px = slot(Index(v.x(), 0, 0)), py = slot(Index(0, v.y(), 0)),
           pz = slot(Index(0, 0, v.z()));
    // cross the nearest face, the lowest axis on ties (call only with left > 0). The walk's
    // lambdas are always inlined: left out of line (as GCC 12 chose), their captured state lived
    // in memory and the walk took a sixth longer
    auto advance = [&]() __attribute__((always_inline)) {
      if (tx <= ty && tx <= tz) {
        px = (px + dsx) & mask_x;
        tx = --nx == 0 ? kNever : tx + dtx;
      } else if (ty <= tz) {
        py = (py + dsy) & mask_y;
        ty = --ny == 0 ? kNever : ty + dty;
      } else {
        pz = (pz + dsz) & mask_z;
        tz = --nz == 0 ? kNever : tz + dtz;
      }
      --left;
    };
    if (w.ray_hit[r]) {
      if (left == 0) continue;  // the hit is in the camera's own voxel
      advance();
    }
    // core_clearing: an occupied voxel is cleared only by a ray through its core (within half
    // a voxel of its centre): rays grazing an obstacle's edge cross the empty corner of its
    // surface voxel; the voxel waits for a ray through its core (this frame or a later one)
    const Eigen::Vector3f dir =
        kCoreOnly ? Eigen::Vector3f(d / std::max(d.norm(), 1e-6f)) : Eigen::Vector3f::Zero();
    auto grazes = [&](size_t sl) __attribute__((always_inline)) {
      if constexpr (!kCoreOnly) {
        return false;
      } else {
        const Eigen::Vector3f c = indexOf(sl).cast<float>() + Eigen::Vector3f::Constant(0.5f) - a;
        const float along = c.dot(dir);
        return c.squaredNorm() - along * along > kCoreRadius2 && occupiedAt(sl);
      }
    };
    // marks the voxel free (unless it grazes it) and says whether it was cleared before
    auto clear = [&](size_t sl) __attribute__((always_inline)) {
      const std::uint64_t bit = std::uint64_t{1} << (sl & 63);
      const bool cleared = free_words[sl >> 6] & bit;
      if (!cleared && !grazes(sl)) {
        w.free_marks.mark(sl);
        if (!(hit_words[sl >> 6] & bit)) w.frees.push_back(static_cast<std::uint32_t>(sl));
      }
      return cleared;
    };
    bool stop = false;
    // beyond the last checkpoint (most of the steps) the walk only clears
    while (left > kLastCheckpointStep) {
      if (clear(px | py | pz) && early_termination) {
        stop = true;
        break;
      }
      advance();
    }
    while (!stop) {
      const size_t sl = px | py | pz;
      // near the camera rays are denser than voxels: at a few checkpoint distances keep one ray
      // per voxel, as the end points do (the paths of the others run within a voxel of its path)
      bool merged = false;
      if (kIsCheckpoint[left]) {
        merged = w.checkpoint_marks.test(sl);
        w.checkpoint_marks.mark(sl);
      }
      const bool cleared = clear(sl);
      if (merged || (cleared && early_termination) || left == 0) break;
      advance();
    }
  }
}

const MapUpdate& VoxelMap::integrate(const DepthImage& image, const CameraIntrinsics& k,
                                     const Eigen::Isometry3d& world_from_optical) {
  beginUpdate();
  const Eigen::Vector3d cam = world_from_optical.translation();
  if (!inWindow(toIndex(cam))) {
    update_.camera_outside_window = true;
    return update_;
  }
  const Eigen::Matrix3d R = world_from_optical.linear();
  const double res = params_.resolution;
  const Eigen::Vector3d lo = origin_.cast<double>() * res;
  const Eigen::Vector3d hi =
      (origin_ + size_).cast<double>() * res - Eigen::Vector3d::Constant(1e-6);
  const int stride = params_.pixel_stride;
  const int width = std::min(image.width, k.width), height = std::min(image.height, k.height);
  // per-pixel work happens in voxel units (p / resolution), in float
  const float inv_res = static_cast<float>(1.0 / res);
  column_x_.resize(width);
  column_y_.resize(width);
  column_z_.resize(width);
  for (int u = 0; u < width; ++u) {
    const Eigen::Vector3f c = (((u - k.cx) / k.fx) * R.col(0) * inv_res).cast<float>();
    column_x_[u] = c.x();
    column_y_[u] = c.y();
    column_z_[u] = c.z();
  }
  const FrameSetup f{image,
                     k,
                     R,
                     (cam * inv_res).cast<float>(),
                     (lo * inv_res).cast<float>(),
                     (hi * inv_res).cast<float>(),
                     inv_res,
                     static_cast<float>(params_.min_range),
                     static_cast<float>(params_.max_range),
                     width,
                     height,
                     stride,
                     column_x_.data(),
                     column_y_.data(),
                     column_z_.data()};

  // passes 1 and 2 in bands of image rows, one per thread (the calling thread takes the first).
  // Each band keeps its own marks: rays of different bands do not merge, so the result depends
  // on the number of bands, never on timing.
  const int rows = (height + stride - 1) / stride;
  const int bands = std::max(1, std::min<int>(static_cast<int>(work_.size()), rows));
  auto bandRow = [&](int b) {
    return static_cast<int>(static_cast<long>(rows) * b / bands) * stride;
  };
  std::vector<std::future<void>> others;
  for (int b = 1; b < bands; ++b)
    others.push_back(std::async(std::launch::async, [&, b] {
      castBand(f, bandRow(b), std::min(height, bandRow(b + 1)), work_[b]);
    }));
  castBand(f, 0, std::min(height, bandRow(1)), work_[0]);
  for (auto& o : others) o.get();

  // the bands' updates into the first's lists: each voxel once, hits win
  RayWork& w = work_[0];
  for (int b = 1; b < bands; ++b)
    for (std::uint32_t sl : work_[b].hits)
      if (!w.hit_marks.test(sl)) {
        w.hit_marks.mark(sl);
        w.hits.push_back(sl);
      }
  if (bands > 1) {
    std::erase_if(w.frees, [&](std::uint32_t sl) { return w.hit_marks.test(sl); });
    for (int b = 1; b < bands; ++b)
      for (std::uint32_t sl : work_[b].frees)
        if (!w.hit_marks.test(sl) && !w.free_marks.test(sl)) {
          w.free_marks.mark(sl);
          w.frees.push_back(sl);
        }
  }
  const std::vector<std::uint32_t>& hits = w.hits;
  const std::vector<std::uint32_t>& frees = w.frees;

  // pass 3: log-odds updates, state changes, inflation
  auto apply = [&](size_t sl, int delta) {
    std::int16_t& l = log_odds_[sl];
    const bool was_unknown = l == kUnknown;
    const bool was_occupied = !was_unknown && l > l_occupied_;
    l = static_cast<std::int16_t>(
        std::clamp((was_unknown ? 0 : int{l}) + delta, int{l_min_}, int{l_max_}));
    const bool now_occupied = l > l_occupied_;
    if (was_unknown || was_occupied != now_occupied) noteChange(indexOf(sl));
    if (was_occupied != now_occupied) occupancyChanged(indexOf(sl), now_occupied);
  };
  // the voxels lie all over the window's storage: fetch a few ahead
  constexpr size_t kAhead = 8;
  for (size_t i = 0; i < hits.size(); ++i) {
    if (i + kAhead < hits.size()) __builtin_prefetch(&log_odds_[hits[i + kAhead]], 1);
    apply(hits[i], l_hit_);
  }
  for (size_t i = 0; i < frees.size(); ++i) {
    if (i + kAhead < frees.size()) __builtin_prefetch(&log_odds_[frees[i + kAhead]], 1);
    apply(frees[i], l_miss_);
  }
  update_.hit_voxels = static_cast<int>(hits.size());
  update_.free_voxels = static_cast<int>(frees.size());
  finishUpdate();
  return update_;
}

namespace {

using Box = VoxelMap::Box;

// calls fn(i) for every voxel of `a` not in `b`, each once: whole planes and rows where they
// lie outside b, and within the rows that cross b only the runs before and after it
template <class Fn>
void forEachInAButNotB(const Box& a, const Box& b, Fn&& fn) {
  for (int z = a.lo.z(); z < a.hi.z(); ++z) {
    const bool z_in = z >= b.lo.z() && z < b.hi.z();
    for (int y = a.lo.y(); y < a.hi.y(); ++y) {
      if (z_in && y >= b.lo.y() && y < b.hi.y()) {
        for (int x = a.lo.x(); x < std::min(a.hi.x(), b.lo.x()); ++x) fn(Index(x, y, z));
        for (int x = std::max(a.lo.x(), b.hi.x()); x < a.hi.x(); ++x) fn(Index(x, y, z));
      } else {
        for (int x = a.lo.x(); x < a.hi.x(); ++x) fn(Index(x, y, z));
      }
    }
  }
}

}  // namespace

bool VoxelMap::recenter(const Eigen::Vector3d& position) {
  const Eigen::Vector3d center = (origin_ + size_ / 2).cast<double>() * params_.resolution;
  if ((position - center).cwiseAbs().maxCoeff() <= params_.recenter_distance) return false;
  beginUpdate();
  const Box old_box{origin_, origin_ + size_};
  const Box new_box{toIndex(position) - size_ / 2, toIndex(position) - size_ / 2 + size_};
  const Box staying{old_box.lo.cwiseMax(new_box.lo), old_box.hi.cwiseMin(new_box.hi)};

  // voxels leaving the window: take their inflation off the voxels that stay, then forget them
  forEachInAButNotB(old_box, new_box, [&](const Index& i) {
    const size_t sl = slot(i);
    if (occupiedAt(sl)) addInflation(i, -1, staying, nullptr);
    if (log_odds_[sl] != kUnknown) noteChange(i);
    log_odds_[sl] = kUnknown;
    inflation_[sl] = 0;
  });

  // voxels that stay: their inflation reaches into the entering voxels. Only those within the
  // kernel's reach of a side where the new window extends beyond the old one can reach one:
  // the staying voxels outside `inner`, the old box shrunk by that reach on those sides.
  origin_ = new_box.lo;
  const int reach = kernel_reach_;
  Box inner = old_box;
  for (int a = 0; a < 3; ++a) {
    if (new_box.lo[a] < old_box.lo[a]) inner.lo[a] += reach;
    if (new_box.hi[a] > old_box.hi[a]) inner.hi[a] -= reach;
  }
  inner.lo = inner.lo.cwiseMax(staying.lo);
  inner.hi = inner.hi.cwiseMin(staying.hi).cwiseMax(inner.lo);
  forEachInAButNotB(staying, inner, [&](const Index& i) {
    if (occupiedAt(slot(i))) addInflation(i, 1, new_box, &old_box);
  });
  finishUpdate();
  return true;
}

bool VoxelMap::segmentBlocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              bool unknown_is_occupied) const {
  VoxelRay ray(a, b, params_.resolution);
  while (true) {
    const Index& i = ray.voxel();
    if (!inWindow(i)) {
      if (unknown_is_occupied) return true;
    } else {
      const size_t sl = slot(i);
      if (inflation_[sl] > 0) return true;
      if (unknown_is_occupied && log_odds_[sl] == kUnknown) return true;
    }
    if (ray.atEnd()) return false;
    ray.next();
  }
}

void VoxelMap::forEachOccupied(const std::function<void(const Index&)>& fn) const {
  // every slot of the rolling storage holds one voxel of the window: a linear pass over the
  // log-odds in blocks (most hold no occupied voxel: one vectorizable test each), with the
  // index worked out only for the occupied ones
  constexpr size_t kBlock = 64;
  const std::int16_t* l = log_odds_.data();
  const size_t n = log_odds_.size();
  for (size_t b = 0; b < n; b += kBlock) {
    const size_t end = std::min(n, b + kBlock);
    bool any = false;
    for (size_t s = b; s < end; ++s) any |= l[s] > l_occupied_;
    if (!any) continue;
    for (size_t s = b; s < end; ++s)
      if (l[s] > l_occupied_) fn(indexOf(s));
  }
}

}  // namespace quadsim::planner::map
