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
  count_.resize(static_cast<size_t>(grid.cellCount()));  // every entry is counted below
  count(grid, Index::Zero(), size_ - Index::Ones());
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
