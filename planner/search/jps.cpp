#include "planner/search/jps.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <stdexcept>

namespace quadsim::planner::search {
namespace {

Index signOf(const Index& v) {
  return Index((v.x() > 0) - (v.x() < 0), (v.y() > 0) - (v.y() < 0), (v.z() > 0) - (v.z() < 0));
}

int dims(const Index& d) { return std::abs(d.x()) + std::abs(d.y()) + std::abs(d.z()); }

// Bounded runs: every voxel whose coordinate along one of the run's axes is a multiple of the
// lattice period is a jump point. In open space unbounded runs sweep whole planes and volumes
// (each diagonal step rescans its sub-directions), which makes 3D JPS slower than A*; extra
// jump points never prune an optimal path, and a lattice (rather than a length counted from
// the start of a run) keeps run results independent of where a run starts, so they memoize.
// A run takes at most one period of steps. `mask` is the period minus one (a power of two).
bool onLattice(const Index& x, const Index& d, int mask) {
  for (int i = 0; i < 3; ++i)
    if (d[i] && (x[i] & mask) == 0) return true;
  return false;
}

// calls fn(s) for every combination s of taking or not each non-zero component of d
template <typename Fn>
void forSubOffsets(const Index& d, bool include_zero, bool include_full, Fn&& fn) {
  for (int mx = 0; mx <= (d.x() != 0); ++mx)
    for (int my = 0; my <= (d.y() != 0); ++my)
      for (int mz = 0; mz <= (d.z() != 0); ++mz) {
        const Index s(mx * d.x(), my * d.y(), mz * d.z());
        const bool zero = !mx && !my && !mz, full = s == d;
        if ((zero && !include_zero) || (full && !include_full)) continue;
        fn(s);
      }
}

// calls fn(l) for every lateral direction of d: the non-zero combinations of -1, 0, 1 over the
// axes where d is zero (bit k of a lateral mask is the k-th call)
template <typename Fn>
void forLaterals(const Index& d, Fn&& fn) {
  const int rx = d.x() == 0, ry = d.y() == 0, rz = d.z() == 0;
  for (int lx = -rx; lx <= rx; ++lx)
    for (int ly = -ry; ly <= ry; ++ly)
      for (int lz = -rz; lz <= rz; ++lz)
        if (lx || ly || lz) fn(Index(lx, ly, lz));
}

// a neighbour offset's number, 0..26 (13 is the voxel itself), and back
int neighbourCode(const Index& o) { return (o.x() + 1) + 3 * (o.y() + 1) + 9 * (o.z() + 1); }
const std::array<Index, 27> kNeighbourOffsets = [] {
  std::array<Index, 27> o;
  for (int code = 0; code < 27; ++code)
    o[code] = Index(code % 3 - 1, code / 3 % 3 - 1, code / 9 - 1);
  return o;
}();
const Index& neighbourOffset(int code) { return kNeighbourOffsets[static_cast<size_t>(code)]; }

// What the search needs of an arrival direction d, listed once (the loops above, run per
// expansion, cost more than the expansion's other work): the natural successors
// (forSubOffsets(d, false, true)), the lateral sides in forLaterals() order, per side the forced
// successors (side plus forSubOffsets(d, true, true)) and the cells behind p that make the side
// forced (side sub-combination plus forSubOffsets(d, true, false)). Same orders as the loops.
// The forced-neighbour test's cells are neighbours of p, listed by neighbourCode(): the side's
// first cell x + l is p + d + l.
struct DirectionTable {
  int natural_count = 0, lateral_count = 0, forced_count = 0;
  std::array<Index, 7> natural;
  std::array<std::array<Index, 4>, 8> forced;
  std::array<int, 8> side_code;  // p + d + l
  std::array<int, 8> behind_count{};
  std::array<std::array<int, 3>, 8> behind_code;  // p + sub-combination of l + sub-offset of d
};

std::array<DirectionTable, 27> buildDirectionTables() {
  std::array<DirectionTable, 27> all;
  for (int code = 0; code < 27; ++code) {
    if (code == 13) continue;  // no direction (every offset would be a lateral side of it)
    const Index& d = neighbourOffset(code);
    DirectionTable& t = all[static_cast<size_t>(code)];
    forSubOffsets(d, false, true, [&](const Index& sub) { t.natural[t.natural_count++] = sub; });
    forLaterals(d, [&](const Index& l) {
      const int k = t.lateral_count++;
      t.side_code[k] = neighbourCode(d + l);
      int f = 0;
      forSubOffsets(d, true, true, [&](const Index& sub) { t.forced[k][f++] = sub + l; });
      t.forced_count = f;
      forSubOffsets(l, false, true, [&](const Index& lsub) {
        forSubOffsets(d, true, false, [&](const Index& sub) {
          t.behind_code[k][t.behind_count[k]++] = neighbourCode(sub + lsub);
        });
      });
    });
  }
  return all;
}

// built at start-up (a function-local static would check its guard on every call)
const std::array<DirectionTable, 27> kDirectionTables = buildDirectionTables();

const DirectionTable& directionTable(const Index& d) {
  return kDirectionTables[static_cast<size_t>(neighbourCode(d))];
}

}  // namespace

Jps::Jps(int lattice) : lattice_(lattice) {
  if (!validLattice(lattice))
    throw std::invalid_argument("JPS: the lattice period must be a power of two in [2, 64]");
}

bool Jps::openAt(const Grid3& grid, const Index& p) {
  if (!((p.array() > 0).all() && (p.array() + 1 < grid.size().array()).all())) return false;
  // nine rows of three around p
  const Index& n = grid.size();
  const long sy = n.x(), sz = static_cast<long>(n.x()) * n.y();
  const std::uint8_t* centre = grid.data() + grid.linear(p);
  std::uint8_t any = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy) {
      const std::uint8_t* row = centre + dz * sz + dy * sy;
      any |= row[-1] | row[0] | row[1];
    }
  return any == 0;
}

void Jps::computeOpenness(const Grid3& grid) {
  // a 3x3x3 dilation of the blocked voxels, one axis at a time: the passes along x and y are
  // flat loops over the whole array (vectorized), which mix in values from across the grid's
  // border (the neighbouring row or slice) only at border voxels; those are never open
  const Index& n = grid.size();
  const size_t count = static_cast<size_t>(grid.cellCount());
  const size_t nx = static_cast<size_t>(n.x()), sy = nx, sz = sy * static_cast<size_t>(n.y());
  openness_.resize(count);
  std::uint8_t* __restrict out = openness_.data();
  if (n.x() < 3 || n.y() < 3 || n.z() < 3) {  // every voxel is on the border
    std::fill(out, out + count, 0);
    return;
  }
  along_x_.resize(count);
  along_xy_.resize(count);
  const std::uint8_t* __restrict g = grid.data();
  std::uint8_t* __restrict a = along_x_.data();
  std::uint8_t* __restrict b = along_xy_.data();
  a[0] = a[count - 1] = 1;
  for (size_t i = 1; i + 1 < count; ++i) a[i] = g[i - 1] | g[i] | g[i + 1];
  for (size_t i = sy; i + sy < count; ++i) b[i] = a[i - sy] | a[i] | a[i + sy];
  // along z, writing the answer: open where nothing is blocked around...
  for (size_t i = sz; i + sz < count; ++i) out[i] = (b[i - sz] | b[i] | b[i + sz]) == 0;
  // ...and not on the border
  std::fill(out, out + sz, 0);
  std::fill(out + count - sz, out + count, 0);
  for (int z = 1; z + 1 < n.z(); ++z) {
    std::uint8_t* slice = out + z * sz;
    std::fill(slice, slice + sy, 0);
    std::fill(slice + sz - sy, slice + sz, 0);
    for (size_t row = sy; row + sy < sz; row += sy) slice[row] = slice[row + nx - 1] = 0;
  }
}

std::uint32_t Jps::forcedLaterals(const Grid3& grid, const Index& p, const Index& d) {
  // every cell looked at behind lies in p's 3x3x3 neighbourhood: none is blocked when p is open
  if (open(grid.linear(p))) return 0;
  // bit k: the k-th lateral side of forLaterals() is forced
  const DirectionTable& t = directionTable(d);
  std::uint32_t mask = 0;
  const Index& n = grid.size();
  if ((p.array() > 0).all() && (p.array() + 1 < n.array()).all()) {
    // inside the grid's border every cell looked at is in the grid: cells by linear offset
    // (neighbour_linear_, set for the grid by search())
    const std::uint8_t* c = grid.data() + grid.linear(p);
    for (int k = 0; k < t.lateral_count; ++k) {
      if (c[neighbour_linear_[static_cast<size_t>(t.side_code[k])]]) continue;
      for (int b = 0; b < t.behind_count[k]; ++b)
        if (c[neighbour_linear_[static_cast<size_t>(t.behind_code[k][b])]]) {
          mask |= 1u << k;
          break;
        }
    }
    return mask;
  }
  for (int k = 0; k < t.lateral_count; ++k) {
    if (grid.blocked(p + neighbourOffset(t.side_code[k]))) continue;
    // the neighbours on side l are reachable from p without x unless a cell behind, on a
    // sub-combination of l, is blocked
    for (int b = 0; b < t.behind_count[k]; ++b)
      if (grid.blocked(p + neighbourOffset(t.behind_code[k][b]))) {
        mask |= 1u << k;
        break;
      }
  }
  return mask;
}

bool Jps::forced(const Grid3& grid, const Index& p, const Index& d) {
  return forcedLaterals(grid, p, d) != 0;
}

// stores a run's result for each of its `count` voxels, first + k stride: `result` belongs to
// the last one, and each voxel before it is one step farther from the run's end
void Jps::storeRun(long first, long stride, int count, int slot, int result) {
  for (int k = 0; k < count; ++k) {
    const int from_end = count - 1 - k;
    cell(first + k * stride).run[slot] =
        static_cast<std::int8_t>(result > 0 ? result + from_end : result - from_end);
  }
}

namespace {

int axisSlot(const Index& d) {  // 0..5 for +x, -x, +y, -y, +z, -z
  if (d.x()) return d.x() > 0 ? 0 : 1;
  if (d.y()) return d.y() > 0 ? 2 : 3;
  return d.z() > 0 ? 4 : 5;
}

// steps from coordinate c (>= 0) in direction sign (+-1) to the next coordinate on the lattice
// of period `lattice` (a power of two): a run's last step
int stepsToLattice(int c, int sign, int lattice) {
  const int r = c & (lattice - 1);
  return sign > 0 ? lattice - r : (r ? r : lattice);
}
// steps from coordinate c in direction sign that stay inside [0, n)
int stepsToBorder(int c, int sign, int n) { return sign > 0 ? n - 1 - c : c; }
}  // namespace

int Jps::straightRun(const Grid3& grid, const Index& start, const Index& d) {
  const int slot = axisSlot(d);
  const long first = grid.linear(start);
  if (const int known = knownRun(first, slot)) return known;
  ++runs_computed_;
  // Walk until blocked, forced or on the lattice, then store every voxel of the run at once.
  // The walk steps by the axis' linear stride: the lattice and the grid's border are a known
  // number of steps away along the axis, and the other coordinates do not change
  const int axis = slot / 2, sign = d[axis];
  const long stride = sign * axis_stride_[static_cast<size_t>(axis)];
  const int to_lattice = stepsToLattice(start[axis], sign, lattice_);
  const int to_border = stepsToBorder(start[axis], sign, grid.size()[axis]);
  const std::uint8_t* cells = grid.data();
  long x = first;
  int steps = 0;  // voxels stepped onto
  int result;
  while (true) {
    // an open voxel (itself and its 26 neighbours free) allows every move and forces nothing
    // (and is never on the border)
    const bool x_open = open(x);
    if (!x_open && (steps == to_border || cells[x + stride])) {
      result = -1;  // blocked right after this voxel, the run's last
      ++steps;      // (which the run holds)
      break;
    }
    ++steps;
    x += stride;
    if (steps == to_lattice || (!x_open && forced(grid, start + (steps - 1) * d, d))) {
      result = 1;
      break;
    }
    if (const int known = knownRun(x, slot)) {  // continue from a known voxel
      result = known > 0 ? known + 1 : known - 1;
      break;
    }
  }
  storeRun(first, stride, steps, slot, result);
  return cell(first).run[slot];
}

namespace {
int planeSlot(const Index& d) {  // 6..17: plane (xy, xz, yz) times the four sign combinations
  if (d.z() == 0) return 6 + (d.x() > 0) * 2 + (d.y() > 0);
  if (d.y() == 0) return 10 + (d.x() > 0) * 2 + (d.z() > 0);
  return 14 + (d.y() > 0) * 2 + (d.z() > 0);
}
}  // namespace

int Jps::planarRun(const Grid3& grid, const Index& start, const Index& d) {
  const int slot = planeSlot(d);
  const long first = grid.linear(start);
  if (const int known = knownRun(first, slot)) return known;
  ++runs_computed_;
  // as straightRun: steps by the linear stride, the lattice and the border counted per axis
  int axis[2], n = 0;
  for (int i = 0; i < 3; ++i)
    if (d[i]) axis[n++] = i;
  const Index e1 = Index::Unit(axis[0]) * d[axis[0]], e2 = Index::Unit(axis[1]) * d[axis[1]];
  const long s1 = d[axis[0]] * axis_stride_[static_cast<size_t>(axis[0])],
             s2 = d[axis[1]] * axis_stride_[static_cast<size_t>(axis[1])], stride = s1 + s2;
  int to_lattice = lattice_, to_border = std::numeric_limits<int>::max();
  for (const int i : axis) {
    to_lattice = std::min(to_lattice, stepsToLattice(start[i], d[i], lattice_));
    to_border = std::min(to_border, stepsToBorder(start[i], d[i], grid.size()[i]));
  }
  const std::uint8_t* cells = grid.data();
  long x = first;
  int steps = 0;
  int result;
  while (true) {
    const bool x_open = open(x);  // as in straightRun
    if (!x_open && (steps == to_border || cells[x + s1] || cells[x + s2] || cells[x + stride])) {
      result = -1;
      ++steps;
      break;
    }
    ++steps;
    x += stride;
    const Index at = start + steps * d;
    if (steps == to_lattice || (!x_open && forced(grid, at - d, d)) ||
        straightRun(grid, at, e1) > 0 || straightRun(grid, at, e2) > 0) {
      result = 1;
      break;
    }
    if (const int known = knownRun(x, slot)) {
      result = known > 0 ? known + 1 : known - 1;
      break;
    }
  }
  storeRun(first, stride, steps, slot, result);
  return cell(first).run[slot];
}

void Jps::invalidate(const Grid3& grid, const Index& lo, const Index& hi) {
  if (table_grid_ != grid.id()) return;  // the table belongs to another grid: it is rebuilt anyway
  // Which entries can depend on a voxel of [lo, hi]. The lattice is absolute: a run along d
  // from v never passes, along an axis i where d moves, the first lattice coordinate beyond
  // v_i (at most L = the period away): its steps stop there, and so do a planar run's straight
  // sub-runs along d's axes (each from a step before the lattice). Every cell a run looks at
  // (its moves' boxes, the forced-neighbour tests, the openness of the voxels it steps from,
  // its sub-runs) lies between v and that bound along d's axes, and within one voxel of its
  // way across them. So the entries to forget, per direction d:
  // - openness: the voxels within one voxel of the box;
  // - runs along d: starts up to L behind the box along d's axes, within one voxel of it
  //   along the others.
  // A run continued from a later voxel's entry (see straightRun) depends on that entry's
  // cells, which lie on its own way within these bounds. (Test
  // JumpPointTableForgetsWhatAChangeCanReachOnSparseMaps fails with one voxel less either way.)
  // All of those lie within the box grown by L along every axis. Per direction, the entries
  // are forgotten in the direction's region (a pass each: few voxels for a small box); when
  // that touches more voxels than the whole region holds (a large box), one pass over the
  // region forgets every entry of its voxels instead (a little more than needed); when the
  // region is most of the grid, a new generation forgets everything at once.
  const Index last = grid.size() - Index::Ones();
  const auto clipped = [&](Index a, Index b, Index& ca, Index& cb) {
    ca = a.cwiseMax(Index::Zero());
    cb = b.cwiseMin(last);
    const Index e = (cb - ca + Index::Ones()).cwiseMax(Index::Zero());
    return static_cast<long>(e.x()) * e.y() * e.z();
  };
  // the directions' regions
  std::vector<std::pair<Index, Index>> regions;
  std::vector<int> slots;
  long per_direction = 0;
  for (const Index& d : directions26()) {
    const int n = dims(d);
    if (n == 3) continue;  // 3D diagonal runs are not memoized
    Index a = lo, b = hi;
    for (int i = 0; i < 3; ++i) {
      if (d[i] > 0) a[i] -= lattice_;
      if (d[i] < 0) b[i] += lattice_;
      if (d[i] == 0) --a[i], ++b[i];
    }
    Index ca, cb;
    per_direction += clipped(a, b, ca, cb);
    regions.push_back({ca, cb});
    slots.push_back(n == 1 ? axisSlot(d) : planeSlot(d));
  }
  Index ra, rb;
  const long region =
      clipped(lo - Index::Constant(lattice_), hi + Index::Constant(lattice_), ra, rb);
  if (region == 0) return;
  if (2 * region > grid.cellCount()) {
    if (++generation_ == 0) {
      for (RunCell& c : cells_) c.stamp = 0;
      generation_ = 1;
    }
    computeOpenness(grid);
    return;
  }
  if (region < per_direction) {
    const int n = rb.x() - ra.x() + 1;
    for (int z = ra.z(); z <= rb.z(); ++z)
      for (int y = ra.y(); y <= rb.y(); ++y) {
        RunCell* row = cells_.data() + grid.linear(Index(ra.x(), y, z));
        for (int x = 0; x < n; ++x) row[x].stamp = 0;  // 0: no generation's
      }
  } else {
    // entries of an earlier generation are cleared too (harmless: they read as unknown anyway,
    // and are reset on first use), so the loops do not branch per cell
    for (size_t k = 0; k < regions.size(); ++k) {
      const auto& [a, b] = regions[k];
      if ((a.array() > b.array()).any()) continue;
      const int n = b.x() - a.x() + 1;
      for (int z = a.z(); z <= b.z(); ++z)
        for (int y = a.y(); y <= b.y(); ++y) {
          RunCell* row = cells_.data() + grid.linear(Index(a.x(), y, z));
          for (int x = 0; x < n; ++x) row[x].run[slots[k]] = 0;
        }
    }
  }
  // openness: computed again for the voxels within one voxel of the box
  const Index oa = (lo - Index::Ones()).cwiseMax(Index::Zero()),
              ob = (hi + Index::Ones()).cwiseMin(last);
  for (int z = oa.z(); z <= ob.z(); ++z)
    for (int y = oa.y(); y <= ob.y(); ++y)
      for (int x = oa.x(); x <= ob.x(); ++x)
        openness_[static_cast<size_t>(grid.linear(Index(x, y, z)))] = openAt(grid, Index(x, y, z));
}

void Jps::adoptVersion(const Grid3& grid) {
  if (table_grid_ == grid.id()) table_version_ = grid.version();
}

bool Jps::jump(const Grid3& grid, Index x, const Index& d, const Index& goal, Index& out) {
  if (dims(d) == 2) {
    // planar diagonal: memoized run; the goal stops it at the first step from which it lies on
    // the diagonal or on a straight run along one of the two axes
    const int run = planarRun(grid, x, d);
    const int reach = run > 0 ? run : -run - 1;  // steps that can hold the goal's stop
    int best = run > 0 ? run : std::numeric_limits<int>::max();
    const Index off = goal - x;
    int axes[2], other = 0, n = 0;
    for (int i = 0; i < 3; ++i) (d[i] ? axes[n++] : other) = i;
    if (off[other] == 0) {
      for (int c = 0; c < 2; ++c) {
        const int i = axes[c], j = axes[1 - c];
        const int k = off[j] * d[j];  // the step whose axis-j coordinate is the goal's
        if (k < 1 || k > reach || k >= best) continue;
        const int m = (off[i] - k * d[i]) * d[i];  // then this many steps along axis i
        if (m < 0) continue;
        if (m > 0) {
          Index e = Index::Zero();
          e[i] = d[i];
          const int r = straightRun(grid, x + k * d, e);
          if ((r > 0 ? r : -r - 1) < m) continue;
        }
        best = k;
      }
    }
    if (best == std::numeric_limits<int>::max()) return false;
    out = x + best * d;
    return true;
  }
  if (dims(d) == 1) {
    // straight: memoized run; the goal stops it if it lies on the run before its end
    const int run = straightRun(grid, x, d);
    const int length = run > 0 ? run : -run - 1;  // voxels stepped onto
    const Index off = goal - x;
    const int along = off.dot(d);
    if (along > 0 && along <= length && off == along * d) {
      out = goal;
      return true;
    }
    if (run > 0) {
      out = x + run * d;
      return true;
    }
    return false;
  }
  while (true) {
    const bool x_open = open(grid.linear(x));  // as in straightRun
    if (!x_open && !moveAllowed(grid, x, d)) return false;
    const Index p = x;
    x += d;
    if (x == goal || onLattice(x, d, lattice_ - 1) || (!x_open && forced(grid, p, d))) {
      out = x;
      return true;
    }
    // 3D diagonal: a run along a sub-direction that finds a jump point makes x one
    bool found = false;
    Index ignored;
    forSubOffsets(d, false, false,
                  [&](const Index& s) { found = found || jump(grid, x, s, goal, ignored); });
    if (found) {
      out = x;
      return true;
    }
  }
}

SearchResult Jps::search(const Grid3& grid, const Index& start, const Index& goal,
                         const SearchParams& params) {
  return search(grid, start, goal, params, nullptr);
}

void Jps::mapChanged(const Grid3& grid, const Index& lo, const Index& hi) {
  invalidate(grid, lo, hi);
  adoptVersion(grid);
}

void Jps::prepareTables(const Grid3& grid) {
  for (int code = 0; code < 27; ++code) {
    const Index& o = neighbourOffset(code);
    neighbour_linear_[static_cast<size_t>(code)] =
        o.x() +
        static_cast<long>(grid.size().x()) * (o.y() + static_cast<long>(grid.size().y()) * o.z());
  }
  axis_stride_ = {1, grid.size().x(), static_cast<long>(grid.size().x()) * grid.size().y()};
  // the run table (0: not known) stays valid across searches on the same, unchanged grid
  if (table_grid_ != grid.id() || table_version_ != grid.version()) {
    // a new generation: every voxel's entries are unknown until first used. The storage only
    // grows, as the arena's: entries of earlier generations, of any grid, count as unknown
    if (cells_.size() < static_cast<size_t>(grid.cellCount()))
      cells_.resize(static_cast<size_t>(grid.cellCount()), RunCell{0, {}, {}});
    if (++generation_ == 0) {
      for (RunCell& c : cells_) c.stamp = 0;
      generation_ = 1;
    }
    table_grid_ = grid.id();
    table_version_ = grid.version();
    computeOpenness(grid);
  }
}

SearchResult Jps::search(const Grid3& grid, const Index& start, const Index& goal,
                         const SearchParams& params, Heuristic* heuristic) {
  const auto h = [&](const Index& p) {
    return heuristic ? (*heuristic)(p, goal) : octileDistance(p, goal);
  };
  return bestFirstSearch(
      grid, start, goal, params, arena_, open_, [&] { prepareTables(grid); },
      [&] { return h(start); },
      [&](long x_linear, const SearchArena::Node& node) {
        expand(grid, x_linear, node, goal, heuristic);
      });
}

void Jps::expand(const Grid3& grid, long x_linear, const SearchArena::Node& node, const Index& goal,
                 Heuristic* heuristic) {
  // successors: all directions at the start; otherwise the natural ones (sub-directions of
  // the arrival direction d) and, on each forced lateral side l, l plus a sub-offset of d
  const Index x = grid.fromLinear(x_linear);
  successors_.clear();
  if (node.parent < 0) {
    for (const Index& dir : directions26()) successors_.push_back(dir);
  } else {
    const Index d = signOf(x - grid.fromLinear(node.parent));
    const DirectionTable& t = directionTable(d);
    successors_.insert(successors_.end(), t.natural.begin(), t.natural.begin() + t.natural_count);
    const std::uint32_t mask = forcedLaterals(grid, x - d, d);
    for (std::uint32_t m = mask; m; m &= m - 1) {  // the forced sides, in order
      const int k = __builtin_ctz(m);
      successors_.insert(successors_.end(), t.forced[k].begin(),
                         t.forced[k].begin() + t.forced_count);
    }
  }
  // the jumps first, their arena nodes fetched meanwhile (touched at random: cache misses),
  // then the nodes in the same order as the jumps
  jumps_.clear();
  for (const Index& dir : successors_) {
    Index y;
    if (!jump(grid, x, dir, goal, y)) continue;
    arena_.prefetch(grid.linear(y));
    jumps_.push_back({y, dir});
  }
  for (const auto& [y, dir] : jumps_) {
    const long yi = grid.linear(y);
    SearchArena::Node& n = arena_.touch(yi);
    const int steps = (y - x).cwiseAbs().maxCoeff();
    const double g = node.g + steps * moveCost(dir);
    if (n.closed) {
      // a heuristic that is not consistent (M-JPS's) can close a jump point reached the long
      // way, from another direction: its successors follow that direction and may prune the
      // only runs on to the goal (a goal in plain sight was reported unreachable). Such a
      // node is opened again when a shorter way to it turns up. The octile heuristic is
      // consistent: closed nodes have their shortest way, and nothing is reopened.
      if (!heuristic || !(g < n.g - 1e-9)) continue;
      n.closed = 0;
    }
    if (g < n.g) {
      n.g = g;
      n.parent = static_cast<std::int32_t>(x_linear);
      if (heuristic) heuristic->onEdge(x, y, g - node.g, goal);
      open_.push({g + (heuristic ? (*heuristic)(y, goal) : octileDistance(y, goal)),
                  static_cast<float>(g), static_cast<std::int32_t>(yi)});
    }
  }
}

}  // namespace quadsim::planner::search
