#pragma once
// The flight state machine of the paper's Fig. 13, as used in simulation.

#include <string>
#include <vector>

#include "common/fields.hpp"

namespace quadsim::controllers {

/// Flight states. Manual control of the paper's Fig. 13 has no place in simulation: Start hands
/// over directly to the automatic modes.
enum class FlightState { kStart, kTakeOff, kHover, kMission, kLand, kLanded, kEmergency };

/// Lowercase name of a state ("start", "takeoff", ...).
const char* toString(FlightState state);

/// One logged event: an accepted or refused transition.
struct FlightEvent {
  double time = 0.0;  ///< s of simulated time
  FlightState from = FlightState::kStart;
  FlightState to = FlightState::kStart;
  bool accepted = false;
  std::string reason;  ///< why the transition was asked for (or why it was refused)
};

/// Limits that trigger Emergency from any airborne state.
struct SafetyLimits {
  double max_tilt_deg = 60.0;         ///< deg: tilt beyond this is an emergency
  double max_tracking_error_m = 1.5;  ///< m: position error beyond this is an emergency
};
/// Declares SafetyLimits' fields (common/fields.hpp).
void describeFields(SafetyLimits& s, FieldList& f);

/// Emergency reaction once Emergency is entered.
enum class EmergencyAction { kControlledDescent, kHover };

/// The state machine. Allowed transitions:
///   Start -> TakeOff (self-check passed), TakeOff -> Hover, Hover -> Mission | Land,
///   Mission -> Hover | Land, Land -> Landed, Landed -> TakeOff,
///   any airborne state (TakeOff, Hover, Mission, Land) -> Emergency,
///   Emergency -> Hover (recovered) | Land | Landed.
/// Any other request is refused and logged.
class FlightStateMachine {
 public:
  FlightState state() const { return state_; }

  /// Asks for a transition to `to` at `time`; returns whether it happened. Every request,
  /// accepted or refused, is logged.
  bool request(FlightState to, double time, const std::string& reason);

  /// Whether `from -> to` is an allowed transition.
  static bool allowed(FlightState from, FlightState to);

  const std::vector<FlightEvent>& events() const { return events_; }

 private:
  FlightState state_ = FlightState::kStart;
  std::vector<FlightEvent> events_;
};

/// Self-check of the Start state. Returns an empty string when all is well, otherwise what failed.
std::string selfCheck(bool state_finite, double mass, double hover_thrust_fraction);

}  // namespace quadsim::controllers
