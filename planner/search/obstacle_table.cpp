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
  // inclusion-exclusion recurrence over the entries from `from` (grid index) onwards
  for (int z = from.z() + 1; z < sz_; ++z)
    for (int y = from.y() + 1; y < sy_; ++y)
      for (int x = from.x() + 1; x < sx_; ++x) {
        const int v = grid.blocked(Index(x - 1, y - 1, z - 1)) ? 1 : 0;
        sum_[at(x, y, z)] = v + sum_[at(x - 1, y, z)] + sum_[at(x, y - 1, z)] +
                            sum_[at(x, y, z - 1)] - sum_[at(x - 1, y - 1, z)] -
                            sum_[at(x - 1, y, z - 1)] - sum_[at(x, y - 1, z - 1)] +
                            sum_[at(x - 1, y - 1, z - 1)];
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
