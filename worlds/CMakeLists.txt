add_library(quadsim_worlds world.cpp yaml_util.cpp loader.cpp forest.cpp mjcf.cpp clearance.cpp sdf.cpp)
target_include_directories(quadsim_worlds PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/quadsim>)
target_link_libraries(quadsim_worlds PUBLIC Eigen3::Eigen yaml-cpp PRIVATE fcl)
set_target_properties(quadsim_worlds PROPERTIES EXPORT_NAME worlds)
