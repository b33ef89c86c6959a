#include "controllers/flight_state_machine.hpp"

#include <gtest/gtest.h>

namespace quadsim::controllers {
namespace {

TEST(FlightStateMachine, NominalSequence) {
  FlightStateMachine fsm;
  EXPECT_TRUE(fsm.request(FlightState::kTakeOff, 0.0, "self-check passed"));
  EXPECT_TRUE(fsm.request(FlightState::kHover, 3.0, "altitude"));
  EXPECT_TRUE(fsm.request(FlightState::kMission, 4.0, "go"));
  EXPECT_TRUE(fsm.request(FlightState::kHover, 20.0, "done"));
  EXPECT_TRUE(fsm.request(FlightState::kLand, 21.0, "land"));
  EXPECT_TRUE(fsm.request(FlightState::kLanded, 24.0, "touched down"));
  EXPECT_EQ(fsm.state(), FlightState::kLanded);
  EXPECT_EQ(fsm.events().size(), 6u);
}

TEST(FlightStateMachine, InvalidTransitionsAreRefusedAndLogged) {
  FlightStateMachine fsm;
  EXPECT_FALSE(fsm.request(FlightState::kMission, 0.0, "skip take-off"));
  EXPECT_EQ(fsm.state(), FlightState::kStart);
  EXPECT_FALSE(fsm.request(FlightState::kEmergency, 0.0, "on the ground"));
  ASSERT_EQ(fsm.events().size(), 2u);
  EXPECT_FALSE(fsm.events()[0].accepted);
  EXPECT_EQ(fsm.events()[0].to, FlightState::kMission);
  EXPECT_EQ(fsm.events()[0].reason, "skip take-off");
}

TEST(FlightStateMachine, EmergencyFromEveryAirborneState) {
  for (FlightState s :
       {FlightState::kTakeOff, FlightState::kHover, FlightState::kMission, FlightState::kLand})
    EXPECT_TRUE(FlightStateMachine::allowed(s, FlightState::kEmergency)) << toString(s);
  for (FlightState s : {FlightState::kStart, FlightState::kLanded, FlightState::kEmergency})
    EXPECT_FALSE(FlightStateMachine::allowed(s, FlightState::kEmergency)) << toString(s);
  EXPECT_TRUE(FlightStateMachine::allowed(FlightState::kEmergency, FlightState::kLanded));
  EXPECT_FALSE(FlightStateMachine::allowed(FlightState::kEmergency, FlightState::kMission));
}

TEST(FlightStateMachine, SelfCheck) {
  EXPECT_EQ(selfCheck(true, 1.3, 0.33), "");
  EXPECT_NE(selfCheck(false, 1.3, 0.33), "");
  EXPECT_NE(selfCheck(true, 1.3, 0.95), "");
}

}  // namespace
}  // namespace quadsim::controllers
