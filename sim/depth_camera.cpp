#include "sim/depth_camera.hpp"

#include <limits>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace quadsim::sim {

void describeFields(DepthCameraConfig& c, FieldList& f) {
  f.integer("width", c.width, 16, 1920, "px");
  f.integer("height", c.height, 16, 1080, "px");
  f.number("fovy_deg", c.fovy_deg, 10, 150, "deg, vertical field of view");
  f.number("rate_hz", c.rate_hz, 0.5, 120, "Hz, frames per simulated second");
  f.number("min_range_m", c.min_range_m, 0, 10, "m, nearer depths discarded");
  f.number("max_range_m", c.max_range_m, 0.5, 50, "m, farther is no return");
  f.number("mount_x_m", c.mount_x_m, -1, 1, "m, body frame");
  f.number("mount_y_m", c.mount_y_m, -1, 1, "m, body frame");
  f.number("mount_z_m", c.mount_z_m, -1, 1, "m, body frame");
  f.number("mount_pitch_deg", c.mount_pitch_deg, -90, 90, "deg, down positive");
  f.integer("tessellation_slices", c.tessellation_slices, 3, 64, "slices of rendered round shapes");
  f.flag("noise", c.noise, "stereo noise model");
  f.number("noise_subpixel", c.noise_subpixel, 0, 2, "px, disparity error");
  f.number("noise_baseline_m", c.noise_baseline_m, 0.001, 1, "m, stereo baseline");
  f.number("dropout", c.dropout, 0, 0.99,
           "probability of a pixel without a measurement (the map skips it)");
  f.number("quantization_m", c.quantization_m, 0, 0.5, "m, depth step (0: none)");
  f.number("frame_loss", c.frame_loss, 0, 1,
           "probability that a whole depth frame is lost (fault model)");
}

DepthCamera::DepthCamera(MujocoWorld& world, const DepthCameraConfig& config, std::uint64_t seed)
    : world_(world), config_(config), rng_(seed) {
  mjModel* m = world.model();
  camera_id_ = mj_name2id(m, mjOBJ_CAMERA, "depth");
  if (camera_id_ < 0) throw std::runtime_error("the vehicle model has no camera named 'depth'");

  // mounting pose: camera -z (its view axis) along body +x pitched down, +y up
  const double pitch = config.mount_pitch_deg * M_PI / 180.0;
  const Eigen::Vector3d forward(std::cos(pitch), 0, -std::sin(pitch));
  const Eigen::Vector3d up(std::sin(pitch), 0, std::cos(pitch));
  Eigen::Matrix3d body_from_camera;
  body_from_camera << forward.cross(up), up, -forward;  // columns: x right, y up, z back
  const Eigen::Quaterniond q(body_from_camera);
  const int c = camera_id_;
  m->cam_pos[3 * c] = config.mount_x_m;
  m->cam_pos[3 * c + 1] = config.mount_y_m;
  m->cam_pos[3 * c + 2] = config.mount_z_m;
  m->cam_quat[4 * c] = q.w();
  m->cam_quat[4 * c + 1] = q.x();
  m->cam_quat[4 * c + 2] = q.y();
  m->cam_quat[4 * c + 3] = q.z();
  m->cam_fovy[c] = config.fovy_deg;
  mj_forward(m, world.data());
  intrinsics_ =
      planner::map::CameraIntrinsics::fromFovy(config.width, config.height, config.fovy_deg);

  gl_ = std::make_unique<render::GlContext>(config.width, config.height);
  renderer_ = std::make_unique<render::DepthRenderer>(
      m, c, config.width, config.height, world.vehicleBody(), config.tessellation_slices);
}

DepthCamera::~DepthCamera() = default;

DepthFrame DepthCamera::capture() {
  DepthFrame frame;
  capture(frame);
  return frame;
}

void DepthCamera::capture(DepthFrame& frame) {
  const auto start = std::chrono::steady_clock::now();
  frame.intrinsics = intrinsics_;
  frame.image.width = config_.width;
  frame.image.height = config_.height;
  gl_->makeCurrent();
  renderer_->render(world_.data(), config_.max_range_m, frame.image.depth);

  // optional dropout (pixels without a measurement: NaN, which the map skips) and stereo noise:
  // axial noise growing with z², quantization; a noisy depth outside the range is no measurement
  if (config_.dropout > 0 || config_.noise) {
    std::normal_distribution<float> normal(0.0f, 1.0f);
    std::uniform_real_distribution<float> uniform(0.0f, 1.0f);
    const double k = config_.noise_subpixel / (intrinsics_.fx * config_.noise_baseline_m);
    const float unmeasured = std::numeric_limits<float>::quiet_NaN();
    for (float& z : frame.image.depth) {
      if (z <= 0) continue;
      if (config_.dropout > 0 && uniform(rng_) < config_.dropout) {
        z = unmeasured;
        continue;
      }
      if (!config_.noise) continue;
      z += static_cast<float>(k * z * z) * normal(rng_);
      if (config_.quantization_m > 0)
        z = std::round(z / config_.quantization_m) * config_.quantization_m;
      if (z <= 0 || z > config_.max_range_m) z = unmeasured;
    }
  }

  // optical frame: x right, y down, z forward = MuJoCo camera frame with y and z flipped
  const mjtNum* p = world_.data()->cam_xpos + 3 * camera_id_;
  const mjtNum* r = world_.data()->cam_xmat + 9 * camera_id_;
  Eigen::Matrix3d world_from_mjcam;
  world_from_mjcam << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  frame.world_from_optical.linear() = world_from_mjcam * Eigen::Vector3d(1, -1, -1).asDiagonal();
  frame.world_from_optical.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  frame.render_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace quadsim::sim
