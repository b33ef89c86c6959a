#pragma once
// 3D jump point search on the 26-connected grid without corner cutting.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "planner/search/arena.hpp"
#include "planner/search/front_end.hpp"
#include "planner/search/search.hpp"

namespace quadsim::planner::search {

/// 3D JPS. Returns paths of A*'s cost (the path holds the jump points; consecutive ones are
/// joined by straight or diagonal runs).
///
/// Pruning rules for grids without corner cutting. A node x reached from p = x - d keeps only
/// its natural successors (d and the directions made of a subset of d's non-zero components)
/// unless a neighbour is forced. Let the lateral directions l be the non-zero combinations of
/// the axes where d is zero. A neighbour on the side l can be reached from p without passing
/// through x unless a cell p + s + l' is blocked, s ranging over the voxels of p's move box short
/// of x (s = 0 for a straight move; 0, (dx,0,0), (0,dy,0) for a planar diagonal) and l' over
/// the non-zero sub-combinations of l. Such a side l (with x + l free) is forced: x is a jump
/// point and gains the successors l + s for every sub-offset s of d, zero and d included. A 3D
/// diagonal arrival has no lateral axis and never forces. This is a superset of the forced
/// neighbours, so no optimal path is pruned (the property tests check cost = A*'s).
/// Diagonal runs stop where a run along one of their sub-directions finds a jump point.
/// Runs are bounded by a lattice (by default every 8th voxel along a run's axes is a jump point)
/// and straight and planar runs are memoized in a run table that stays valid across searches while
/// the grid (same id, same version) is unchanged, or changed where invalidate() was told. The
/// table is filled in lazily (a generation stamp per voxel, as the search arena): a search on a
/// new grid costs the voxels it touches, plus three vectorized passes over the grid for the
/// open-neighbourhood flags; see jps.cpp.
class Jps final : public FrontEnd {
 public:
  /// A heuristic other than the octile distance (M-JPS). `onEdge` sees every generated edge,
  /// from a node to a jump point of cost `cost`, before the jump point's priority is computed.
  class Heuristic {
   public:
    virtual ~Heuristic() = default;
    virtual double operator()(const Index& p, const Index& goal) const = 0;
    virtual void onEdge(const Index& from, const Index& to, double cost, const Index& goal) = 0;
  };

  static constexpr int kDefaultLattice = 8;
  static constexpr int kMaxLattice = 64;  // run lengths are kept in signed bytes

  /// `lattice`: the period of the jump-point lattice that bounds runs (see jps.cpp), a power of
  /// two in [2, 64]; throws std::invalid_argument otherwise. Short periods make more jump
  /// points and shorter runs: fewer voxels scanned on a new grid, more nodes to expand.
  explicit Jps(int lattice = kDefaultLattice);
  int lattice() const { return lattice_; }
  static bool validLattice(int lattice) {
    return lattice >= 2 && lattice <= kMaxLattice && (lattice & (lattice - 1)) == 0;
  }

  const char* name() const override { return "jps"; }
  bool optimal() const override { return true; }
  /// With the octile heuristic: cheapest paths (jump points from start to goal).
  SearchResult search(const Grid3& grid, const Index& start, const Index& goal,
                      const SearchParams& params = {}) override;
  /// With `heuristic` (nullptr: octile); paths are then as good as the heuristic makes them.
  SearchResult search(const Grid3& grid, const Index& start, const Index& goal,
                      const SearchParams& params, Heuristic* heuristic);
  /// invalidate() then adoptVersion().
  void mapChanged(const Grid3& grid, const Index& lo, const Index& hi) override;

  /// Runs computed (not found in the run table) since construction: the work the table saves.
  long runsComputed() const { return runs_computed_; }
  /// Forgets the run-table entries whose runs may look at the voxels in [lo, hi] (inclusive):
  /// per direction, the starts up to one lattice period behind the box along the direction's
  /// axes and within one voxel of it across them (see jps.cpp), or, when that is more work, all
  /// entries of the voxels within a period of the box, or the whole table when those are more
  /// than half the grid; and computes the openness of the voxels within one voxel of the box
  /// again.
  void invalidate(const Grid3& grid, const Index& lo, const Index& hi);
  /// Declares the table valid for the grid's current version (after invalidate() covered every
  /// change). Without it, a changed grid version rebuilds the whole table.
  void adoptVersion(const Grid3& grid);

 private:
  // search(): the neighbour offsets of `grid` and the run table for it
  void prepareTables(const Grid3& grid);
  // search(): pushes the jump points reached from the node `x_linear`
  void expand(const Grid3& grid, long x_linear, const SearchArena::Node& node, const Index& goal,
              Heuristic* heuristic);
  bool forced(const Grid3& grid, const Index& p, const Index& d);
  /// Bit mask of the forced lateral sides of x = p + d reached from p by d (see the class
  /// comment).
  std::uint32_t forcedLaterals(const Grid3& grid, const Index& p, const Index& d);
  /// Runs from `x` along `d`; on finding a jump point writes it to `out` and returns true.
  bool jump(const Grid3& grid, Index x, const Index& d, const Index& goal, Index& out);
  /// Straight runs, memoized: steps from `x` along axis direction `d` to the
  /// first jump point (ignoring the goal), or minus (1 + steps) to the last free voxel.
  int straightRun(const Grid3& grid, const Index& x, const Index& d);
  /// The same for planar diagonal directions (a step is a jump point when it is forced or a
  /// straight run along one of the two axes from it finds one).
  int planarRun(const Grid3& grid, const Index& x, const Index& d);
  /// Stores a run's result for each of its `count` voxels, `first` + k `stride` (see jps.cpp).
  void storeRun(long first, long stride, int count, int slot, int result);

  /// Per voxel, filled in on first use in a table generation: the run table (per direction a
  /// signed byte, 0: not known; runs are at most a lattice period long, so they fit; 6 axis
  /// directions, then 12 planar diagonals).
  struct RunCell {
    std::uint32_t stamp;  // table generation the entries belong to
    std::int8_t run[18];
    std::uint8_t pad[2];
  };
  /// The voxel's entries, reset first if they belong to an earlier generation.
  RunCell& cell(long i) {
    RunCell& c = cells_[static_cast<size_t>(i)];
    if (c.stamp != generation_) c = RunCell{generation_, {}, {}};
    return c;
  }
  /// The voxel's entry for a run slot, 0 (not known) if it belongs to an earlier generation.
  int knownRun(long i, int slot) const {
    const RunCell& c = cells_[static_cast<size_t>(i)];
    return c.stamp == generation_ ? c.run[slot] : 0;
  }
  /// Whether a voxel and all 26 neighbours are free (then nothing is forced for a move leaving
  /// it, the common case in open space): computed for the whole grid with each table
  /// generation (computeOpenness(), a few vectorized passes: cheaper than voxel by voxel as
  /// soon as a search touches a few percent of the grid), again where invalidate() is told.
  bool open(long i) const { return openness_[static_cast<size_t>(i)] != 0; }
  static bool openAt(const Grid3& grid, const Index& p);
  void computeOpenness(const Grid3& grid);

  int lattice_;
  SearchArena arena_;
  OpenList open_;
  std::vector<RunCell> cells_;
  std::vector<std::uint8_t> openness_;            // per voxel: open (1) or not
  std::vector<std::uint8_t> along_x_, along_xy_;  // computeOpenness()'s passes (scratch)
  std::uint32_t generation_ = 0;
  std::vector<Index> successors_;               // one expansion's directions to run along
  std::vector<std::pair<Index, Index>> jumps_;  // ... and the jump points they reached
  // linear offsets of the 26 neighbours (and the voxel) on the grid being searched
  std::array<long, 27> neighbour_linear_{};
  std::array<long, 3> axis_stride_{};  // linear offsets of a step along x, y and z
  long runs_computed_ = 0;
  std::uint64_t table_grid_ = 0;  // id and version of the grid the table was built on
  std::uint64_t table_version_ = 0;
};

}  // namespace quadsim::planner::search
