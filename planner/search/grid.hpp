#pragma once
// A dense 3D occupancy grid for graph search, and the 26-connected move model shared by A*,
// JPS and M-JPS: costs 1, √2, √3 and no corner cutting (every voxel of the box a move spans
// must be free).

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace quadsim::planner::search {

using Index = Eigen::Vector3i;

/// A box of voxels, each free or blocked; everything outside the box is blocked.
class Grid3 {
 public:
  Grid3() : id_(newId()) {}
  /// All voxels free. `size` components must be positive.
  explicit Grid3(const Index& size);
  // a copy is a grid of its own (it may change apart from the original): it gets a new id;
  // a moved-to grid keeps the contents and the id, the emptied source gets a new one
  Grid3(const Grid3& o) : size_(o.size_), cells_(o.cells_), version_(o.version_), id_(newId()) {}
  Grid3(Grid3&& o) noexcept;
  Grid3& operator=(const Grid3& o);
  Grid3& operator=(Grid3&& o) noexcept;

  const Index& size() const { return size_; }
  long cellCount() const { return static_cast<long>(size_.x()) * size_.y() * size_.z(); }
  bool inside(const Index& i) const {
    return i.x() >= 0 && i.y() >= 0 && i.z() >= 0 && i.x() < size_.x() && i.y() < size_.y() &&
           i.z() < size_.z();
  }
  long linear(const Index& i) const {
    return i.x() + static_cast<long>(size_.x()) * (i.y() + static_cast<long>(size_.y()) * i.z());
  }
  Index fromLinear(long l) const {
    return Index(static_cast<int>(l % size_.x()), static_cast<int>((l / size_.x()) % size_.y()),
                 static_cast<int>(l / (static_cast<long>(size_.x()) * size_.y())));
  }
  /// Blocked, or outside the box.
  bool blocked(const Index& i) const { return !inside(i) || cells_[linear(i)] != 0; }
  void setBlocked(const Index& i, bool b) {
    if (!inside(i)) return;
    std::uint8_t& c = cells_[linear(i)];
    if (c != (b ? 1 : 0)) ++version_;
    c = b ? 1 : 0;
  }
  /// Sets every voxel from `cells` (cellCount() values as data() holds them: x fastest, then
  /// y, then z; 0 free, 1 blocked), the version changed once if any voxel changed.
  void assign(const std::uint8_t* cells);
  /// The cells, x fastest, then y, then z (0 free, 1 blocked).
  const std::uint8_t* data() const { return cells_.data(); }
  /// Increases with every change of a voxel, or once with an assign() that changes any (caches
  /// built on the grid compare it).
  std::uint64_t version() const { return version_; }
  /// Unique among all grids of the process, also those created after this one is gone (at
  /// the same address): caches key on (id, version), never on the grid's address.
  std::uint64_t id() const { return id_; }

 private:
  Index size_ = Index::Zero();
  std::vector<std::uint8_t> cells_;
  std::uint64_t version_ = 0;
  std::uint64_t id_;

  static std::uint64_t newId();
};

/// Cost of a move by `d` (components in {-1, 0, 1}, not all zero): 1, √2 or √3.
inline double moveCost(const Index& d) {
  static const double kCost[4] = {0.0, 1.0, std::sqrt(2.0), std::sqrt(3.0)};
  return kCost[std::abs(d.x()) + std::abs(d.y()) + std::abs(d.z())];
}

/// Whether the move from `from` by `d` is allowed: every voxel of the box it spans is free.
bool moveAllowed(const Grid3& grid, const Index& from, const Index& d);

/// The 26 neighbour directions.
const std::array<Index, 26>& directions26();

/// Octile distance: √3 d1 + √2 (d2 - d1) + (d3 - d2) for sorted |differences| d1 <= d2 <= d3;
/// the exact cost between two voxels in free space, hence admissible and consistent.
double octileDistance(const Index& a, const Index& b);

/// Cost of a path of voxels whose consecutive points are joined by straight or diagonal runs
/// (a multiple of one of the 26 directions), as A* and JPS return them.
double pathCost(const std::vector<Index>& path);

}  // namespace quadsim::planner::search
