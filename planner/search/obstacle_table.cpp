#include "planner/search/obstacle_table.hpp"

#include <algorithm>
#include <stdexcept>

namespace quadsim::planner::search {

ObstacleTable::ObstacleTable(int half_size) : half_(half_size) {
  if (half_size < 1 || half_size > 19)
    throw std::invalid_argument("ObstacleTable: half_size must be in [1, 19]");
}

void ObstacleTable::build(const Grid3& grid) {
  size_ = grid.size();
  const size_t n = static_cast<size_t>(grid.cellCount());
  count_.resize(n);  // every entry is counted below
  const int h = half_, nx = size_.x(), ny = size_.y(), nz = size_.z();
  // The three passes of count() over the whole grid, in fewer operations: pass x adds shifted
  // copies of the grid as one long array (its rows are contiguous: vectorized loops of the
  // grid's length instead of one per row) and then mends the row ends; passes y and z slide a
  // window along each plane and along the grid (two operations per voxel instead of 2h).
  along_x_.resize(n);
  along_xy_.resize(n);
  const std::uint8_t* cells = grid.data();
  std::uint8_t* a = along_x_.data();
  std::uint16_t* b = along_xy_.data();
  std::uint16_t* c = count_.data();
  // pass x, first without regard to rows, then the voxels within h of a row's end lose what
  // they took from the next or the previous row. The middle of the array in one loop per voxel
  // (h = 2, the default: five loads, one store; other h term by term); the h voxels at each end,
  // whose window the array clips, one by one
  const size_t hs = static_cast<size_t>(h);
  const auto clipped_sum = [&](size_t j) {
    int sum = 0;
    for (long k = static_cast<long>(j) - h; k <= static_cast<long>(j) + h; ++k)
      if (k >= 0 && k < static_cast<long>(n)) sum += cells[k];
    return static_cast<std::uint8_t>(sum);
  };
  const bool has_middle = n > 2 * hs;
  const size_t ends = has_middle ? hs : n;  // voxels summed one by one from each end
  if (has_middle) {
    if (h == 2) {
      for (size_t i = hs; i + hs < n; ++i)
        a[i] = static_cast<std::uint8_t>(cells[i - 2] + cells[i - 1] + cells[i] + cells[i + 1] +
                                         cells[i + 2]);
    } else {
      std::copy(cells + hs, cells + n - hs, a + hs);
      for (size_t k = 1; k <= hs; ++k)
        for (size_t i = hs; i + hs < n; ++i) a[i] += cells[i - k] + cells[i + k];
    }
  }
  for (size_t j = 0; j < ends; ++j) a[j] = clipped_sum(j);
  for (size_t j = std::max(ends, n - ends); j < n; ++j) a[j] = clipped_sum(j);
  for (long row = 0; row < static_cast<long>(n); row += nx)
    for (int k = 1; k <= h; ++k)
      for (int j = 0; j < k && j < nx; ++j) {
        // the first k voxels took cells[i - k] from the row before, the last k cells[i + k]
        // from the row after
        const long first = row + j, last = row + nx - 1 - j;
        if (first - k >= 0) a[first] -= cells[first - k];
        if (last + k < static_cast<long>(n)) a[last] -= cells[last + k];
      }
  // passes y and z: sliding windows of 2h + 1 rows (planes). Each row (plane) of sums is the one
  // before, plus the row (plane) entering the window, minus the one leaving it
  const size_t row = static_cast<size_t>(nx), plane = row * ny;
  for (size_t p = 0; p < n; p += plane) slide(a + p, b + p, row, ny, h);
  slide(b, c, plane, nz, h);
}

template <typename In>
void ObstacleTable::slide(const In* in, std::uint16_t* out, size_t len, int count, int h) {
  // the first line: lines 0..h
  std::copy(in, in + len, out);
  for (int k = 1; k <= h && k < count; ++k)
    for (size_t i = 0; i < len; ++i) out[i] += in[static_cast<size_t>(k) * len + i];
  for (int j = 1; j < count; ++j) {
    std::uint16_t* o = out + static_cast<size_t>(j) * len;
    const std::uint16_t* before = o - len;
    const bool enters = j + h < count, leaves = j - h - 1 >= 0;
    const In* enter = enters ? in + static_cast<size_t>(j + h) * len : nullptr;
    const In* leave = leaves ? in + static_cast<size_t>(j - h - 1) * len : nullptr;
    if (enters && leaves) {
      for (size_t i = 0; i < len; ++i)
        o[i] = static_cast<std::uint16_t>(before[i] + enter[i] - leave[i]);
    } else {
      std::copy(before, before + len, o);
      if (enters)
        for (size_t i = 0; i < len; ++i) o[i] += enter[i];
      if (leaves)
        for (size_t i = 0; i < len; ++i) o[i] -= leave[i];
    }
  }
}

void ObstacleTable::update(const Grid3& grid, const Index& lo, const Index& hi) {
  if (grid.size() != size_) return build(grid);
  count(grid, lo - Index::Constant(half_), hi + Index::Constant(half_));
}

void ObstacleTable::count(const Grid3& grid, Index lo, Index hi) {
  const Index last = size_ - Index::Ones();
  lo = lo.cwiseMax(Index::Zero());
  hi = hi.cwiseMin(last);
  if ((lo.array() > hi.array()).any()) return;
  const int h = half_;
  // the rows and planes the later passes add up: the box grown by h across, within the grid
  const int y0 = std::max(lo.y() - h, 0), y1 = std::min(hi.y() + h, last.y());
  const int z0 = std::max(lo.z() - h, 0), z1 = std::min(hi.z() + h, last.z());
  const int w = hi.x() - lo.x() + 1, ny = y1 - y0 + 1, nz = z1 - z0 + 1;
  const int rows = hi.y() - lo.y() + 1;
  // each pass writes its first term and adds the others: no clearing of the buffers
  along_x_.resize(static_cast<size_t>(w) * ny * nz);
  along_xy_.resize(static_cast<size_t>(w) * rows * nz);
  const std::uint8_t* cells = grid.data();
  // pass x: occupied voxels within h along x, for x in [lo.x, hi.x] (at most 2h + 1: a byte)
  for (int z = z0; z <= z1; ++z)
    for (int y = y0; y <= y1; ++y) {
      const std::uint8_t* row = cells + grid.linear(Index(lo.x(), y, z));
      std::uint8_t* out = along_x_.data() + (static_cast<size_t>(z - z0) * ny + (y - y0)) * w;
      std::copy(row, row + w, out);
      for (int k = -h; k <= h; ++k) {
        if (k == 0) continue;
        // x + k within the grid for x in [a, b]
        const int a = std::max(0, -k - lo.x()), b = std::min(w - 1, last.x() - k - lo.x());
        const std::uint8_t* in = row + k;
        for (int x = a; x <= b; ++x) out[x] += in[x];
      }
    }
  // pass y: rows within h along y
  for (int z = 0; z < nz; ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      std::uint16_t* out = along_xy_.data() + (static_cast<size_t>(z) * rows + (y - lo.y())) * w;
      const int a = std::max(y - h, y0), b = std::min(y + h, y1);
      for (int yy = a; yy <= b; ++yy) {
        const std::uint8_t* in = along_x_.data() + (static_cast<size_t>(z) * ny + (yy - y0)) * w;
        if (yy == a)
          for (int x = 0; x < w; ++x) out[x] = in[x];
        else
          for (int x = 0; x < w; ++x) out[x] += in[x];
      }
    }
  // pass z: planes within h along z, into the table
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y) {
      std::uint16_t* out = count_.data() + grid.linear(Index(lo.x(), y, z));
      const int a = std::max(z - h, z0), b = std::min(z + h, z1);
      for (int zz = a; zz <= b; ++zz) {
        const std::uint16_t* in =
            along_xy_.data() + (static_cast<size_t>(zz - z0) * rows + (y - lo.y())) * w;
        if (zz == a)
          std::copy(in, in + w, out);
        else
          for (int x = 0; x < w; ++x) out[x] += in[x];
      }
    }
}

double ObstacleTable::density(const Index& p) const {
  if (!(p.array() >= 0).all() || !(p.array() < size_.array()).all()) return 1.0;
  const Index a = (p - Index::Constant(half_)).cwiseMax(Index::Zero());
  const Index b = (p + Index::Constant(half_ + 1)).cwiseMin(size_);  // exclusive
  const long volume = static_cast<long>(b.x() - a.x()) * (b.y() - a.y()) * (b.z() - a.z());
  const long occupied = count_[static_cast<size_t>(
      p.x() + size_.x() * (p.y() + static_cast<long>(size_.y()) * p.z()))];
  return static_cast<double>(occupied) / volume;
}

}  // namespace quadsim::planner::search
