#pragma once
// Fault models of a flight: what a real vehicle meets and a simulator's true state hides. Each is
// off by default, configured under `faults.*` (see FaultConfig) and seeded from the flight's
// seed, each on a random stream of its own (turning one on leaves the others' draws unchanged).

#include <cstdint>
#include <optional>
#include <random>

#include <Eigen/Geometry>

#include "common/fields.hpp"
#include "controllers/cascade.hpp"

namespace quadsim::sim {

/// State-estimation errors: what the controller, the safety checks and the map (through the
/// camera pose) get instead of the true state. Noise is a first-order Gauss-Markov process per
/// axis (std as given, correlation time noise_time_constant_s; 0: white per control tick);
/// biases are constant per flight, drawn per axis from N(0, std²).
struct EstimateFaults {
  double position_noise_m = 0;         ///< m, std per axis [0, 10]
  double velocity_noise_mps = 0;       ///< m/s, std per axis [0, 10]
  double attitude_noise_deg = 0;       ///< deg, std per axis (a small rotation) [0, 30]
  double gyro_noise_dps = 0;           ///< deg/s, std per axis of the body rates [0, 100]
  double noise_time_constant_s = 0.2;  ///< s, correlation time of the noise [0, 100]
  double position_bias_m = 0;          ///< m, std of the constant bias per axis [0, 10]
  double velocity_bias_mps = 0;        ///< m/s [0, 10]
  double attitude_bias_deg = 0;        ///< deg [0, 30]
  double gyro_bias_dps = 0;            ///< deg/s [0, 100]
};

/// Odometry errors that grow or jump, added to the position estimate.
struct OdometryFaults {
  /// the position error grows by this fraction of each metre flown (0.01: 1 % per metre), along
  /// a direction that wanders slowly (a random walk of 0.1 rad/√s) [0, 1]
  double drift_per_m = 0;
  double jump_rate_hz = 0;  ///< jumps (relocalisations): Poisson rate, 1/s [0, 10]
  double jump_m = 0;        ///< m, size of each jump, in a random direction [0, 10]
};

/// Depth camera timing.
struct CameraFaults {
  /// s a depth frame takes from capture (the pose it was taken at) to the map [0, 1]
  double latency_s = 0;
};

/// Planner computation time.
struct PlannerFaults {
  /// s from a planner update to its plan taking effect: the vehicle flies the old trajectory
  /// until then and the planner is busy (no update starts) [0, 2]
  double latency_s = 0;
  /// add the update's measured wall time to latency_s (flights then depend on the machine's
  /// speed and are not repeatable)
  bool measured_latency = false;
};

/// A motor that loses thrust in flight.
struct MotorFaults {
  int index = 0;             ///< rotor that degrades, 0-based [0, 3]
  double thrust_factor = 1;  ///< its share of the commanded thrust from at_s [0, 1]
  double at_s = 0;           ///< s of sim time at which it degrades
};

/// Steady wind: under a linear rotor-drag model F = c (w - v) the wind adds the constant force
/// c·w while airborne (the still-air part -c·v is not modelled: the vehicle model has none).
struct WindFaults {
  double speed_mps = 0;          ///< m/s [0, 20]
  double direction_deg = 0;      ///< deg, where the wind blows to, from +x towards +y
  double drag_n_per_mps = 0.25;  ///< N per m/s, c of the drag model [0, 10]
};

/// Every fault model's settings.
struct FaultConfig {
  EstimateFaults estimate;
  OdometryFaults odometry;
  CameraFaults camera;
  PlannerFaults planner;
  MotorFaults motor;
  WindFaults wind;
};

/// Declare the fault models' fields (common/fields.hpp).
void describeFields(EstimateFaults& e, FieldList& f);
void describeFields(OdometryFaults& o, FieldList& f);
void describeFields(CameraFaults& c, FieldList& f);
void describeFields(PlannerFaults& p, FieldList& f);
void describeFields(MotorFaults& m, FieldList& f);
void describeFields(WindFaults& w, FieldList& f);
void describeFields(FaultConfig& c, FieldList& f);

/// The steady wind's force (world frame, N), zero when off.
Eigen::Vector3d windForce(const WindFaults& wind);

/// The state estimate of a flight under EstimateFaults and OdometryFaults.
class StateEstimator {
 public:
  StateEstimator(const EstimateFaults& faults, const OdometryFaults& odometry, std::uint64_t seed);
  /// Whether any error is configured (without, estimate() returns the true state).
  bool active() const { return active_; }
  /// The estimate of `truth`, advancing the error processes by dt (s, the control period).
  controllers::VehicleState estimate(const controllers::VehicleState& truth, double dt);
  /// The last estimate's pose error as a transform of the world: estimated pose = error * true
  /// pose (identity when inactive); depth frames are registered with it.
  const Eigen::Isometry3d& poseError() const { return pose_error_; }
  /// The odometry jumps so far.
  int jumps() const { return jumps_; }

 private:
  // advances a Gauss-Markov error `state` of `std` by dt; returns it
  const Eigen::Vector3d& gaussMarkov(Eigen::Vector3d& state, double std, double dt);
  Eigen::Vector3d normal3(std::mt19937_64& rng);

  EstimateFaults f_;
  OdometryFaults odometry_;
  bool active_ = false;
  std::mt19937_64 rng_, jump_rng_;  // noise, biases and drift; jumps
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d position_noise_ = Eigen::Vector3d::Zero(), velocity_noise_ = position_noise_;
  Eigen::Vector3d attitude_noise_ = position_noise_, gyro_noise_ = position_noise_;
  Eigen::Vector3d position_bias_, velocity_bias_, attitude_bias_, gyro_bias_;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero(), drift_direction_;
  Eigen::Vector3d jump_offset_ = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d> last_position_;
  Eigen::Isometry3d pose_error_ = Eigen::Isometry3d::Identity();
  int jumps_ = 0;
};

}  // namespace quadsim::sim
