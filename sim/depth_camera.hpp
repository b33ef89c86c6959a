#pragma once
// The simulated depth camera: the model's onboard camera rendered offscreen to metric depth,
// with an optional stereo noise model, at a fixed rate.

#include <cstdint>
#include <memory>
#include <random>

#include "planner/map/depth_image.hpp"
#include "render/depth_renderer.hpp"
#include "render/gl_context.hpp"
#include "sim/mujoco_world.hpp"

namespace quadsim::sim {

/// Depth camera settings; defaults are D435i-like (the paper's RealSense).
struct DepthCameraConfig {
  int width = 640;           ///< px
  int height = 480;          ///< px
  double fovy_deg = 58.0;    ///< deg, vertical field of view (MuJoCo 2.2.2 cameras: square pixels,
                             ///< centred principal point)
  double rate_hz = 15.0;     ///< frames per simulated second
  double min_range_m = 0.2;  ///< m, nearer depths are discarded by the map
  double max_range_m = 5.0;  ///< m, farther is "no return"
  /// mounting pose on the body (body frame x forward, y left, z up); the camera looks along
  /// body +x, pitched down by mount_pitch_deg
  double mount_x_m = 0.09, mount_y_m = 0.0, mount_z_m = 0.0;
  double mount_pitch_deg = 0.0;
  int tessellation_slices = 16;  ///< slices of rendered cylinders/spheres (depth accuracy vs speed)
  /// stereo noise, off by default: sigma = z² * subpixel / (fx * baseline), then dropout and
  /// quantization
  bool noise = false;
  double noise_subpixel = 0.08;    ///< px, disparity error
  double noise_baseline_m = 0.05;  ///< m, stereo baseline (D435: 50 mm)
  double dropout = 0.0;         ///< probability of a pixel without a measurement (NaN) [0, 1), also
                                ///< without noise
  double quantization_m = 0.0;  ///< m, depth step (0: none)
  /// probability [0, 1] that a whole frame is lost (a fault model: a dropped USB frame, a
  /// stalled driver): neither rendered nor integrated; drawn per frame from the flight's seed
  double frame_loss = 0.0;
};
/// Declares DepthCameraConfig's fields (common/fields.hpp).
void describeFields(DepthCameraConfig& c, FieldList& f);

/// One captured frame.
struct DepthFrame {
  planner::map::DepthImage image;
  planner::map::CameraIntrinsics intrinsics;
  Eigen::Isometry3d world_from_optical = Eigen::Isometry3d::Identity();
  double render_ms = 0;  ///< wall time of rendering and readback
};

/// Renders depth from the vehicle's camera named "depth". Owns its GL context.
class DepthCamera {
 public:
  /// Applies the mounting pose and field of view to the model's camera. Throws
  /// std::runtime_error when the model has no "depth" camera or rendering cannot start.
  DepthCamera(MujocoWorld& world, const DepthCameraConfig& config, std::uint64_t seed);
  ~DepthCamera();

  /// Renders the current state (kinematics of `world` must be current).
  DepthFrame capture();
  /// The same into `frame`, reusing its image's storage (a new 1.2 MB image per 640x480 frame
  /// costs its page faults and zero fill every time).
  void capture(DepthFrame& frame);

  const DepthCameraConfig& config() const { return config_; }
  const planner::map::CameraIntrinsics& intrinsics() const { return intrinsics_; }
  int cameraId() const { return camera_id_; }

 private:
  MujocoWorld& world_;
  DepthCameraConfig config_;
  planner::map::CameraIntrinsics intrinsics_;
  int camera_id_ = -1;
  std::unique_ptr<render::GlContext> gl_;
  std::unique_ptr<render::DepthRenderer> renderer_;
  std::mt19937_64 rng_;
};

}  // namespace quadsim::sim
