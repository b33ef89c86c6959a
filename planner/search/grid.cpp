#include "planner/search/grid.hpp"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>

namespace quadsim::planner::search {

std::uint64_t Grid3::newId() {
  static std::atomic<std::uint64_t> next{1};
  return next.fetch_add(1, std::memory_order_relaxed);
}

void Grid3::assign(const std::uint8_t* cells) {
  if (cells_.empty() || std::memcmp(cells_.data(), cells, cells_.size()) == 0) return;
  std::memcpy(cells_.data(), cells, cells_.size());
  ++version_;
}

Grid3::Grid3(const Index& size) : size_(size), id_(newId()) {
  if ((size.array() <= 0).any()) throw std::invalid_argument("Grid3: size must be positive");
  cells_.assign(static_cast<size_t>(cellCount()), 0);
}

Grid3::Grid3(Grid3&& o) noexcept
    : size_(o.size_), cells_(std::move(o.cells_)), version_(o.version_), id_(o.id_) {
  o.size_ = Index::Zero();
  o.cells_.clear();
  o.id_ = newId();
}

Grid3& Grid3::operator=(const Grid3& o) {
  if (this != &o) {
    size_ = o.size_;
    cells_ = o.cells_;
    version_ = o.version_;
    id_ = newId();
  }
  return *this;
}

Grid3& Grid3::operator=(Grid3&& o) noexcept {
  if (this != &o) {
    size_ = o.size_;
    cells_ = std::move(o.cells_);
    version_ = o.version_;
    id_ = o.id_;
    o.size_ = Index::Zero();
    o.cells_.clear();
    o.id_ = newId();
  }
  return *this;
}

bool moveAllowed(const Grid3& grid, const Index& from, const Index& d) {
  // the box spanned by the move: all combinations of taking or not each non-zero component
  for (int mx = 0; mx <= (d.x() != 0); ++mx)
    for (int my = 0; my <= (d.y() != 0); ++my)
      for (int mz = 0; mz <= (d.z() != 0); ++mz) {
        if (mx == 0 && my == 0 && mz == 0) continue;
        if (grid.blocked(from + Index(mx * d.x(), my * d.y(), mz * d.z()))) return false;
      }
  return true;
}

const std::array<Index, 26>& directions26() {
  static const std::array<Index, 26> dirs = [] {
    std::array<Index, 26> d;
    int k = 0;
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x)
          if (x || y || z) d[k++] = Index(x, y, z);
    return d;
  }();
  return dirs;
}

double octileDistance(const Index& a, const Index& b) {
  int d[3] = {std::abs(a.x() - b.x()), std::abs(a.y() - b.y()), std::abs(a.z() - b.z())};
  std::sort(d, d + 3);
  return std::sqrt(3.0) * d[0] + std::sqrt(2.0) * (d[1] - d[0]) + (d[2] - d[1]);
}

double pathCost(const std::vector<Index>& path) {
  double c = 0;
  for (size_t i = 1; i < path.size(); ++i) {
    // jump-point paths have straight or diagonal runs between points: m steps of one unit move
    const Index d = path[i] - path[i - 1];
    const int m = std::max({std::abs(d.x()), std::abs(d.y()), std::abs(d.z())});
    if (m > 0) c += m * moveCost(Index(d.x() / m, d.y() / m, d.z() / m));
  }
  return c;
}

}  // namespace quadsim::planner::search
