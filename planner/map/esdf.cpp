#include "planner/map/esdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace quadsim::planner::map {

namespace {
constexpr double kNoSite = 1e20;  // squared voxel units: no site along a line
}  // namespace

void distanceTransform1d(const double* f, int n, double infinity, double* d, int* v, double* z) {
  // the lower envelope of the parabolas (q - p)² + f[p] of the sites p
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= infinity) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -std::numeric_limits<double>::infinity();
      z[1] = std::numeric_limits<double>::infinity();
      continue;
    }
    double s = 0;
    for (;;) {
      const int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[k]) break;
      --k;  // z[0] is -inf: k never drops below 0 here
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  if (k < 0) {
    std::fill(d, d + n, infinity);
    return;
  }
  // read the envelope off at every q
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double e = q - v[k];
    d[q] = e * e + f[v[k]];
  }
}

void Esdf::transform(const std::uint8_t* occupied, std::uint8_t target, std::vector<double>& out) {
  const int nx = size_.x(), ny = size_.y(), nz = size_.z();
  const long n = static_cast<long>(nx) * ny * nz;
  out.resize(static_cast<size_t>(n));
  for (long k = 0; k < n; ++k) out[k] = ((occupied[k] != 0) == (target != 0)) ? 0.0 : kNoSite;
  const int longest = std::max({nx, ny, nz});
  f_.resize(longest);
  d_.resize(longest);
  z_.resize(longest + 1);
  v_.resize(longest);
  // one pass per axis: gather a line, transform it, scatter it back
  const auto pass = [&](int length, long stride, long lines, auto line_start) {
    for (long l = 0; l < lines; ++l) {
      const long first = line_start(l);
      for (int q = 0; q < length; ++q) f_[q] = out[first + q * stride];
      distanceTransform1d(f_.data(), length, kNoSite, d_.data(), v_.data(), z_.data());
      for (int q = 0; q < length; ++q) out[first + q * stride] = d_[q];
    }
  };
  pass(nx, 1, static_cast<long>(ny) * nz, [&](long l) { return l * nx; });
  pass(ny, nx, static_cast<long>(nx) * nz,
       [&](long l) { return (l % nx) + (l / nx) * static_cast<long>(nx) * ny; });
  pass(nz, static_cast<long>(nx) * ny, static_cast<long>(nx) * ny, [&](long l) { return l; });
}

void Esdf::build(const std::uint8_t* occupied, const Eigen::Vector3i& size,
                 const Eigen::Vector3d& origin, double resolution) {
  if ((size.array() <= 0).any() || !(resolution > 0))
    throw std::invalid_argument("esdf: size and resolution must be positive");
  size_ = size;
  origin_ = origin;
  resolution_ = resolution;
  transform(occupied, 1, pos_);  // free voxels: distance to the occupied ones
  transform(occupied, 0, neg_);  // occupied voxels: distance to the free ones
  const long n = static_cast<long>(size.x()) * size.y() * size.z();
  dist_.resize(static_cast<size_t>(n));
  const double half = 0.5 * resolution;
  for (long k = 0; k < n; ++k) {
    if (occupied[k] == 0)
      dist_[k] = pos_[k] >= 0.5 * kNoSite ? kFar : std::sqrt(pos_[k]) * resolution - half;
    else
      dist_[k] = neg_[k] >= 0.5 * kNoSite ? -kFar : -(std::sqrt(neg_[k]) * resolution - half);
  }
}

double Esdf::distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  // per axis: the two centres around p and the weight of the upper one
  int lo[3], hi[3];
  double t[3];
  bool inside[3];
  for (int a = 0; a < 3; ++a) {
    const double u = (p[a] - origin_[a]) / resolution_ - 0.5;
    if (size_[a] == 1) {
      lo[a] = hi[a] = 0;
      t[a] = 0;
      inside[a] = false;
      continue;
    }
    const double f = std::floor(u);
    lo[a] = static_cast<int>(std::clamp(f, 0.0, double(size_[a] - 2)));
    hi[a] = lo[a] + 1;
    const double w = u - lo[a];
    inside[a] = w >= 0 && w <= 1;
    t[a] = std::clamp(w, 0.0, 1.0);
  }
  // the eight corner values
  double c[2][2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k)
        c[i][j][k] =
            voxelDistance(Eigen::Vector3i(i ? hi[0] : lo[0], j ? hi[1] : lo[1], k ? hi[2] : lo[2]));
  // along x, then y, then z
  double cx[2][2];
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k) cx[j][k] = (1 - t[0]) * c[0][j][k] + t[0] * c[1][j][k];
  const double cy0 = (1 - t[1]) * cx[0][0] + t[1] * cx[1][0];
  const double cy1 = (1 - t[1]) * cx[0][1] + t[1] * cx[1][1];
  const double value = (1 - t[2]) * cy0 + t[2] * cy1;
  if (gradient) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    if (inside[2]) g.z() = cy1 - cy0;
    if (inside[1]) g.y() = (1 - t[2]) * (cx[1][0] - cx[0][0]) + t[2] * (cx[1][1] - cx[0][1]);
    if (inside[0]) {
      double dx[2][2];
      for (int j = 0; j < 2; ++j)
        for (int k = 0; k < 2; ++k) dx[j][k] = c[1][j][k] - c[0][j][k];
      g.x() = (1 - t[2]) * ((1 - t[1]) * dx[0][0] + t[1] * dx[1][0]) +
              t[2] * ((1 - t[1]) * dx[0][1] + t[1] * dx[1][1]);
    }
    *gradient = g / resolution_;
  }
  return value;
}

}  // namespace quadsim::planner::map
