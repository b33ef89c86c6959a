#include "planner/search/obstacle_table.hpp"

#include <algorithm>
#include <stdexcept>

namespace quadsim::planner::search {

ObstacleTable::ObstacleTable(int half_size) : half_(half_size) {
  if (half_size < 1) throw std::invalid_argument("ObstacleTable: half_size must be >= 1");
}

void ObstacleTable::build(const Grid3& grid) {
  size_ = grid.size();
  sx_ = size_.x() + 1;
  sy_ = size_.y() + 1;
  sz_ = size_.z() + 1;
  sum_.assign(static_cast<size_t>(sx_) * sy_ * sz_, 0);
  fill(grid, Index::Zero());
}

void ObstacleTable::update(const Grid3& grid, const Index& lo, const Index& hi) {
  (void)hi;  // every entry beyond lo sums over the box; nothing before lo depends on it
  if (grid.size() != size_) return build(grid);
  fill(grid, lo.cwiseMax(Index::Zero()));
}

void ObstacleTable::fill(const Grid3& grid, const Index& from) {
  // S(x, y, z) = r(x) + S(x, y-1, z) + S(x, y, z-1) - S(x, y-1, z-1), r(x) the occupied voxels
  // of grid row (y-1, z-1) before x: one row prefix and three lookups per entry, from `from`
  // (grid index) onwards
  const std::uint8_t* cells = grid.data();
  const long plane = static_cast<long>(sx_) * sy_;
  for (int z = from.z() + 1; z < sz_; ++z)
    for (int y = from.y() + 1; y < sy_; ++y) {
      const std::uint8_t* row =
          cells + (static_cast<long>(z - 1) * size_.y() + (y - 1)) * size_.x();
      std::int32_t* out = sum_.data() + at(0, y, z);
      const std::int32_t* below_y = out - sx_;
      const std::int32_t* below_z = out - plane;
      const std::int32_t* below_yz = below_z - sx_;
      std::int32_t r = 0;
      for (int x = 1; x <= from.x(); ++x) r += row[x - 1];
      for (int x = from.x() + 1; x < sx_; ++x) {
        r += row[x - 1];
        out[x] = r + below_y[x] + below_z[x] - below_yz[x];
      }
    }
}

double ObstacleTable::density(const Index& p) const {
  if (!(p.array() >= 0).all() || !(p.array() < size_.array()).all()) return 1.0;
  const Index a = (p - Index::Constant(half_)).cwiseMax(Index::Zero());
  const Index b = (p + Index::Constant(half_ + 1)).cwiseMin(size_);  // exclusive
  const long occupied = sum_[at(b.x(), b.y(), b.z())] - sum_[at(a.x(), b.y(), b.z())] -
                        sum_[at(b.x(), a.y(), b.z())] - sum_[at(b.x(), b.y(), a.z())] +
                        sum_[at(a.x(), a.y(), b.z())] + sum_[at(a.x(), b.y(), a.z())] +
                        sum_[at(b.x(), a.y(), a.z())] - sum_[at(a.x(), a.y(), a.z())];
  const long volume = static_cast<long>(b.x() - a.x()) * (b.y() - a.y()) * (b.z() - a.z());
  return static_cast<double>(occupied) / volume;
}

}  // namespace quadsim::planner::search
