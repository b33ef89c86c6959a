#pragma once
// The composed MuJoCo model (vehicle + world) and the glue between it and the controllers:
// reading the vehicle state, the rotor geometry, applying thrusts, classifying contacts.

#include <mujoco/mujoco.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controllers/cascade.hpp"
#include "worlds/world.hpp"

namespace quadsim::sim {

/// Where the models, worlds and configs are: $QUADSIM_DATA_DIR when set, else the source tree
/// this library was built from while it is there, else the installed data directory
/// (PREFIX/share/quadsim).
std::string dataDirectory();

/// Default path of the vehicle model: dataDirectory()/models/quadrotor.xml.
std::string defaultModelPath();

/// Checks that the vehicle model at `path` can fly: it compiles (composed with an empty world),
/// has a body 'quadrotor' with four rotors the mixer can use and a camera 'depth', and, with
/// `video`, a camera 'chase'. Throws InputError "PATH: problem" otherwise.
void checkVehicleModel(const std::string& path, bool video);

/// A contact between the vehicle and the world that is not a landing leg on the ground.
struct Collision {
  std::string vehicle_geom;  ///< e.g. "prop_fl"
  std::string world_geom;    ///< e.g. "ground" or "obstacle_12"
  std::string obstacle;      ///< source of the obstacle, e.g. "cylinders[3]", or "ground"
};

/// Owns mjModel and mjData of one composed model.
class MujocoWorld {
 public:
  /// Composes `vehicle_model_path` with `world` and compiles it with a physics step of
  /// 1/physics_rate_hz. Places the vehicle at the world's start pose. Throws
  /// std::runtime_error with MuJoCo's message when the model does not compile.
  MujocoWorld(const worlds::World& world, const std::string& vehicle_model_path,
              double physics_rate_hz);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  mjModel* model() const { return model_; }
  mjData* data() const { return data_; }
  int vehicleBody() const { return vehicle_body_; }

  /// Body-origin state; angular rate in the body frame.
  controllers::VehicleState state() const;
  /// Mass and inertia about the centre of mass, in the body frame.
  controllers::VehicleParams vehicleParams() const;
  /// Rotor geometry read from the actuators: site position relative to the CoM, yaw torque
  /// coefficient gear[5]/gear[2], max thrust from the control range. Throws std::runtime_error
  /// if an actuator does not thrust along its site's z axis.
  std::vector<controllers::Rotor> rotors() const;

  /// Places the vehicle (body origin, attitude) and recomputes the kinematics.
  void setPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude);

  /// Sets actuator controls (thrust commands, N); the motor lag acts on them.
  void setThrusts(const std::vector<double>& thrusts);
  /// Adds an external force at the vehicle's centre of mass (world frame, N).
  void setExternalForce(const Eigen::Vector3d& force);

  /// First contact of the vehicle with the world other than a leg on the ground, if any.
  std::optional<Collision> collision() const;
  /// Whether any landing leg touches the ground.
  bool legsOnGround() const;

  /// Turns contact detection between the vehicle and the obstacles on or off (the ground is
  /// always on). Obstacle geoms carry contype/conaffinity bit 2 and the vehicle bit 1, so with
  /// contacts off MuJoCo's collision filter rejects every vehicle-obstacle pair before any
  /// distance test; the flight loop switches them on whenever the ground-truth clearance says an
  /// obstacle is near. Starts on.
  void setObstacleContacts(bool enabled);

  /// Height of the body origin above the leg tips when resting level, m.
  double restHeight() const { return rest_height_; }

  /// Source of the obstacle behind geom `id` ("ground", "cylinders[3]", "" for vehicle geoms).
  const std::string& geomSource(int id) const { return geom_source_[id]; }

 private:
  // the ids of the vehicle, its legs and the obstacle geoms, the rest height and the start pose
  void indexModel(const worlds::World& world);

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  int vehicle_body_ = -1;
  int ground_geom_ = -1;
  std::vector<bool> is_leg_;
  std::vector<int> vehicle_collision_geoms_;
  std::vector<std::string> geom_source_;
  double rest_height_ = 0.0;
};

}  // namespace quadsim::sim
