add_library(quadsim_controllers pid.cpp mixer.cpp cascade.cpp flight_state_machine.cpp)
target_include_directories(quadsim_controllers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_controllers PUBLIC Eigen3::Eigen)
