#include "planner/manager/map_view.hpp"

#include <cmath>

namespace quadsim::planner::manager {

namespace {

// `test` at the centre of every voxel of the box, into `out` (x fastest)
template <class Test>
void readVoxels(const GridFrame& frame, const search::Index& size, std::uint8_t* out,
                const Test& test) {
  size_t i = 0;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x, ++i)
        out[i] = test(frame.centre(search::Index(x, y, z))) ? 1 : 0;
}

}  // namespace

bool MapView::unknown(const Eigen::Vector3d& p) const {
  (void)p;
  return false;
}

double MapView::clearance(const Eigen::Vector3d& p) const {
  (void)p;
  return std::numeric_limits<double>::infinity();
}

void MapView::blockedBox(const GridFrame& frame, const search::Index& size,
                         std::uint8_t* out) const {
  readVoxels(frame, size, out, [this](const Eigen::Vector3d& p) { return blocked(p); });
}

void MapView::unknownBox(const GridFrame& frame, const search::Index& size,
                         std::uint8_t* out) const {
  readVoxels(frame, size, out, [this](const Eigen::Vector3d& p) { return unknown(p); });
}

search::Index MapView::firstVoxel(const GridFrame& frame) const {
  return ((frame.origin - origin()) / resolution()).array().round().cast<int>().matrix();
}

double FunctionMapView::clearance(const Eigen::Vector3d& p) const {
  return clearance_fn ? clearance_fn(p) : MapView::clearance(p);
}

void FunctionMapView::blockedBox(const GridFrame& frame, const search::Index& size,
                                 std::uint8_t* out) const {
  if (blocked_box_fn)
    blocked_box_fn(firstVoxel(frame), size, out);
  else
    MapView::blockedBox(frame, size, out);
}

void FunctionMapView::unknownBox(const GridFrame& frame, const search::Index& size,
                                 std::uint8_t* out) const {
  if (unknown_box_fn)
    unknown_box_fn(firstVoxel(frame), size, out);
  else
    MapView::unknownBox(frame, size, out);
}

void NearPointView::blockedBox(const GridFrame& frame, const search::Index& size,
                               std::uint8_t* out) const {
  inner_.blockedBox(frame, size, out);
  // the voxels whose centre lies within the radius (and a hair: a few more cost nothing but
  // time), in this view's own answers
  const Eigen::Vector3d reach = Eigen::Vector3d::Constant(radius_ + frame.resolution);
  const search::Index lo = frame.toIndex(centre_ - reach).cwiseMax(search::Index::Zero()),
                      hi = frame.toIndex(centre_ + reach).cwiseMin(size - search::Index::Ones());
  if ((lo.array() > hi.array()).any()) return;  // wholly outside the box
  if (patch(frame, size, lo, hi, out)) return;
  const double r2 = (radius_ + 1e-6) * (radius_ + 1e-6);
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const Eigen::Vector3d c = frame.centre(search::Index(x, y, z));
        if ((c - centre_).squaredNorm() > r2) continue;
        out[static_cast<size_t>(x) +
            static_cast<size_t>(size.x()) *
                (static_cast<size_t>(y) + static_cast<size_t>(size.y()) * z)] = blocked(c) ? 1 : 0;
      }
}

}  // namespace quadsim::planner::manager
