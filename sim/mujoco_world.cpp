#include "sim/mujoco_world.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <stdexcept>

#include "controllers/mixer.hpp"
#include "worlds/mjcf.hpp"
#include "worlds/yaml_util.hpp"

#ifndef QUADSIM_SOURCE_DIR
#define QUADSIM_SOURCE_DIR "."
#endif
#ifndef QUADSIM_INSTALL_DATADIR
#define QUADSIM_INSTALL_DATADIR "/usr/local/share/quadsim"
#endif

namespace quadsim::sim {

std::string dataDirectory() {
  if (const char* env = std::getenv("QUADSIM_DATA_DIR"); env && *env) return env;
  std::error_code ec;
  if (std::filesystem::exists(std::string(QUADSIM_SOURCE_DIR) + "/models/quadrotor.xml", ec))
    return QUADSIM_SOURCE_DIR;
  return QUADSIM_INSTALL_DATADIR;
}

std::string defaultModelPath() { return dataDirectory() + "/models/quadrotor.xml"; }

void checkVehicleModel(const std::string& path, bool video) {
  std::string problem;
  try {
    const MujocoWorld mw(worlds::World{}, path, 1000.0);
    const controllers::Mixer mixer(mw.rotors());
    if (mj_name2id(mw.model(), mjOBJ_CAMERA, "depth") < 0) problem = "no camera named 'depth'";
    if (video && mj_name2id(mw.model(), mjOBJ_CAMERA, "chase") < 0)
      problem = "no camera named 'chase' (the video's view)";
  } catch (const InputError&) {
    throw;  // names the file already (cannot open, not a regular file)
  } catch (const std::exception& e) {
    problem = e.what();
  }
  if (!problem.empty()) throw InputError(path + ": unsuitable vehicle model: " + problem);
}

MujocoWorld::MujocoWorld(const worlds::World& world, const std::string& vehicle_model_path,
                         double physics_rate_hz) {
  // compose the vehicle model with the world and compile it from a virtual file
  const std::string xml = worlds::composeModelXml(worlds::readFile(vehicle_model_path), world);
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "quadsim_composed.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the virtual model file");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  model_ = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!model_) throw std::runtime_error(std::string("MuJoCo cannot compile the model: ") + error);
  model_->opt.timestep = 1.0 / physics_rate_hz;
  data_ = mj_makeData(model_);
  try {
    indexModel(world);
  } catch (...) {
    // a constructor that throws runs no destructor: the model and data are freed here
    mj_deleteData(data_);
    mj_deleteModel(model_);
    data_ = nullptr;
    model_ = nullptr;
    throw;
  }
}

void MujocoWorld::indexModel(const worlds::World& world) {
  // ids of the vehicle, its legs and the world geoms' sources
  vehicle_body_ = mj_name2id(model_, mjOBJ_BODY, "quadrotor");
  if (vehicle_body_ < 0) throw std::runtime_error("vehicle model has no body named 'quadrotor'");
  const int joint = model_->body_jntadr[vehicle_body_];
  if (joint < 0 || model_->jnt_type[joint] != mjJNT_FREE)
    throw std::runtime_error("the body 'quadrotor' must have a free joint (<freejoint/>) first");
  ground_geom_ = mj_name2id(model_, mjOBJ_GEOM, worlds::kGroundGeomName);
  const std::vector<worlds::Primitive> prims = worlds::primitives(world);
  is_leg_.assign(model_->ngeom, false);
  geom_source_.assign(model_->ngeom, "");
  double lowest = 0.0;
  for (int g = 0; g < model_->ngeom; ++g) {
    const char* gname = mj_id2name(model_, mjOBJ_GEOM, g);
    const std::string n = gname ? gname : "";
    if (model_->geom_bodyid[g] == vehicle_body_) {
      is_leg_[g] = n.rfind("leg_", 0) == 0;
      if (model_->geom_contype[g] || model_->geom_conaffinity[g])
        vehicle_collision_geoms_.push_back(g);
      if (is_leg_[g]) {
        // capsule along local z: lowest point = centre z - half length - radius
        lowest = std::min(lowest, model_->geom_pos[3 * g + 2] - model_->geom_size[3 * g + 1] -
                                      model_->geom_size[3 * g]);
      }
    } else if (g == ground_geom_) {
      geom_source_[g] = "ground";
    } else if (n.rfind("obstacle_", 0) == 0) {
      const size_t i = std::stoul(n.substr(9));
      geom_source_[g] = i < prims.size() ? prims[i].source : n;
    }
  }
  rest_height_ = -lowest;
  setObstacleContacts(true);

  // start pose: legs on the start position, heading start_yaw
  const double yaw = world.start_yaw_deg * std::numbers::pi / 180.0;
  setPose(world.start_position + Eigen::Vector3d(0, 0, rest_height_ + 1e-4),
          Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())));
}

void MujocoWorld::setPose(const Eigen::Vector3d& position, const Eigen::Quaterniond& attitude) {
  mjtNum* q = data_->qpos + model_->jnt_qposadr[model_->body_jntadr[vehicle_body_]];
  const Eigen::Quaterniond r = attitude.normalized();
  q[0] = position.x();
  q[1] = position.y();
  q[2] = position.z();
  q[3] = r.w();
  q[4] = r.x();
  q[5] = r.y();
  q[6] = r.z();
  mj_forward(model_, data_);
}

MujocoWorld::~MujocoWorld() {
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

controllers::VehicleState MujocoWorld::state() const {
  const int joint = model_->body_jntadr[vehicle_body_];
  const mjtNum* q = data_->qpos + model_->jnt_qposadr[joint];
  const mjtNum* v = data_->qvel + model_->jnt_dofadr[joint];
  controllers::VehicleState s;
  s.position = Eigen::Vector3d(q[0], q[1], q[2]);
  s.attitude = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  s.velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  s.body_rates = Eigen::Vector3d(v[3], v[4], v[5]);  // free joint: angular velocity in body frame
  return s;
}

controllers::VehicleParams MujocoWorld::vehicleParams() const {
  controllers::VehicleParams p;
  p.mass = model_->body_mass[vehicle_body_];
  const mjtNum* iq = model_->body_iquat + 4 * vehicle_body_;
  const Eigen::Matrix3d r = Eigen::Quaterniond(iq[0], iq[1], iq[2], iq[3]).toRotationMatrix();
  const mjtNum* in = model_->body_inertia + 3 * vehicle_body_;
  p.inertia = r * Eigen::Vector3d(in[0], in[1], in[2]).asDiagonal() * r.transpose();
  p.gravity = -model_->opt.gravity[2];
  return p;
}

std::vector<controllers::Rotor> MujocoWorld::rotors() const {
  std::vector<controllers::Rotor> out;
  const Eigen::Vector3d com(model_->body_ipos[3 * vehicle_body_],
                            model_->body_ipos[3 * vehicle_body_ + 1],
                            model_->body_ipos[3 * vehicle_body_ + 2]);
  for (int a = 0; a < model_->nu; ++a) {
    if (model_->actuator_trntype[a] != mjTRN_SITE)
      throw std::runtime_error("rotor actuators must use a site transmission");
    const int site = model_->actuator_trnid[2 * a];
    const mjtNum* gear = model_->actuator_gear + 6 * a;
    const mjtNum* sq = model_->site_quat + 4 * site;
    const bool along_z = std::abs(gear[0]) < 1e-12 && std::abs(gear[1]) < 1e-12 && gear[2] > 0 &&
                         std::abs(gear[3]) < 1e-12 && std::abs(gear[4]) < 1e-12 &&
                         std::abs(sq[0] - 1) < 1e-9;
    if (!along_z || model_->site_bodyid[site] != vehicle_body_)
      throw std::runtime_error("rotor actuator " + std::to_string(a) +
                               " must thrust along the +z axis of an unrotated vehicle site");
    controllers::Rotor r;
    r.position = Eigen::Vector3d(model_->site_pos[3 * site], model_->site_pos[3 * site + 1],
                                 model_->site_pos[3 * site + 2]) -
                 com;
    r.yaw_coefficient = gear[5] / gear[2];
    r.max_thrust =
        model_->actuator_ctrlrange[2 * a + 1] * model_->actuator_gainprm[mjNGAIN * a] * gear[2];
    out.push_back(r);
  }
  return out;
}

void MujocoWorld::setThrusts(const std::vector<double>& thrusts) {
  for (int a = 0; a < model_->nu && a < static_cast<int>(thrusts.size()); ++a) {
    const mjtNum* gear = model_->actuator_gear + 6 * a;
    data_->ctrl[a] = thrusts[a] / (model_->actuator_gainprm[mjNGAIN * a] * gear[2]);
  }
}

void MujocoWorld::setExternalForce(const Eigen::Vector3d& force) {
  mjtNum* f = data_->xfrc_applied + 6 * vehicle_body_;
  f[0] = force.x();
  f[1] = force.y();
  f[2] = force.z();
}

std::optional<Collision> MujocoWorld::collision() const {
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    int vg = c.geom1, wg = c.geom2;
    if (model_->geom_bodyid[vg] != vehicle_body_) std::swap(vg, wg);
    if (model_->geom_bodyid[vg] != vehicle_body_ || model_->geom_bodyid[wg] == vehicle_body_)
      continue;
    if (wg == ground_geom_ && is_leg_[vg]) continue;  // standing on the legs
    auto name = [&](int g) {
      const char* n = mj_id2name(model_, mjOBJ_GEOM, g);
      return std::string(n ? n : "geom" + std::to_string(g));
    };
    return Collision{name(vg), name(wg), geom_source_[wg]};
  }
  return std::nullopt;
}

void MujocoWorld::setObstacleContacts(bool enabled) {
  const int bits = enabled ? (worlds::kGroundContactBit | worlds::kObstacleContactBit)
                           : worlds::kGroundContactBit;
  for (int g : vehicle_collision_geoms_) {
    model_->geom_contype[g] = bits;
    model_->geom_conaffinity[g] = bits;
  }
}

bool MujocoWorld::legsOnGround() const {
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& c = data_->contact[i];
    if ((c.geom1 == ground_geom_ && is_leg_[c.geom2]) ||
        (c.geom2 == ground_geom_ && is_leg_[c.geom1]))
      return true;
  }
  return false;
}

}  // namespace quadsim::sim
