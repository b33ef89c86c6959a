#pragma once
// Depth images and camera intrinsics, as the voxel map takes them.
//
// Camera optical frame (the one convention for all cameras in quadsim): x right, y down,
// z forward along the optical axis (OpenCV's). A pixel (u, v) — column u, row v from the top
// left, integer indices at pixel centres — with planar depth z is the point
//   ( (u - cx) / fx * z,  (v - cy) / fy * z,  z )
// in that frame. MuJoCo cameras look along their -z axis with +y up; sim/ converts.

#include <Eigen/Dense>
#include <vector>

namespace quadsim::planner::map {

/// Pinhole intrinsics in pixels.
struct CameraIntrinsics {
  int width = 640;                ///< px (> 0)
  int height = 480;               ///< px (> 0)
  double fx = 433.0, fy = 433.0;  ///< px, focal lengths (> 0)
  double cx = 319.5, cy = 239.5;  ///< px, principal point

  /// Square pixels, principal point at the image centre, vertical field of view `fovy_deg`.
  static CameraIntrinsics fromFovy(int width, int height, double fovy_deg);
};

/// A depth image: planar depth along the optical axis in metres, row-major from the top-left.
/// NaN means "no measurement" (a dropped-out pixel, a failed stereo match): the map skips the
/// pixel. Any other value that is not finite, or <= 0, means "no return" (nothing within the
/// sensor's range): the map clears the ray up to the range.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;  ///< m, width * height values

  float at(int u, int v) const { return depth[static_cast<size_t>(v) * width + u]; }
};

inline CameraIntrinsics CameraIntrinsics::fromFovy(int width, int height, double fovy_deg) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fovy_deg * M_PI / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * width - 0.5;
  k.cy = 0.5 * height - 0.5;
  return k;
}

}  // namespace quadsim::planner::map
