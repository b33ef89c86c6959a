#include "controllers/flight_state_machine.hpp"

namespace quadsim::controllers {

void describeFields(SafetyLimits& s, FieldList& f) {
  f.number("max_tilt_deg", s.max_tilt_deg, 10, 90, "deg, tilt that triggers Emergency");
  f.number("max_tracking_error_m", s.max_tracking_error_m, 0.1, 100,
           "m, tracking error that triggers Emergency");
}

const char* toString(FlightState state) {
  switch (state) {
    case FlightState::kStart:
      return "start";
    case FlightState::kTakeOff:
      return "takeoff";
    case FlightState::kHover:
      return "hover";
    case FlightState::kMission:
      return "mission";
    case FlightState::kLand:
      return "land";
    case FlightState::kLanded:
      return "landed";
    case FlightState::kEmergency:
      return "emergency";
  }
  return "unknown";
}

bool FlightStateMachine::allowed(FlightState from, FlightState to) {
  using S = FlightState;
  const bool airborne =
      from == S::kTakeOff || from == S::kHover || from == S::kMission || from == S::kLand;
  if (to == S::kEmergency) return airborne;
  switch (from) {
    case S::kStart:
      return to == S::kTakeOff;
    case S::kTakeOff:
      return to == S::kHover;
    case S::kHover:
      return to == S::kMission || to == S::kLand;
    case S::kMission:
      return to == S::kHover || to == S::kLand;
    case S::kLand:
      return to == S::kLanded;
    case S::kLanded:
      return to == S::kTakeOff;
    case S::kEmergency:
      return to == S::kHover || to == S::kLand || to == S::kLanded;
  }
  return false;
}

bool FlightStateMachine::request(FlightState to, double time, const std::string& reason) {
  const bool ok = allowed(state_, to);
  events_.push_back(FlightEvent{time, state_, to, ok, reason});
  if (ok) state_ = to;
  return ok;
}

std::string selfCheck(bool state_finite, double mass, double hover_thrust_fraction) {
  if (!state_finite) return "vehicle state is not finite";
  if (!(mass > 0)) return "vehicle mass is not positive";
  if (!(hover_thrust_fraction > 0) || hover_thrust_fraction >= 0.9)
    return "hover needs " + std::to_string(hover_thrust_fraction * 100) +
           "% of the available thrust (must be below 90%)";
  return "";
}

}  // namespace quadsim::controllers
