add_library(quadsim_controllers pid.cpp mixer.cpp cascade.cpp flight_state_machine.cpp)
target_include_directories(quadsim_controllers PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_controllers PUBLIC Eigen3::Eigen)
set_target_properties(quadsim_controllers PROPERTIES EXPORT_NAME controllers)
